<?xml version="1.0" encoding="UTF-8"?>
<!-- Optional Fast DDS 2.9 network settings: shared memory plus UDPv4 on 127.0.0.1 (unicast
     discovery as in fastdds_loopback.xml). Between Fast DDS processes on one host, RELIABLE data
     then goes over shared memory (BEST_EFFORT data still uses UDP); Cyclone participants are
     reached over UDP loopback, so a mixed swarm still works. Not the default: SHM segments of
     crashed processes stay in /dev/shm (remove them with `fastdds shm clean`). Select it with
     ParticipantConfig::network_config (or a tool's --dds-config option). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>swarm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>120</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_udp_loopback</transport_id>
        </userTransports>
        <builtin>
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
      </rtps>
    </participant>
  </profiles>
</dds>
