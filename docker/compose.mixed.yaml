# Mixed-vendor swarm: an override of compose.yaml. The `agent` service runs Cyclone DDS agents
# (ids 0..SWARM_CYCLONE_AGENTS-1), `agent-fastdds` runs Fast DDS agents (ids from
# SWARM_CYCLONE_AGENTS on); supervisor and recorder keep SWARM_DDS.
#   docker compose -f docker/compose.yaml -f docker/compose.mixed.yaml up --build \
#       --exit-code-from supervisor
services:
  agent:
    environment:
      SWARM_DDS: cyclonedds
      SWARM_PEERS: ${SWARM_PEERS:-supervisor recorder agent agent-fastdds}
    deploy:
      replicas: ${SWARM_CYCLONE_AGENTS:-5}

  agent-fastdds:
    extends:
      file: compose.yaml
      service: agent
    environment:
      SWARM_DDS: fastdds
      # The Cyclone agents take ids 0..SWARM_CYCLONE_AGENTS-1.
      SWARM_AGENT_ID_BASE: ${SWARM_CYCLONE_AGENTS:-5}
      SWARM_PEERS: ${SWARM_PEERS:-supervisor recorder agent agent-fastdds}
    deploy:
      replicas: ${SWARM_FASTDDS_AGENTS:-4}

  supervisor:
    environment:
      SWARM_PEERS: ${SWARM_PEERS:-supervisor recorder agent agent-fastdds}
    depends_on: [agent, agent-fastdds, recorder]

  recorder:
    environment:
      SWARM_PEERS: ${SWARM_PEERS:-supervisor recorder agent agent-fastdds}
