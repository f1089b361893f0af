# Fast DDS Discovery Server instead of multicast: an override of compose.yaml for an all-Fast DDS
# swarm (Cyclone DDS 0.10 has no discovery-server client, so it does not combine with
# compose.mixed.yaml). Every participant is a client of the server `discovery` (server id 0,
# UDP 11811) and learns the other participants from it; no multicast.
#   SWARM_DDS=fastdds docker compose -f docker/compose.yaml -f docker/compose.discovery.yaml \
#       up --build --exit-code-from supervisor
x-client-env: &client-env
  SWARM_DDS: ${SWARM_DDS:-fastdds}
  SWARM_DISCOVERY: server
  SWARM_DISCOVERY_SERVER: discovery:11811

services:
  discovery:
    image: ${SWARM_IMAGE:-swarmfield:latest}
    build:
      context: ..
      dockerfile: docker/Dockerfile
      network: host
    command: ["discovery-server"]
    environment:
      SWARM_DISCOVERY_PORT: "11811"
    networks: [swarm]
    stop_signal: SIGINT

  agent:
    environment: *client-env
    depends_on: [discovery]

  supervisor:
    environment: *client-env

  recorder:
    environment: *client-env
    depends_on: [discovery]
