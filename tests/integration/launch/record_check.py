#!/usr/bin/env python3
"""`swarm launch` records every run and its summary comes from the record (issue 6).

Runs a short mixed-vendor swarm, then checks
- with `swarm info`: the record holds every agent's state writer; per writer stored + missing
  (the sequence gaps info reports) == its sequence range; the writers sent at least one state
  per step the agents counted (their counters files); BEST_EFFORT states may be lost under
  load: at most 2 %;
- summary.json: the "dds" block (exit codes, killed, record path), and a top-level "links"
  object equal to the sums of the agents' own final link counters (counters files; each agent
  publishes its final LinkStats with the same values when it writes that file);
- `swarm analyze OUT/record.swrec --full-frames --hold 0.5` (the recorded scenario, overrides and
  seed; the frames swarm launch uses when every agent flew the whole run, issue 19) reproduces
  the launch's trajectory.csv byte for byte and its phase metrics exactly;
- states.csv (written from the record) holds the samples the summary counts;
- scripts/plot.py accepts the recording (when Debian's python3 has matplotlib);
- --no-record: no record, summary.json with the dds block and no metrics, exit 0.
"""
import csv, glob, json, os, shutil, subprocess, sys, tempfile

swarm, scenario, domain = sys.argv[1], sys.argv[2], sys.argv[3]
agents = 3
fail = []


def launch(out, extra):
    return subprocess.call([swarm, "launch", scenario, "--agents", str(agents), "--duration", "4",
                            "--dds", "mixed", "--domain", domain, "--seed", "5", "--out", out,
                            "--no-progress"] + extra, timeout=150)


out = tempfile.mkdtemp(prefix="swarm-launch-record-")  # left for inspection on failure
rc = launch(out, [])
if rc != 0:
    print(f"FAIL swarm launch exited {rc}")
    sys.exit(1)
info = json.loads(subprocess.check_output([swarm, "info", os.path.join(out, "record.swrec"),
                                           "--json"], timeout=60))
states = [w for w in info["writers"] if w["topic"] == "swarm_state"]
recorded = sum(w["count"] - w["duplicates"] for w in states)
missing = sum(w["missing"] for w in states)
counters = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(out, "*.counters.json")))]
steps = sum(c["steps"] for c in counters)
print(f"state writers {len(states)}, recorded {recorded}, agents' steps {steps}, "
      f"missing {[w['missing'] for w in states]}, seed {info['metadata'].get('run.seed')}")
if len(states) != agents: fail.append(f"{len(states)} state writers, expected {agents}")
if any(w["count"] - w["duplicates"] + w["missing"] != w["last_seq"] - w["first_seq"] + 1
       for w in states):
    fail.append("stored + missing != the writers' sequence ranges")
if sum(w["last_seq"] for w in states) < steps: fail.append(f"the writers sent fewer than {steps}")
if missing > 0.02 * (recorded + missing): fail.append(f"{missing} state samples missed (> 2 %)")
if str(info["metadata"].get("run.seed")) != "5": fail.append("seed not recorded")
if not info["closed_cleanly"]: fail.append("record not closed cleanly")

summary = json.load(open(os.path.join(out, "summary.json")))
dds = summary.get("dds", {})
for key in ("exit_codes", "killed", "record", "states_logged", "states_skipped"):
    if key not in dds: fail.append(f"summary.json dds block lacks '{key}'")
if dds.get("record") != os.path.join(out, "record.swrec"): fail.append(f"dds.record {dds.get('record')}")
if dds.get("exit_codes") != {str(i): 0 for i in range(agents)}: fail.append(f"exit codes {dds.get('exit_codes')}")
fields = ("offered", "dropped", "delayed", "used", "rejected")
want = {k: sum(l[k] for c in counters for l in c["links"]) for k in fields}
print(f"summary links {summary.get('links')}, agents' counters {want}")
if summary.get("links") != want: fail.append("summary links != the agents' final counters")
if not want["used"] > 0: fail.append("no link was used")
rows = list(csv.DictReader(open(os.path.join(out, "states.csv"))))
if len(rows) != dds.get("states_logged"):
    fail.append(f"states.csv has {len(rows)} rows, summary says {dds.get('states_logged')}")
if len({(r["id"], r["step"]) for r in rows}) != len(rows): fail.append("repeated steps in states.csv")

an = os.path.join(out, "analyze")
r = subprocess.run([swarm, "analyze", os.path.join(out, "record.swrec"), "--out", an,
                    "--full-frames", "--hold", "0.5"], capture_output=True, text=True, timeout=60)
if r.returncode != 0:
    fail.append(f"swarm analyze failed: {r.stderr}")
else:
    a = json.load(open(os.path.join(an, "summary.json")))
    for key in ("phases", "global", "parameters", "links", "seed", "agents", "frames"):
        if a.get(key) != summary.get(key): fail.append(f"swarm analyze: '{key}' differs from launch's")
    rec = summary.get("recording", {})
    if rec.get("partial_frames") is not False or rec.get("hold_s") != 0.5:
        fail.append(f"launch's frames: partial {rec.get('partial_frames')} hold {rec.get('hold_s')}"
                    " (every agent flew the whole run: full frames, hold 0.5 s)")
    if open(os.path.join(an, "trajectory.csv")).read() != open(os.path.join(out, "trajectory.csv")).read():
        fail.append("swarm analyze: trajectory.csv differs from launch's")

plot = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "scripts",
                    "plot.py")
if subprocess.call(["/usr/bin/python3", "-c", "import matplotlib, numpy"],
                   stderr=subprocess.DEVNULL) == 0:
    figs = os.path.join(out, "plots")
    r = subprocess.run(["/usr/bin/python3", plot, os.path.join(out, "record.swrec"), "--out", figs,
                        "--swarm", swarm], capture_output=True, text=True, timeout=120)
    pngs = sorted(f for f in os.listdir(figs) if f.endswith(".png")) if os.path.isdir(figs) else []
    print(f"plot.py on the recording: exit {r.returncode}, {pngs}")
    if r.returncode != 0 or len(pngs) != 4: fail.append(f"plot.py on the recording: {r.stderr}")
else:
    print("skip plot.py: /usr/bin/python3 has no matplotlib")

bare = os.path.join(out, "no_record")
rc = launch(bare, ["--no-record"])
if rc != 0: fail.append(f"launch --no-record exited {rc}")
if os.path.exists(os.path.join(bare, "record.swrec")): fail.append("--no-record wrote a record")
try:
    b = json.load(open(os.path.join(bare, "summary.json")))
    if b.get("dds", {}).get("exit_codes") != {str(i): 0 for i in range(agents)} or b.get("phases"):
        fail.append(f"--no-record summary: {b}")
except (OSError, ValueError) as e:
    fail.append(f"--no-record summary.json: {e}")

print("\n".join("FAIL " + f for f in fail) or "ok")
if not fail:
    shutil.rmtree(out, ignore_errors=True)
sys.exit(1 if fail else 0)
