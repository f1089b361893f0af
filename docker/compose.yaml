# A distributed swarm in containers: one supervisor, N agents (one scaled service), one recorder,
# all on one compose bridge network. Every knob is a variable (defaults after ":-"; see
# docker/env.example and docs/deploy.md):
#   docker compose -f docker/compose.yaml up --build --exit-code-from supervisor
#                                       # 9 Cyclone agents, multicast; ends with the scenario
#   SWARM_DDS=fastdds SWARM_AGENTS=12 docker compose -f docker/compose.yaml up ...
#
# Agents are ONE scaled service (deploy.replicas = SWARM_AGENTS), not generated services: the
# swarm size is then a variable like the others, the file does not change with N, and
# `docker compose up --scale agent=N` works. Each agent derives its id from its replica index
# (the entrypoint reads "<project>-agent-<k>" from the network's DNS for its own address:
# id = SWARM_AGENT_ID_BASE + k - 1). compose.mixed.yaml adds a second scaled service for the
# other vendor, with its ids starting after the first service's.
#
# DDS networking: on a compose bridge network multicast works between containers, so the default
# is multicast discovery bound to the container's interface (eth0). For networks without
# multicast set SWARM_DISCOVERY=unicast (peers = every address of the services in SWARM_PEERS) or
# use compose.discovery.yaml (Fast DDS Discovery Server). DDS traffic stays on this network.

x-swarm-env: &swarm-env
  SWARM_DDS: ${SWARM_DDS:-cyclonedds}
  SWARM_DOMAIN: ${SWARM_DOMAIN:-0}
  SWARM_SCENARIO: ${SWARM_SCENARIO:-scenarios/paper_table2_pointmass.yaml}
  SWARM_DISCOVERY: ${SWARM_DISCOVERY:-multicast}
  SWARM_PEERS: ${SWARM_PEERS:-supervisor recorder agent}
  SWARM_PEER_COUNT: ${SWARM_PEER_COUNT:-0}
  SWARM_DISCOVERY_SERVER: ${SWARM_DISCOVERY_SERVER:-}
  SWARM_IFACE: ${SWARM_IFACE:-}
  SWARM_SET: ${SWARM_SET:-}

x-swarm: &swarm
  image: ${SWARM_IMAGE:-swarmfield:latest}
  # Every service names the same build, so no service tries to pull the image before it exists
  # (the second and third builds are cache hits).
  build:
    context: ..
    dockerfile: docker/Dockerfile
    # The build's apt-get uses the host's network: works also on an engine without a default
    # bridge or NAT (dockerd --bridge=none --ip-masq=false).
    network: host
  networks: [swarm]
  stop_signal: SIGINT
  stop_grace_period: 10s

services:
  agent:
    <<: *swarm
    command: ["agent"]
    environment:
      <<: *swarm-env
      SWARM_AGENT_ID_BASE: "0"
      SWARM_LOSS: ${SWARM_LOSS:-}
      SWARM_LATENCY: ${SWARM_LATENCY:-}
      SWARM_JITTER: ${SWARM_JITTER:-}
      SWARM_ARGS: ${SWARM_AGENT_ARGS:-}
    deploy:
      replicas: ${SWARM_AGENTS:-9}

  supervisor:
    <<: *swarm
    command: ["supervisor"]
    environment:
      <<: *swarm-env
      SWARM_ARGS: ${SWARM_SUPERVISOR_ARGS:-}
    # Commands are TRANSIENT_LOCAL: agents that start later still get the current phase.
    depends_on: [agent, recorder]

  recorder:
    <<: *swarm
    command: ["record"]
    environment:
      <<: *swarm-env
      SWARM_OUT: /out
      SWARM_ARGS: ${SWARM_RECORD_ARGS:-}
    volumes:
      - ${SWARM_OUT:-../out/compose}:/out

networks:
  swarm:
    driver: bridge
    # No route out of the swarm's network: DDS (and anything else in the containers) reaches
    # only the other containers on it; compose's DNS still works.
    internal: true
