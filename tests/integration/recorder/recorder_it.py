#!/usr/bin/env python3
"""Integration tests of swarm record / info / replay / export / analyze with real processes.

Usage: recorder_it.py CASE --swarm BIN --publisher BIN --domain D --work DIR [--vendor V ...]
Cases:
  record      record a 9-agent run of the test publisher; swarm info counts == the publisher's
  replay      record over VENDOR_A, replay over VENDOR_B into a second recorder at --rate:
              same payloads, same order per writer, timing within tolerance
  sigkill     SIGKILL the recorder mid-run: the file opens, holds data up to ~1 s before the kill
  badfiles    truncated / corrupt / foreign files: every command fails cleanly (exit 1 or 2)
  analyze     swarm sim -> its frames as a recording -> swarm analyze: same trajectory.csv and
              the same metrics in summary.json
Every child process is started by this script and killed by PID on exit; DDS stays on loopback
(the middleware's default configuration).
"""
import argparse
import json
import os
import shutil
import signal
import sqlite3
import statistics
import subprocess
import sys
import time

CHILDREN = []


def log(*a):
    print("[recorder_it]", *a, flush=True)


def spawn(cmd, **kw):
    log("start:", " ".join(cmd))
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    CHILDREN.append(p)
    return p


def finish(p, timeout, what):
    try:
        out, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
        print(out)
        raise AssertionError(f"{what} did not finish within {timeout} s")
    if out:
        print(out.rstrip())
    return p.returncode


def cleanup():
    for p in CHILDREN:
        if p.poll() is None:
            p.kill()
            p.wait()


def run(cmd, timeout=60):
    log("run:", " ".join(cmd))
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return r


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def wait_for_file(path, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path):
            return
        time.sleep(0.05)
    raise AssertionError(f"{path} did not appear")


def record_run(a, vendor, domain, out, agents=9, duration=3.0, extra_rec=(), kill_after=None):
    """Start a recorder, then the publisher; returns (publisher counts, recorder returncode)."""
    counts = out + ".counts.json"
    rec = spawn([a.swarm, "record", "--out", out, "--dds", vendor, "--domain", str(domain),
                 "--seed", "17", *extra_rec])
    wait_for_file(out, 20)
    pub = spawn([a.publisher, "--dds", vendor, "--domain", str(domain), "--agents", str(agents),
                 "--rate", "50", "--duration", str(duration), "--counts", counts])
    if kill_after is not None:
        time.sleep(kill_after)
        kill_ns = time.time_ns()
        rec.send_signal(signal.SIGKILL)
        rec.wait()
        check(finish(pub, 60, "publisher") == 0, "publisher failed")
        return json.load(open(counts)), kill_ns
    check(finish(pub, 60, "publisher") == 0, "publisher failed")
    rc = finish(rec, 30, "recorder (should stop on the RunControl stop)")
    check(rc == 0, f"recorder exit code {rc}")
    return json.load(open(counts)), rc


def info(a, path):
    r = run([a.swarm, "info", "--json", path])
    check(r.returncode == 0, f"swarm info failed: {r.stderr}")
    return json.loads(r.stdout)


def messages(path):
    """(topic, writer guid, seq, reception ns, payload) in reception order, read with sqlite3."""
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT t.name, w.guid, m.writer_seq, m.reception_ts, m.data FROM messages m "
        "JOIN topics t ON t.id = m.topic_id JOIN writers w ON w.id = m.writer_id "
        "ORDER BY m.reception_ts, m.id").fetchall()
    db.close()
    return rows


def case_record(a):
    vendor = a.vendor[0]
    out = os.path.join(a.work, f"run_{vendor}.swrec")
    counts, _ = record_run(a, vendor, a.domain, out)
    s = info(a, out)
    check(s["closed_cleanly"], "file not closed cleanly")
    check(s["metadata"]["run.vendor"] == vendor, "vendor metadata")
    check(s["metadata"]["run.seed"] == "17", "seed metadata")
    by_topic = {t["name"]: t["message_count"] for t in s["topics"]}
    for topic in ["swarm_state", "swarm_command", "swarm_run", "swarm_clock", "swarm_link_stats"]:
        check(by_topic.get(topic, 0) == counts[topic],
              f"{topic}: recorded {by_topic.get(topic, 0)}, publisher wrote {counts[topic]}")
    state_writers = [w for w in s["writers"] if w["topic"] == "swarm_state"]
    check(len(state_writers) == len(counts["per_agent"]), "one state writer per agent")
    check(sorted(w["count"] for w in state_writers) == sorted(counts["per_agent"]),
          "per-writer counts differ from the agents' own counters")
    check(all(w["missing"] == 0 for w in s["writers"]), "info reports sequence gaps")
    # export: one CSV per topic with a header and one row per sample
    csv_dir = os.path.join(a.work, f"csv_{vendor}")
    r = run([a.swarm, "export", out, "--csv", csv_dir])
    check(r.returncode == 0, f"export failed: {r.stderr}")
    for topic, n in by_topic.items():
        lines = open(os.path.join(csv_dir, topic + ".csv")).read().splitlines()
        check(len(lines) == n + 1, f"{topic}.csv has {len(lines) - 1} rows, expected {n}")
    header = open(os.path.join(csv_dir, "swarm_state.csv")).readline().strip().split(",")
    check("x_m" in header and "writer_seq" in header, f"state CSV header {header}")
    log("record: counts match", by_topic)


def case_replay(a):
    src_vendor, dst_vendor = a.vendor[0], a.vendor[1]
    rate = a.rate
    src = os.path.join(a.work, f"src_{src_vendor}.swrec")
    dst = os.path.join(a.work, f"dst_{dst_vendor}.swrec")
    record_run(a, src_vendor, a.domain, src)
    # Second recorder on another domain and vendor, then the replay into it.
    # It ignores the replayed RunControl stop (under load the replay can lag the original
    # timing by more than the recorder's stop grace) and is stopped once the replay is done.
    rec = spawn([a.swarm, "record", "--out", dst, "--dds", dst_vendor, "--domain",
                 str(a.domain + 1), "--ignore-run-stop"])
    wait_for_file(dst, 20)
    time.sleep(0.5)
    rep = run([a.swarm, "replay", src, "--dds", dst_vendor, "--domain", str(a.domain + 1),
               "--rate", str(rate), "--match-timeout", "10"], timeout=60)
    print(rep.stderr.rstrip())
    check(rep.returncode == 0, f"replay failed ({rep.returncode})")
    time.sleep(0.5)  # the last samples in flight
    rec.send_signal(signal.SIGINT)
    rc = finish(rec, 30, "second recorder")
    check(rc in (0, 130), f"second recorder failed ({rc})")

    m1, m2 = messages(src), messages(dst)
    check(len(m1) == len(m2), f"replayed {len(m2)} messages, recorded {len(m1)}")

    def per_writer(rows):
        d = {}
        for topic, guid, seq, t, data in rows:
            d.setdefault((topic, guid), []).append((t, data))
        return d
    w1, w2 = per_writer(m1), per_writer(m2)
    check(len(w1) == len(w2), f"{len(w1)} writers recorded, {len(w2)} replayed")
    # Match writers by their payload sequences: every original writer's payloads, in order,
    # equal one replayed writer's payloads.
    remaining = {tuple(p for _, p in v): k for k, v in w2.items()}
    for key, v in w1.items():
        seq = tuple(p for _, p in v)
        check(seq in remaining, f"writer {key[0]}/{key[1].hex()}: payload sequence not reproduced")
        del remaining[seq]
    # Timing: offsets from the first message, original / rate vs replayed.
    t1 = [t for _, _, _, t, _ in m1]
    t2 = [t for _, _, _, t, _ in m2]
    # Compare in reception order of the original, per topic (cross-topic order may swap).
    by_payload = {}
    for topic, _, _, t, data in m2:
        by_payload.setdefault((topic, data), []).append(t)
    errs = []
    for topic, _, _, t, data in m1:
        t_rep = by_payload[(topic, data)].pop(0)
        errs.append(abs((t_rep - t2[0]) - (t - t1[0]) / rate) * 1e-9)
    errs.sort()
    med, p95, worst = statistics.median(errs), errs[int(0.95 * (len(errs) - 1))], errs[-1]
    log(f"replay {src_vendor}->{dst_vendor} rate {rate}: {len(m2)} msgs, timing error "
        f"median {med * 1e3:.1f} ms, p95 {p95 * 1e3:.1f} ms, max {worst * 1e3:.1f} ms")
    check(med < 0.030, f"median timing error {med * 1e3:.1f} ms")
    check(p95 < 0.100, f"95th percentile timing error {p95 * 1e3:.1f} ms")


def case_sigkill(a):
    vendor = a.vendor[0]
    out = os.path.join(a.work, f"killed_{vendor}.swrec")
    counts, kill_ns = record_run(a, vendor, a.domain, out, duration=4.0, kill_after=3.0)
    s = info(a, out)
    check(not s["closed_cleanly"], "a killed recorder cannot have closed the file")
    check(s["message_count"] > 0, "nothing recorded")
    lost = (kill_ns - s["end_ns"]) * 1e-9
    log(f"sigkill: {s['message_count']} messages kept, last one {lost:.3f} s before the kill")
    check(lost <= 1.0, f"the last {lost:.2f} s before the kill were lost (> 1 s)")
    # What was kept is a gap-free prefix per writer.
    check(all(w["missing"] == 0 for w in s["writers"]), "gaps in the kept data")
    r = run([a.swarm, "export", out, "--csv", os.path.join(a.work, "killed_csv")])
    check(r.returncode == 0, f"export of a killed recording failed: {r.stderr}")


def case_badfiles(a):
    good = os.path.join(a.work, "good.swrec")
    # A small real recording (schema and metadata pages, no publisher needed).
    r = run([a.swarm, "record", "--out", good, "--dds", a.vendor[0], "--domain", str(a.domain),
             "--duration", "0.3"])
    check(r.returncode == 0, f"record failed: {r.stderr}")
    size = os.path.getsize(good)
    bad = {}
    bad["truncated"] = os.path.join(a.work, "truncated.swrec")
    shutil.copy(good, bad["truncated"])
    os.truncate(bad["truncated"], size // 2)
    bad["corrupt"] = os.path.join(a.work, "corrupt.swrec")
    shutil.copy(good, bad["corrupt"])
    with open(bad["corrupt"], "r+b") as f:
        f.seek(4096)
        f.write(bytes((i * 131 + 7) & 0xFF for i in range(min(8192, size - 4096))))
    bad["text"] = os.path.join(a.work, "text.swrec")
    open(bad["text"], "w").write("not a recording\n")
    bad["empty"] = os.path.join(a.work, "empty.swrec")
    open(bad["empty"], "w").close()
    bad["missing"] = os.path.join(a.work, "missing.swrec")
    commands = [
        ["info"], ["info", "--json"],
        ["export", "--csv", os.path.join(a.work, "bad_csv")],
        ["replay", "--dds", a.vendor[0], "--domain", str(a.domain), "--match-timeout", "0"],
    ]
    if a.with_analyze:
        commands.append(["analyze", "--out", os.path.join(a.work, "bad_analyze")])
    for kind, path in bad.items():
        for c in commands:
            r = run([a.swarm, c[0], path, *c[1:]])
            check(r.returncode in (1, 2),
                  f"swarm {c[0]} on a {kind} file: exit {r.returncode} (want 1 or 2)\n{r.stderr}")
            check("recording" in r.stderr and path in r.stderr,
                  f"swarm {c[0]} on a {kind} file: unclear error: {r.stderr!r}")
            log(f"{kind:9s} {c[0]:8s} -> {r.returncode}: {r.stderr.strip()}")


def close(a, b, path="summary"):
    """Recursive equality of JSON values, numbers to 1e-9 relative."""
    if isinstance(a, dict):
        check(isinstance(b, dict) and a.keys() == b.keys(), f"{path}: keys differ")
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        check(isinstance(b, list) and len(a) == len(b), f"{path}: lengths differ")
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        check(abs(a - b) <= 1e-9 * max(1.0, abs(a)), f"{path}: {a} != {b}")
    else:
        check(a == b, f"{path}: {a!r} != {b!r}")


def case_analyze(a):
    scenario = os.path.join(a.scenario_dir, "analyze_short.yaml")
    sim_dir, an_dir = os.path.join(a.work, "sim"), os.path.join(a.work, "analyze")
    rec = os.path.join(a.work, "from_sim.swrec")
    r = run([a.swarm, "sim", scenario, "--out", sim_dir], timeout=120)
    check(r.returncode == 0, f"swarm sim failed: {r.stderr}")
    r = run([a.traj2rec, os.path.join(sim_dir, "trajectory.csv"), scenario, rec, "3"])
    check(r.returncode == 0, f"trajectory_to_recording failed: {r.stderr}")
    r = run([a.swarm, "analyze", rec, "--out", an_dir], timeout=120)
    check(r.returncode == 0, f"swarm analyze failed: {r.stderr}")
    t_sim = open(os.path.join(sim_dir, "trajectory.csv")).read()
    t_an = open(os.path.join(an_dir, "trajectory.csv")).read()
    check(t_sim == t_an, "analyze's trajectory.csv differs from swarm sim's")
    s_sim = json.load(open(os.path.join(sim_dir, "summary.json")))
    s_an = json.load(open(os.path.join(an_dir, "summary.json")))
    compared = [k for k in ("phases", "global", "parameters", "constraints", "seed", "scenario")
                if k in s_sim]
    check("phases" in compared, f"summary.json of swarm sim has no phases: {list(s_sim)}")
    for k in compared:
        check(k in s_an, f"analyze's summary.json lacks '{k}'")
        close(s_sim[k], s_an[k], k)
    log(f"analyze: trajectory.csv identical, summary sections {compared} equal")
    # A recorder that lost the last states of two agents (as under real transport loss, issue
    # 19): by default the last frame holds only the agents whose last state arrived;
    # --full-frames keeps every agent in every frame and ends at the agents' common span;
    # --full-frames --hold 0.5 (what swarm launch does when every agent flew the whole run) keeps
    # the last frame, with the two agents' previous states held (advanced by their velocity).
    lines = t_sim.splitlines()
    t_last = lines[-1].split(",")[0]
    cut = [ln for ln in lines if not (ln.split(",")[0] == t_last and ln.split(",")[1] in ("0", "1"))]
    lossy_csv, lossy_rec = os.path.join(a.work, "lossy.csv"), os.path.join(a.work, "lossy.swrec")
    with open(lossy_csv, "w") as f:
        f.write("\n".join(cut) + "\n")
    r = run([a.traj2rec, lossy_csv, scenario, lossy_rec, "3"])
    check(r.returncode == 0, f"trajectory_to_recording (lossy) failed: {r.stderr}")
    counts = {}
    for mode, extra in (("partial", []), ("full", ["--full-frames"]),
                        ("hold", ["--full-frames", "--hold", "0.5"])):
        out = os.path.join(a.work, "lossy_" + mode)
        r = run([a.swarm, "analyze", lossy_rec, "--out", out] + extra, timeout=120)
        check(r.returncode == 0, f"swarm analyze {extra} failed: {r.stderr}")
        per_t = {}
        for ln in open(os.path.join(out, "trajectory.csv")).read().splitlines()[1:]:
            per_t.setdefault(ln.split(",")[0], set()).add(ln.split(",")[1])
        counts[mode] = per_t
    n = len(counts["full"][next(iter(counts["full"]))])
    check(n >= 3, f"expected >= 3 agents, got {n}")
    check(len(counts["partial"][t_last]) == n - 2,
          f"partial frames: last frame should miss 2 agents: {sorted(counts['partial'][t_last])}")
    check(t_last not in counts["full"] and all(len(v) == n for v in counts["full"].values()),
          "--full-frames: every frame must hold every agent and the last (partial) one be gone")
    log(f"analyze --full-frames: last frame {t_last} dropped, {len(counts['full'])} full frames")
    check(t_last in counts["hold"] and all(len(v) == n for v in counts["hold"].values())
          and len(counts["hold"]) == len(counts["full"]) + 1,
          "--full-frames --hold 0.5: every frame must hold every agent, the last one included")
    s_hold = json.load(open(os.path.join(a.work, "lossy_hold", "summary.json")))
    check(s_hold["recording"]["held_values"] == 2, f"held values: {s_hold['recording']}")
    for ps, ph in zip(s_sim["phases"], s_hold["phases"]):
        check([r["count"] for r in ps["rings"]] == [r["count"] for r in ph["rings"]],
              f"--hold: phase {ps['name']} rings {ph['rings']} vs {ps['rings']}")
        check(abs(ps["energy_end"] - ph["energy_end"]) <= 0.05 * abs(ps["energy_end"]) + 1e-3,
              f"--hold: phase {ps['name']} energy_end {ph['energy_end']} vs {ps['energy_end']}")
    log("analyze --full-frames --hold 0.5: last frame kept, phase-end rings/energy as swarm sim")
    # Without a scenario in the metadata: a clear usage error.
    bare = os.path.join(a.work, "bare.swrec")
    r = run([a.swarm, "record", "--out", bare, "--dds", "cyclonedds", "--domain", str(a.domain),
             "--duration", "0.2"])
    check(r.returncode == 0, f"record failed: {r.stderr}")
    r = run([a.swarm, "analyze", bare, "--out", os.path.join(a.work, "bare")])
    check(r.returncode == 2 and "scenario" in r.stderr, f"analyze without scenario: {r.stderr}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--swarm", required=True)
    ap.add_argument("--publisher", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--vendor", action="append", default=[])
    ap.add_argument("--rate", type=float, default=1.0)
    ap.add_argument("--with-analyze", action="store_true")
    ap.add_argument("--traj2rec")
    ap.add_argument("--scenario-dir")
    a = ap.parse_args()
    if not a.vendor:
        a.vendor = ["cyclonedds"]
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    try:
        {"record": case_record, "replay": case_replay, "sigkill": case_sigkill,
         "badfiles": case_badfiles, "analyze": case_analyze}[a.case](a)
    except AssertionError as e:
        print(f"FAIL: {e}", flush=True)
        return 1
    finally:
        cleanup()
    log("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
