# Swarm mode (`docker stack deploy`, one node or many): an override of compose.yaml. Overlay
# networks carry no multicast, so discovery is unicast (peers = every replica of the services in
# SWARM_PEERS; set SWARM_PEER_COUNT to the number of containers) or, for an all-Fast DDS swarm,
# compose.discovery.yaml on top. `docker stack deploy` reads neither `build`, `extends` nor .env:
# flatten the files with docker-compose first (docs/deploy.md, "Swarm mode"):
#   docker-compose -f compose.yaml -f compose.stack.yaml config > /tmp/stack.yaml
#   docker stack deploy -c /tmp/stack.yaml swarmfield
x-once: &once
  # A finished run is not restarted; DNS gives the replicas' own addresses (no virtual IP).
  restart_policy:
    condition: none
  endpoint_mode: dnsrr

services:
  agent:
    environment:
      SWARM_DISCOVERY: ${SWARM_DISCOVERY:-unicast}
    deploy:
      <<: *once
      replicas: ${SWARM_AGENTS:-9}

  supervisor:
    environment:
      SWARM_DISCOVERY: ${SWARM_DISCOVERY:-unicast}
    deploy:
      <<: *once
      # The recording and the supervisor stay on a manager (where the stack was deployed from).
      placement:
        constraints: [node.role == manager]

  recorder:
    environment:
      SWARM_DISCOVERY: ${SWARM_DISCOVERY:-unicast}
    deploy:
      <<: *once
      placement:
        constraints: [node.role == manager]

networks:
  swarm:
    driver: overlay
    internal: true
    attachable: true
