<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS 2.9 network settings of the swarm: loopback only (UDPv4 on 127.0.0.1), unicast
     discovery to the initial peer 127.0.0.1 (no multicast), no shared memory (nothing is left in
     /dev/shm by crashed processes). QoS is NOT set here: the backend applies qos/ profiles in code
     so that both vendors get the same values. Loaded by mw/fastdds (profile "swarm_participant");
     the directory is SWARM_DDS_CONFIG_DIR or the source tree's qos/. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Initial peers without a port reach participant ids 0..N-1 on the host: N must
             exceed the number of DDS participants on this machine (both vendors together);
             120 is the most that fits: ports 7400+250*domain+10+2*id must stay below the next
             domain's range. -->
        <maxInitialPeersRange>120</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- A unicast metatraffic locator and no multicast one: discovery stays unicast. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
