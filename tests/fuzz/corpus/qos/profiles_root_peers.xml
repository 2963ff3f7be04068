<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="lab.peers">
    <rtps>
      <builtin>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address><port>7412</port></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
  <participant profile_name="lab.server" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SERVER</discoveryProtocol>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
        </metatrafficUnicastLocatorList>
      </builtin>
      <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
    </rtps>
  </participant>
  <data_writer profile_name="tadds.alignment.writer">
    <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
  </data_writer>
</profiles>
