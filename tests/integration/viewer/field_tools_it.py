#!/usr/bin/env python3
"""The swarm in the field's own tools (issue 17), end to end with real executables.

case mcap:  a short lockstep `swarm launch` (9 agents, mixed vendors, real DDS on loopback)
            records its run; `swarm export --mcap` writes it as MCAP (small chunks, so the file
            has many); tools/node/mcap-check.mjs reads it with the official @mcap/core reader:
            every record and CRC valid, per-channel counts == `swarm info --json`, schemas
            present, the 3D scene (9 UAVs, rings), a seek into the middle by the chunk index.
            Then `swarm view` of the same recording opens in headless chromium (9 agents).
            Bad input: export and view of a missing / non-recording file exit 2 naming it.
case view:  `swarm sim scenarios/paper_table1.yaml` (Table 1, 10 agents), `swarm view` of its
            output directory, tools/node/viewer-check.mjs: headless chromium, slider to the end
            of a phase, screenshot, canvas not blank, the page reports 10 agents; and the
            same for one run directory of `swarm sweep sweeps/small_test.yaml --engine sim`.
"""
import argparse, json, os, shutil, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("case", choices=["mcap", "view"])
ap.add_argument("--swarm", required=True)
ap.add_argument("--node", required=True)
ap.add_argument("--tools", required=True, help="tools/node (package.json, node_modules)")
ap.add_argument("--source", required=True, help="the source tree (scenarios/)")
ap.add_argument("--work", required=True)
ap.add_argument("--domain", default="130")
ap.add_argument("--screenshot", help="view: also copy the screenshot here")
a = ap.parse_args()

fails = []


def run(cmd, timeout, **kw):
    print("+ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)
    if r.stdout.strip():
        print(r.stdout.strip()[-3000:])
    if r.stderr.strip():
        print(r.stderr.strip()[-3000:])
    return r


def must(cmd, timeout):
    r = run(cmd, timeout)
    if r.returncode != 0:
        print(f"FAIL: exit {r.returncode}: {' '.join(cmd)}")
        sys.exit(1)
    return r


if not os.path.isdir(os.path.join(a.tools, "node_modules", "@mcap", "core")):
    print(f"FAIL: {a.tools}/node_modules is missing: run scripts/setup.sh (npm ci in tools/node)")
    sys.exit(1)
shutil.rmtree(a.work, ignore_errors=True)
os.makedirs(a.work)


def view_check(page, shot, agents, phase):
    r = run([a.node, os.path.join(a.tools, "viewer-check.mjs"), page, shot, "--agents", str(agents),
             "--phase", phase], 180)
    if r.returncode != 0:
        fails.append(f"viewer-check failed on {page}")
        return None
    return json.loads(r.stdout.strip().splitlines()[-1])


if a.case == "mcap":
    out = os.path.join(a.work, "run")
    scenario = os.path.join(a.source, "scenarios", "paper_table2_pointmass.yaml")
    must([a.swarm, "launch", scenario, "--agents", "9", "--time", "lockstep", "--set", "time.dt=0.02",
          "--duration", "6", "--dds", "mixed", "--domain", a.domain, "--seed", "3", "--out", out,
          "--no-progress"], 240)
    rec = os.path.join(out, "record.swrec")
    info_path = os.path.join(a.work, "info.json")
    info = must([a.swarm, "info", rec, "--json"], 60).stdout
    open(info_path, "w").write(info)
    mcap = os.path.join(a.work, "run.mcap")
    must([a.swarm, "export", rec, "--mcap", mcap, "--chunk-size", "65536"], 120)
    r = run([a.node, os.path.join(a.tools, "mcap-check.mjs"), mcap, "--info", info_path,
             "--agents", "9", "--scene"], 180)
    if r.returncode != 0:
        fails.append("mcap-check failed")
    else:
        got = json.loads(r.stdout.strip().splitlines()[-1])
        if got["chunks"] < 8:
            fails.append(f"only {got['chunks']} chunks: the seek test needs several")
    # Compressed chunks (zstd, lz4): the same checks through @mcap/core's decompression hooks.
    for comp in ("zstd", "lz4"):
        packed = os.path.join(a.work, f"run-{comp}.mcap")
        must([a.swarm, "export", rec, "--mcap", packed, "--chunk-size", "65536",
              "--mcap-compression", comp], 120)
        r = run([a.node, os.path.join(a.tools, "mcap-check.mjs"), packed, "--info", info_path,
                 "--agents", "9", "--scene", "--compression", comp], 180)
        if r.returncode != 0:
            fails.append(f"mcap-check failed on the {comp} export")
        else:
            got = json.loads(r.stdout.strip().splitlines()[-1])
            if got["chunk_bytes_stored"] >= got["chunk_bytes"]:
                fails.append(f"{comp}: chunks not smaller ({got['chunk_bytes_stored']} bytes)")
    # --topics selects channels; the recording's other topics are left out.
    sel = os.path.join(a.work, "states.mcap")
    must([a.swarm, "export", rec, "--mcap", sel, "--topics", "swarm_state", "--no-scene"], 120)
    r = run([a.node, os.path.join(a.tools, "mcap-check.mjs"), sel], 120)
    if r.returncode != 0:
        fails.append("mcap-check failed on the --topics export")
    elif set(json.loads(r.stdout.strip().splitlines()[-1])["channels"]) != {"swarm_state"}:
        fails.append("--topics swarm_state exported other channels")
    page = os.path.join(a.work, "record_view.html")
    must([a.swarm, "view", rec, "-o", page], 120)
    view_check(page, os.path.join(a.work, "record_view.png"), 9, "A")
    # Bad input: exit 2 and a message naming the file.
    bad = os.path.join(a.work, "not-a-recording.swrec")
    open(bad, "w").write("hello\n")
    for cmd in ([a.swarm, "export", bad, "--mcap", os.path.join(a.work, "x.mcap")],
                [a.swarm, "export", os.path.join(a.work, "missing.swrec"), "--mcap",
                 os.path.join(a.work, "y.mcap")],
                [a.swarm, "view", bad], [a.swarm, "view", a.work],
                [a.swarm, "export", rec]):
        r = run(cmd, 60)
        named = any(os.path.basename(p) in r.stderr for p in cmd[2:3]) or "--mcap" in r.stderr
        if r.returncode != 2 or not named:
            fails.append(f"{' '.join(cmd[1:3])}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
else:
    out = os.path.join(a.work, "t1")
    must([a.swarm, "sim", os.path.join(a.source, "scenarios", "paper_table1.yaml"), "--seed", "1",
          "--out", out], 300)
    must([a.swarm, "view", out], 120)
    page = os.path.join(out, "viewer.html")
    size = os.path.getsize(page)
    print(f"page {page}: {size} bytes")
    shot = os.path.join(a.work, "viewer_table1.png")
    got = view_check(page, shot, 10, "B")
    if got:
        if abs(got["time"] - 100.0) > 0.2:
            fails.append(f"slider at t = {got['time']}, expected the end of phase B (100 s)")
        if a.screenshot:
            shutil.copyfile(shot, a.screenshot)
    # A sweep's run directory (DIR/runs/<id>) is a run directory too.
    sweep = os.path.join(a.work, "sweep")
    must([a.swarm, "sweep", os.path.join(a.source, "sweeps", "small_test.yaml"), "--out", sweep,
          "--engine", "sim"], 300)
    run_id = sorted(os.listdir(os.path.join(sweep, "runs")))[0]
    must([a.swarm, "view", os.path.join(sweep, "runs", run_id)], 120)
    scen = json.load(open(os.path.join(sweep, "runs", run_id, "summary.json")))
    view_check(os.path.join(sweep, "runs", run_id, "viewer.html"), os.path.join(a.work, "sweep.png"),
               scen["agents"], scen["phases"][0]["name"])

if fails:
    for f in fails:
        print("FAIL: " + f)
    sys.exit(1)
print("PASS")
