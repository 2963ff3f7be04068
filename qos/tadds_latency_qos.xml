<?xml version="1.0" encoding="UTF-8"?>
<!--
  QoS profiles of the latency experiment tool `tadds latency` (Fast DDS 2.9 XML), loaded after the
  component's own tadds_qos.xml (whose transport descriptors the participants here use). Not part
  of the alignment component's profiles.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Profiles of `tadds latency` (docs/latency.md); this file belongs to that tool.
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
  </profiles>
</dds>
