#!/usr/bin/env python3
"""`swarm launch` records every run: run a short mixed-vendor swarm, then check with `swarm info`
that the record holds every agent's state writer without sequence gaps and at least as many
state samples as the agents say they published (their counters files)."""
import glob, json, os, shutil, subprocess, sys, tempfile

swarm, scenario, domain = sys.argv[1], sys.argv[2], sys.argv[3]
agents = 3
out = tempfile.mkdtemp(prefix="swarm-launch-record-")  # left for inspection on failure
rc = subprocess.call([swarm, "launch", scenario, "--agents", str(agents), "--duration", "4",
                      "--dds", "mixed", "--domain", domain, "--seed", "5", "--out", out,
                      "--no-progress"], timeout=150)
assert rc == 0, f"swarm launch exited {rc}"
info = json.loads(subprocess.check_output([swarm, "info", os.path.join(out, "record.swrec"),
                                           "--json"], timeout=60))
states = [w for w in info["writers"] if w["topic"] == "swarm_state"]
recorded = sum(w["count"] for w in states)
steps = sum(json.load(open(f))["steps"] for f in glob.glob(os.path.join(out, "*.counters.json")))
print(f"state writers {len(states)}, recorded {recorded}, agents' steps {steps}, "
      f"missing {[w['missing'] for w in states]}, seed {info['metadata'].get('seed')}")
fail = []
if len(states) != agents: fail.append(f"{len(states)} state writers, expected {agents}")
if any(w["missing"] for w in states): fail.append("sequence gaps in the record")
if recorded < steps: fail.append(f"recorded {recorded} < published {steps}")
if str(info["metadata"].get("run.seed")) != "5": fail.append("seed not recorded")
if not info["closed_cleanly"]: fail.append("record not closed cleanly")
print("\n".join("FAIL " + f for f in fail) or "ok")
if not fail:
    shutil.rmtree(out, ignore_errors=True)
sys.exit(1 if fail else 0)
