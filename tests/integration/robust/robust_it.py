#!/usr/bin/env python3
"""Robustness under bad input and faults (issue 16, docs/robustness.md): each case reproduces a
probe finding against the real `swarm` executable and asserts the fixed behaviour.

  robust_it.py CASE --swarm BIN --work DIR [--traj2rec BIN] [--domain D] [--source DIR]

Cases without DDS: analyze_absurd_t, export_escape, encoding, config_files, cli_numbers,
many_agents. With DDS (loopback, --domain): sigkill_launch_lockstep, sigkill_launch_realtime,
sigkill_sweep, recorder_dies, counters_unwritable.
"""
import argparse
import json
import os
import re
import shutil
import signal
import sqlite3
import struct
import subprocess
import sys
import time

FAILED = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILED.append(what)


def run(args, timeout=120, **kw):
    t0 = time.monotonic()
    c0 = os.times()
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout,
                       **kw)
    p.wall = time.monotonic() - t0
    c1 = os.times()
    # CPU seconds of the child (it was waited for): a cost bound that a loaded machine does not
    # stretch as it stretches the wall time.
    p.cpu = (c1.children_user - c0.children_user) + (c1.children_system - c0.children_system)
    return p


def expect(args, rc, pattern, what, timeout=60):
    p = run(args, timeout=timeout)
    out = p.stdout + p.stderr
    ok = p.returncode == rc and re.search(pattern, out) is not None
    check(ok, f"{what}: exit {p.returncode} (want {rc}), /{pattern}/")
    if not ok:
        print("  " + " ".join(str(a) for a in args) + "\n  " + out[-1500:].replace("\n", "\n  "))
    return p


TINY = """name: tiny
seed: 4
agents:
  count: 4
  init: {generator: uniform_box, box_min: [-4, -4, -4], box_max: [4, 4, 4],
         velocity: [1, 0, 0], min_separation: 2}
time: {dt: 0.02, duration: 4, output_interval: 0.1}
phases:
  - {t_start: 0, mu: 2, r: 4, c_r: 10, l_r: 1, c_h: 1, c_e: 1.5, l_e: 1.5, k: [1, 0, 0], u_x: 1}
"""


def tiny_recording(a, name):
    """A recording of `swarm sim` of TINY (trajectory -> recording, no DDS)."""
    d = os.path.join(a.work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    scen = os.path.join(d, "tiny.yaml")
    with open(scen, "w") as f:
        f.write(TINY)
    p = run([a.swarm, "sim", scen, "--out", os.path.join(d, "sim")])
    assert p.returncode == 0, p.stderr
    rec = os.path.join(d, "tiny.swrec")
    p = run([a.traj2rec, os.path.join(d, "sim", "trajectory.csv"), scen, rec, "4"])
    assert p.returncode == 0, p.stderr
    return d, rec


def set_state_t(rec, t, which="max"):
    """The issue's reproduction: overwrite t (bytes 28..35 of the CDR payload) of one state."""
    db = sqlite3.connect(rec)
    db.execute(
        f"UPDATE messages SET data = substr(data, 1, 28) || ? || substr(data, 37) WHERE id = "
        f"(SELECT {which}(id) FROM messages WHERE topic_id = (SELECT id FROM topics WHERE "
        f"name = 'swarm_state'))", (struct.pack("<d", t),))
    db.commit()
    db.close()


def case_analyze_absurd_t(a):
    # Finding 1: one state at t = 1e7 (or -1e9) ended `swarm analyze` with std::bad_alloc.
    for t, which in ((1e7, "max"), (-1e9, "min"), (1e300, "max")):
        d, rec = tiny_recording(a, "absurd_t")
        set_state_t(rec, t, which)
        out = os.path.join(d, "analysis")
        p = expect([a.swarm, "analyze", rec, "--out", out], 0,
                   r"1 state samples skipped .*t outside \[-1, 14\] s",
                   f"analyze with one state at t = {t:g}")
        if p.returncode == 0:
            s = json.load(open(os.path.join(out, "summary.json")))
            check(s["recording"]["states_skipped"] == 1, "summary counts the skipped state")
    # `analyze --dt 1e-6` hung building 4e6 frames x ...; now a bounded grid or a clear error.
    d, rec = tiny_recording(a, "tiny_dt")
    expect([a.swarm, "analyze", rec, "--out", os.path.join(d, "a"), "--dt", "1e-9"], 2,
           r"agent-frames, more than the limit", "analyze --dt 1e-9 is refused", timeout=30)
    expect([a.swarm, "analyze", rec, "--out", os.path.join(d, "a"), "--dt", "nan"], 2,
           r"--dt must be in", "analyze --dt nan is refused")


def case_export_escape(a):
    # Finding 6: topic names from the file became file names (../../X, absolute paths).
    d, rec = tiny_recording(a, "export")
    outside = os.path.join(a.work, "ESCAPED.csv")
    absolute = os.path.join(a.work, "ABSOLUTE")
    for f in (outside, absolute + ".csv"):
        if os.path.exists(f):
            os.remove(f)
    db = sqlite3.connect(rec)
    db.execute("UPDATE topics SET name = '../../ESCAPED' WHERE name = 'swarm_state'")
    db.execute("INSERT INTO topics (name, type_id) SELECT ?, type_id FROM topics WHERE name = "
               "'../../ESCAPED'", (absolute,))
    db.commit()
    db.close()
    csv_dir = os.path.join(d, "csv", "inner")
    p = expect([a.swarm, "export", rec, "--csv", csv_dir], 0, r"exported as", "export runs")
    check(not os.path.exists(outside), f"nothing written at {outside}")
    check(not os.path.exists(absolute + ".csv"), f"nothing written at {absolute}.csv")
    names = sorted(os.listdir(csv_dir)) if os.path.isdir(csv_dir) else []
    check("______ESCAPED.csv" in names, f"the topic is exported inside DIR: {names}")
    if "______ESCAPED.csv" in names:
        rows = open(os.path.join(csv_dir, "______ESCAPED.csv")).read().count("\n") - 1
        check(rows > 100, f"with its rows ({rows})")
    for n in names:
        check(os.path.dirname(os.path.realpath(os.path.join(csv_dir, n))) ==
              os.path.realpath(csv_dir), f"{n} is in DIR")


def case_encoding(a):
    d, rec = tiny_recording(a, "encoding")
    db = sqlite3.connect(rec)
    db.execute("UPDATE types SET encoding = 'cdr2_be'")
    db.commit()
    db.close()
    expect([a.swarm, "info", rec], 2, r"payload encoding 'cdr2_be', expected 'xcdr1'",
           "info refuses an unknown payload encoding")
    expect([a.swarm, "analyze", rec, "--out", os.path.join(d, "a")], 2,
           r"payload encoding 'cdr2_be'", "analyze refuses it too")


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def case_config_files(a):
    # Findings 5 and 8: duplicate keys, /dev/zero, huge files, non-scalar keys, tiny dt,
    # quoted numbers, several documents; and `swarm check` loading the airframe.
    d = os.path.join(a.work, "config")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    ok = write(os.path.join(d, "ok.yaml"), TINY)
    dup = write(os.path.join(d, "dup.yaml"), TINY.replace("seed: 4\n", "seed: 4\nseed: 5\n"))
    expect([a.swarm, "check", dup], 2, r"dup\.yaml:3: duplicate key 'seed' \(first at line 2\)",
           "scenario: duplicate key")
    expect([a.swarm, "sim", dup, "--out", os.path.join(d, "o")], 2, r"dup\.yaml:3: duplicate",
           "sim: duplicate key")
    expect([a.swarm, "check", "/dev/zero"], 2, r"/dev/zero: scenario file is not a regular file",
           "scenario /dev/zero refused at once", timeout=10)
    big = os.path.join(d, "big.yaml")
    with open(big, "w") as f:
        f.write(TINY)
        f.write(("#" + "x" * 1023 + "\n") * 5 * 1024)
    expect([a.swarm, "check", big], 2, r"more than the limit of", "a 5 MB scenario is refused")
    key = write(os.path.join(d, "key.yaml"), TINY + "? [a, b]\n: 1\n")
    expect([a.swarm, "check", key], 2, r"key\.yaml:10: a key must be a plain name, not a list",
           "non-scalar key: exit 2 with FILE:LINE (was exit 1 'fatal')")
    expect([a.swarm, "check", ok, "--set", "time.dt=1e-300"], 2,
           r"--set time\.dt=1e-300: field 'time\.dt': value 1e-300 out of range",
           "time.dt=1e-300: exit 2 (was exit 1 'fatal')")
    quoted = write(os.path.join(d, "quoted.yaml"), TINY.replace("seed: 4", "seed: \"4\""))
    expect([a.swarm, "check", quoted], 2, r"quoted\.yaml:2: field 'seed': value \"4\" is quoted",
           "quoted number refused")
    multi = write(os.path.join(d, "multi.yaml"), TINY + "---\n" + TINY)
    expect([a.swarm, "check", multi], 2, r"multi\.yaml:10: a second YAML document",
           "multi-document file refused")
    # The airframe: a duplicate key in it is found by `swarm check` (it did not load it).
    src = os.path.join(a.source, "plant", "airframes", "ultrastick25e.yaml")
    af = write(os.path.join(d, "af.yaml"), open(src).read() + "name: again\n")
    six = write(os.path.join(d, "six.yaml"),
                TINY + "vehicle: {model: linear6dof, airframe: af.yaml, trim_speed: 17}\n")
    expect([a.swarm, "check", six], 2, r"af\.yaml:\d+: duplicate key 'name'",
           "check loads vehicle.airframe and refuses its duplicate key")
    write(os.path.join(d, "af.yaml"), open(src).read())
    expect([a.swarm, "check", six], 0, r"airframe ", "check prints the airframe it loaded")
    expect([a.swarm, "plant", "/dev/zero"], 2, r"airframe file is not a regular file",
           "airframe /dev/zero refused", timeout=10)
    sweep = write(os.path.join(d, "sweep.yaml"),
                  "name: s\nscenario: ok.yaml\nseeds: [1]\nseeds: [2]\n"
                  "axes:\n  - {field: network.links.loss, values: [0]}\n")
    expect([a.swarm, "sweep", sweep, "--out", os.path.join(d, "sw"), "--engine", "sim",
            "--dry-run"], 2, r"sweep\.yaml:4: duplicate key 'seeds' \(first at line 3\)",
           "sweep: duplicate key")


def case_cli_numbers(a):
    # Finding 8: NaN and negative numbers on the command line were accepted.
    scen = os.path.join(a.source, "scenarios", "paper_table2_pointmass.yaml")
    out = os.path.join(a.work, "cli")
    for opt, val in (("--start-delay", "-1"), ("--start-delay", "nan"), ("--rtf", "nan"),
                     ("--wall-limit", "nan"), ("--wall-limit", "-5"), ("--grace", "inf")):
        expect([a.swarm, "launch", scen, "--out", out, opt, val], 2,
               rf"{opt}: value {re.escape(val)} (is not a finite number|out of range)",
               f"launch {opt} {val}")
    expect([a.swarm, "plant", os.path.join(a.source, "plant", "airframes", "ultrastick25e.yaml"),
            "--speed", "nan"], 2, r"--speed: value nan is not a finite number", "plant --speed nan")
    d, rec = tiny_recording(a, "cli_rec")
    expect([a.swarm, "replay", rec, "--rate", "1e-300"], 2, r"--rate .*must be in",
           "replay --rate 1e-300 (sent everything at once)")
    expect([a.swarm, "replay", rec, "--rate", "nan"], 2, r"--rate .*must be in", "replay --rate nan")


# CPU-second bounds of case_many_agents. Measured (22 Dec, docs/robustness.md): check with 50
# and 120 agents 1.4 and 2.8 CPU-s, sim with 3000 agents 5.0 CPU-s; the code before the fix
# (1114f01) 41.5, 99.9 and 24.6 CPU-s.
MANY_CHECK_CPU = {50: 10.0, 120: 20.0}
MANY_SIM_CPU = 15.0


def case_many_agents(a):
    # Finding 4: `swarm check` with 50 agents took 166 s in the ring-radius solver (minutes with
    # 100+); `swarm sim` with 3000 agents never finished summary.json. The timeouts bound the
    # wall time of a hang, the CPU bounds the cost (the old solver's passes from scratch).
    scen = os.path.join(a.source, "scenarios", "paper_table1.yaml")
    for n in (50, 120):
        p = expect([a.swarm, "check", scen, "--set", f"agents.count={n}"], 0,
                   r"double ring, force-balanced radii", f"check with {n} agents", timeout=100)
        print(f"  check {n} agents: {p.wall:.1f} s, {p.cpu:.1f} CPU-s")
        check(p.cpu < MANY_CHECK_CPU[n],
              f"check with {n} agents used {p.cpu:.1f} CPU-s (bound {MANY_CHECK_CPU[n]})")
    d = os.path.join(a.work, "many")
    shutil.rmtree(d, ignore_errors=True)
    p = expect([a.swarm, "sim", scen, "--set", "agents.count=3000", "--set", "time.duration=0.2",
                "--set", "time.output_interval=0.1", "--set", "agents.init.box_min=[-400,-400,-400]",
                "--set", "agents.init.box_max=[400,400,400]", "--out", d], 0, r"",
               "sim with 3000 agents", timeout=300)
    print(f"  sim 3000 agents: {p.wall:.1f} s, {p.cpu:.1f} CPU-s")
    check(os.path.exists(os.path.join(d, "summary.json")), "summary.json written")
    check(p.cpu < MANY_SIM_CPU,
          f"sim with 3000 agents used {p.cpu:.1f} CPU-s (bound {MANY_SIM_CPU})")


# ---- process trees (DDS cases): scripts/proctree.py, one reader of /proc ------------------
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "scripts"))
from proctree import alive, descendants  # noqa: E402


def tree(pid):
    """{pid: start time} of every descendant of pid."""
    return {p: start for p, (start, _) in descendants(pid).items()}


def wait_descendants(pid, at_least, timeout):
    t0 = time.monotonic()
    d = {}
    while time.monotonic() - t0 < timeout:
        d = tree(pid)
        if len(d) >= at_least:
            return d
        time.sleep(0.2)
    return d


def left_alive(kids):
    return sorted(p for p, start in kids.items() if alive(p, start))


def cleanup(kids):
    for p in left_alive(kids):
        try:
            os.kill(p, signal.SIGKILL)
        except OSError:
            pass


def sigkill_tree(a, args, want, what, settle=3.0):
    """Starts args, waits until `want` descendants run, SIGKILLs the parent, expects every
    descendant gone within 10 s (PR_SET_PDEATHSIG)."""
    proc = subprocess.Popen([str(x) for x in args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    kids = {}
    try:
        kids = wait_descendants(proc.pid, want, 90)
        check(len(kids) >= want, f"{what}: {len(kids)} descendants running (want >= {want})")
        time.sleep(settle)
        kids.update(tree(proc.pid))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        t0 = time.monotonic()
        while time.monotonic() - t0 < 10 and left_alive(kids):
            time.sleep(0.1)
        left = left_alive(kids)
        check(not left, f"{what}: SIGKILL of the parent leaves no child ({len(kids)} checked, "
                        f"left {left})")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        cleanup(kids)


def launch_args(a, out, time_mode, duration, extra=()):
    scen = os.path.join(a.source, "scenarios", "paper_table2_pointmass.yaml")
    args = [a.swarm, "launch", scen, "--agents", "3", "--dds", "cyclonedds", "--domain",
            str(a.domain), "--out", out, "--time", time_mode, "--duration", str(duration),
            "--no-progress", "--set", "time.dt=0.02"]
    return args + list(extra)


def case_sigkill_launch_lockstep(a):
    # Finding 3: SIGKILL of `swarm launch` left every child (recorder, supervisor, agents).
    out = os.path.join(a.work, "kill_lockstep")
    shutil.rmtree(out, ignore_errors=True)
    sigkill_tree(a, launch_args(a, out, "lockstep", 120, ["--rtf", "1"]), 5,
                 "lockstep launch")


def case_sigkill_launch_realtime(a):
    out = os.path.join(a.work, "kill_realtime")
    shutil.rmtree(out, ignore_errors=True)
    sigkill_tree(a, launch_args(a, out, "realtime", 120), 5, "realtime launch")


def case_sigkill_sweep(a):
    # A SIGKILLed lockstep sweep left its run's recorder writing into the run directory.
    d = os.path.join(a.work, "kill_sweep")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    scen = os.path.join(a.source, "scenarios", "paper_table2_pointmass.yaml")
    sweep = write(os.path.join(d, "s.yaml"),
                  f"name: k\nscenario: {scen}\nseeds: [1]\nvendor: cyclonedds\n"
                  "set: {time.dt: 0.02, time.duration: 200, agents.count: 3}\n"
                  "axes:\n  - {field: network.links.loss, values: [0]}\n")
    # sweep -> launch -> recorder + supervisor + 3 agents
    sigkill_tree(a, [a.swarm, "sweep", sweep, "--out", os.path.join(d, "out"), "--engine",
                     "lockstep", "--jobs", "1", "--domain-base", str(a.domain), "--no-progress"],
                 6, "lockstep sweep")


def case_recorder_dies(a):
    # Finding 7: the run went on 48 s after the recorder died.
    out = os.path.join(a.work, "recorder_dies")
    shutil.rmtree(out, ignore_errors=True)
    proc = subprocess.Popen([str(x) for x in launch_args(a, out, "realtime", 60)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    kids = {}
    try:
        kids = wait_descendants(proc.pid, 5, 90)
        rec = None
        for k in kids:
            try:
                cmd = open(f"/proc/{k}/cmdline").read().split("\0")
            except OSError:
                continue
            if len(cmd) > 1 and cmd[1] == "record":
                rec = k
        check(rec is not None, "the recorder runs")
        time.sleep(5)
        t0 = time.monotonic()
        if rec:
            os.kill(rec, signal.SIGKILL)
        text, _ = proc.communicate(timeout=60)
        took = time.monotonic() - t0
        check(proc.returncode == 1, f"launch exits 1 (got {proc.returncode})")
        check("the recorder exited during the run" in text, "the error names the recorder")
        check(took < 30, f"the run ended {took:.1f} s after the recorder died (duration 60 s)")
        left = left_alive(kids)
        check(not left, f"no child left ({left})")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        cleanup(kids)


def case_counters_unwritable(a):
    # Finding 7: agents whose counters.json could not be written exited 0.
    out = os.path.join(a.work, "counters")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(out, "agent_1.counters.json.tmp"))  # the file cannot be created
    p = run(launch_args(a, out, "lockstep", 2), timeout=200)
    text = p.stdout + p.stderr
    check(p.returncode == 1, f"launch exits 1 (got {p.returncode})")
    check(re.search(r"agent 1 failed \(exit 1\)", text) is not None, "agent 1 exits 1")
    log = open(os.path.join(out, "agent_1.log")).read()
    check("the final counters could not be written" in log, "its log says why")
    check(os.path.exists(os.path.join(out, "agent_0.counters.json")), "agent 0 wrote its file")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--swarm", required=True)
    ap.add_argument("--traj2rec")
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=110)
    ap.add_argument("--source", default=os.path.join(os.path.dirname(__file__), "..", "..", ".."))
    a = ap.parse_args()
    a.source = os.path.realpath(a.source)
    os.makedirs(a.work, exist_ok=True)
    globals()["case_" + a.case](a)
    if FAILED:
        print(f"{len(FAILED)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
