#!/usr/bin/env bash
# Flatten compose files into one file `docker stack deploy` takes: docker stack deploy reads no
# .env, no `extends`, no `build`, wants a `version`, and rejects the `depends_on` mapping
# docker-compose 1.29 writes (swarm mode ignores start order anyway). Variables are substituted
# as compose does (environment, then docker/.env).
# Usage (in docker/): ./stack-config.sh [docker-compose options, -f FILE ...] > stack.yaml
#   default files: -f compose.yaml -f compose.stack.yaml
#   docker stack deploy -c stack.yaml swarmfield
set -euo pipefail
[ $# -gt 0 ] || set -- -f compose.yaml -f compose.stack.yaml
# Debian's docker-compose runs on the system python, which has PyYAML.
docker-compose "$@" config | /usr/bin/python3 -c '
import sys, yaml
d = yaml.safe_load(sys.stdin)
out = {"version": "3.8"}
out.update(d)
for s in out.get("services", {}).values():
    s.pop("build", None)        # the image must already be on every node
    s.pop("depends_on", None)
sys.stdout.write(yaml.safe_dump(out, sort_keys=False))'
