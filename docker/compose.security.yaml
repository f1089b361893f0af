# DDS Security (docs/security.md): an override of compose.yaml (and of compose.mixed.yaml) that
# mounts a keystore made by `swarm keys` read-only at /keys in every service and turns security
# on (each process uses its own identity: agent_<id>, supervisor, recorder):
#   build/bin/swarm keys out/keys --agents 9
#   SWARM_KEYS=../out/keys docker compose -f docker/compose.yaml -f docker/compose.security.yaml up
# A separate file, not part of compose.yaml: in swarm mode a bind mount needs its source path on
# every node, and an unsecured swarm should not depend on one.
x-keys: &keys
  volumes:
    - ${SWARM_KEYS:?SWARM_KEYS must name the keystore directory (swarm keys)}:/keys:ro
  environment:
    SWARM_SECURITY: /keys

services:
  agent: *keys
  supervisor: *keys
  recorder: *keys
