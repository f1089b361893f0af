<?xml version="1.0" encoding="UTF-8"?>
<!-- Optional Fast DDS 2.9 network settings for a swarm of Fast DDS processes on ONE host: the
     shared-memory transport only, no UDP at all. Discovery and every sample, BEST_EFFORT or
     RELIABLE, with its heartbeats and acknowledgements, go through /dev/shm segments; nothing
     touches a socket or leaves the host. Trade-offs (docs/middleware.md): Cyclone participants
     cannot be reached (no cross-vendor interop: a mixed swarm does not form), nor other hosts;
     the segments of killed processes stay in /dev/shm until `fastdds shm clean`. Selected with
     `swarm launch --network fastdds-shm-only`, scripts/bench-lockstep.sh --network
     fastdds-shm-only, or any tool's --network-config. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_shm_only</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm_only</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
