<?xml version="1.0" encoding="UTF-8"?>
<!--
  tadds QoS profiles (Fast DDS 2.9 XML). Code selects every profile by name; nothing in the
  code overrides what a profile says. Profile names are listed in README.md ("QoS profiles").

  Use another file with `- -qos-file FILE` or FASTRTPS_DEFAULT_PROFILES_FILE=FILE; it must define
  the profile names the roles are asked to use.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 restricted to the loopback interface: nothing leaves the host. -->
      <transport_descriptor>
        <transport_id>tadds.transport.udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tadds.transport.udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tadds.transport.shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- ===================================== participants ===================================== -->

    <!-- Fast DDS builtin transports: SHM for same-host data, UDPv4 on every interface. -->
    <participant profile_name="tadds.participant.default">
      <rtps>
        <name>tadds</name>
      </rtps>
    </participant>

    <!-- UDPv4 only, every interface (multi-host labs). -->
    <participant profile_name="tadds.participant.udp">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Shared memory only: same host, discovers only other SHM-only participants. -->
    <participant profile_name="tadds.participant.shm">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Loopback only (tests, CI, the demo): UDPv4 on 127.0.0.1 plus SHM. No packet leaves the host. -->
    <participant profile_name="tadds.participant.loopback">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.shm</transport_id>
          <transport_id>tadds.transport.udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Loopback UDPv4 only, no SHM (latency experiments on the UDP path). -->
    <participant profile_name="tadds.participant.loopback_udp">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- =============================== secure participants (DDS-Security) ========================= -->
    <!-- The builtin plugins of DDS-Security (authentication PKI-DH, access control with signed
         governance and permissions, AES-GCM-GMAC cryptography); see docs/security.md. The files
         (CAs, identity certificate and key, governance, permissions) are not named here: they come
         from `- -security DIR - -identity NAME` (the layout of scripts/security-init.sh), which
         adds them as properties; a copy of these profiles may name them itself instead (then
         without - -security). What is protected how is the governance document's choice. -->
    <!-- Loopback only (tests, CI, the demo): UDPv4 on 127.0.0.1 plus SHM, secured. -->
    <participant profile_name="tadds.participant.secure">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.shm</transport_id>
          <transport_id>tadds.transport.udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Loopback UDPv4 only, secured (no SHM: every packet can be captured on lo). -->
    <participant profile_name="tadds.participant.secure_udp">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- UDPv4 only, every interface, secured (multi-host labs: one certificate per host). -->
    <participant profile_name="tadds.participant.secure_lab">
      <rtps>
        <name>tadds</name>
        <userTransports>
          <transport_id>tadds.transport.udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- ================================= IMU stream (ImuSample) ================================ -->

    <!-- The default IMU stream (dds::ProfileNames): best effort, keep last, no QoS deadline.
         Readers hold up to 256 SIMU instances (the Fast DDS default of 10 would silently refuse
         the 11th SIMU). The deadline (3 sample periods) is kept by the alignment participant
         itself (AlignmentNodeConfig::imu_deadline_periods): Fast DDS 2.9 re-arms a deadline timer
         on its event thread at every write and every reception, which costs +16-25 us one way per
         sample on these 2-vCPU machines (docs/performance.md, "The deadline's cost"). -->
    <data_writer profile_name="tadds.imu.low_latency.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="tadds.imu.low_latency.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos><max_samples>65536</max_samples><max_instances>256</max_instances><max_samples_per_instance>256</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- tadds.imu: the same stream with the DDS deadline QoS, 15 ms = 3 periods at 200 Hz, for
         networks that watch deadlines in DDS itself (other vendors' readers, monitors). Both ends
         must use it: a reader with a deadline does not match a writer without one. -->
    <data_writer profile_name="tadds.imu.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="tadds.imu.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos><max_samples>65536</max_samples><max_instances>256</max_instances><max_samples_per_instance>256</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- tadds.imu for a 100 Hz SIMU: deadline 30 ms = 3 periods. -->
    <data_writer profile_name="tadds.imu.100hz.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>30000000</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="tadds.imu.100hz.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>30000000</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos><max_samples>65536</max_samples><max_instances>256</max_instances><max_samples_per_instance>256</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- Reliable, keep all: no sample is lost (writer blocks up to 1 s when the reader lags).
         Deterministic runs (DDS result == offline result) and replays use this pair. -->
    <data_writer profile_name="tadds.imu.reliable.writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="tadds.imu.reliable.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- tadds.imu.zero_copy: data sharing ON. The SIMU publishes ImuStreamSample (unkeyed, plain:
         what Fast DDS 2.9 data sharing demands) on its own topic tadds/imu/<sensor_id>, written
         into a sample loaned from the writer's shared segment (/dev/shm/fast_datasharing_*); a
         reader on the same host takes it as a loan, with no serialisation and no copy by Fast DDS;
         a reader on another host gets it through the participant's transports. Both ends must use
         the pair (a keyed tadds.imu reader never sees these topics). Best effort, keep last 256:
         a reader more than 256 samples (1.28 s at 200 Hz) behind loses the overwritten ones
         (counted). Preallocated memory: data sharing and loans need a fixed pool. Measured against
         the other profiles in docs/performance.md ("Zero copy for the IMU"). -->
    <data_writer profile_name="tadds.imu.zero_copy.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>ON</kind></data_sharing>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="tadds.imu.zero_copy.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>ON</kind></data_sharing>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ============================== MINS navigation (NavSolution) ============================= -->

    <!-- Reliable, transient local, keep last 1: a late joiner gets the latest solution. -->
    <data_writer profile_name="tadds.nav.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="tadds.nav.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Reliable, transient local, keep all: every solution reaches the reader (deterministic runs). -->
    <data_writer profile_name="tadds.nav.lossless.writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="tadds.nav.lossless.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- =========================== alignment state (AlignmentState) ============================ -->

    <!-- Reliable, transient local, keep last 1 per sensor (keyed): latest estimate per SIMU, up to
         256 SIMUs (the Fast DDS default is 10 instances). -->
    <data_writer profile_name="tadds.alignment.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="tadds.alignment.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

  </profiles>
</dds>
