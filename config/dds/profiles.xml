<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profiles of slat-net (config/team.yaml picks one participant profile).
  Team state: best effort, keep last; the reader asks for a deadline of 2.5 send
  periods (1 s at 0.4 s) to notice a teammate that fell silent. The writer offers
  the same deadline (a reader's requested deadline must not be shorter than the
  writer's offered one, or they do not match). The partition ("team<N>") and the
  domain id are set by slat-net from the team config.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>slat_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- One host (a simulated team): discovery by the default multicast. -->
    <participant profile_name="slat_multicast">
      <rtps>
        <name>slat-net</name>
      </rtps>
    </participant>

    <!-- Multicast discovery, and UDP only: no shared memory between
         participants on one machine (robots in network namespaces, where
         shared memory would pass by the network). -->
    <participant profile_name="slat_multicast_udp">
      <rtps>
        <name>slat-net</name>
        <userTransports><transport_id>slat_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Robots on WiFi without multicast: unicast to known peers (edit the addresses). -->
    <participant profile_name="slat_unicast">
      <rtps>
        <name>slat-net</name>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>10.0.1.11</address></udpv4></locator>
            <locator><udpv4><address>10.0.1.12</address></udpv4></locator>
            <locator><udpv4><address>10.0.1.13</address></udpv4></locator>
            <locator><udpv4><address>10.0.1.14</address></udpv4></locator>
            <locator><udpv4><address>10.0.1.15</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- Robots as clients of a Discovery Server on the team's laptop, started with
         fastdds discovery -i 0 -l 10.0.1.1 -p 11811 -->
    <participant profile_name="slat_discovery_client">
      <rtps>
        <name>slat-net</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>10.0.1.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="slat_team_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>

    <!-- Not keyed: one instance for the whole team, so the reader keeps a few
         samples (the listener takes them at once). -->
    <data_reader profile_name="slat_team_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
