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

    <!-- ================================== latency experiments ================================== -->
    <!-- Profiles of `tadds latency` (docs/latency.md); this section belongs to that tool.
         Endpoint profile sets are NAME.writer / NAME.reader, chosen with `- -qos NAME`.
         Every set here states data_sharing explicitly: the Fast DDS default (AUTO) turns
         data-sharing on by itself for an unkeyed bounded type such as LatencyPing on one host,
         but not for the keyed tadds types, and a baseline must travel the same path as the case it
         is compared with. -->

    <!-- Two hosts (multi-host lab): UDPv4 on every interface, the lab hosts as initial peers, so
         discovery works without multicast. Addressing plan of the lab (docs/latency.md):
         10.77.0.1 and 10.77.0.2; copy this profile into your own file for other addresses. -->
    <participant profile_name="tadds.latency.participant.lab">
      <rtps>
        <name>tadds.latency</name>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>10.77.0.1</address></udpv4></locator>
            <locator><udpv4><address>10.77.0.2</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>tadds.transport.udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- The cost of DDS-Security (docs/performance.md): three copies of the secure loopback-UDP
         participant whose names select, in the governance of `scripts/security-init.sh - -latency`,
         what protects their topics (topic names carry the participant profile): secure_auth =
         authentication and access control only, secure_sign = + signed submessages (GMAC),
         secure_encrypt = + encrypted data (AES-GCM), as the tadds topics are. Compare them with
         the transport `udp` (tadds.participant.loopback_udp) of the same run. -->
    <!-- Secure loopback UDPv4, protection level "auth" (the governance decides it by this name). -->
    <participant profile_name="tadds.latency.participant.secure_auth">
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

    <!-- Secure loopback UDPv4, protection level "sign" (the governance decides it by this name). -->
    <participant profile_name="tadds.latency.participant.secure_sign">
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

    <!-- Secure loopback UDPv4, protection level "encrypt" (the governance decides it by this name). -->
    <participant profile_name="tadds.latency.participant.secure_encrypt">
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

    <!-- The plain DDS baselines: reliable or best effort, keep last 1, volatile, nothing else. -->
    <data_writer profile_name="tadds.latency.reliable.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.reliable.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <data_writer profile_name="tadds.latency.best_effort.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.best_effort.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- Deadline: the plain best-effort set plus a 15 ms deadline (as tadds.imu has), to see what
         the deadline timers cost by themselves. -->
    <data_writer profile_name="tadds.latency.best_effort.deadline.writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.best_effort.deadline.reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- History depth: reliable, keep last 100. -->
    <data_writer profile_name="tadds.latency.reliable.depth_100.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.reliable.depth_100.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
    </data_reader>

    <!-- History: reliable, keep all (writer blocks up to 1 s when 5000 samples are unacknowledged). -->
    <data_writer profile_name="tadds.latency.reliable.keep_all.writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.reliable.keep_all.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- Durability: reliable, transient local, keep last 1. -->
    <data_writer profile_name="tadds.latency.reliable.transient_local.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.reliable.transient_local.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- Publish mode: reliable, keep last 1, asynchronous writer (a Fast DDS thread sends). -->
    <data_writer profile_name="tadds.latency.reliable.async.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.reliable.async.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- Transport: data-sharing ON, reliable, keep last 100. Fast DDS 2.9 allows it only for
         unkeyed, bounded types (here: LatencyPing, `- -types ping:N`); the tool skips keyed tadds
         types with this set and says why. Between processes on one host only.
         Depth 100, not 1: with data-sharing the reader reads the sample in the writer's own pool,
         and with keep last 1 a burst of writes (a late sender catching up) overwrote samples
         before the reader took them: reliable, yet 6 of 60 pings lost in a short run here. -->
    <data_writer profile_name="tadds.latency.datasharing.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>ON</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="tadds.latency.datasharing.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>ON</kind></data_sharing>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
    </data_reader>
    <!-- ================================ end latency experiments ================================ -->
  </profiles>
</dds>
