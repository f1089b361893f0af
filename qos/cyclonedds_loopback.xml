<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 network settings of the swarm: loopback only, no multicast, unicast
     discovery to 127.0.0.1. Without multicast every participant needs a participant index (its
     unicast discovery port); "auto" with a high maximum allows 100+ participants on one host
     (the default 9 fails at the 11th); 119 is the highest index whose ports
     (7400+250*domain+10+2*index, +11) stay inside the domain's port range. QoS is NOT set here (Cyclone 0.10 has no XML QoS): the
     backend applies qos/ profiles in code. Passed to dds_create_domain by mw/cyclonedds; the
     directory is SWARM_DDS_CONFIG_DIR or the source tree's qos/. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
