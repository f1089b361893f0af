#!/usr/bin/env python3
"""Integration tests of DDS Security (issue 21, docs/security.md): real `swarm` processes over real
DDS on loopback, with a keystore made by `swarm keys`.

    run_security.py --swarm BIN --forge BIN --scenario YAML --case CASE --domain D --out DIR
                    [--keys DIR]

Cases:
  keystore          make the keystore the other cases use (`swarm keys DIR --agents 9`)
  rogue_<vendor>    a secured lockstep run (9 agents) while, on the same domain, a `swarm
                    supervisor` without keys with another schedule, a participant without keys
                    writing formation commands, and a participant with agent 3's identity
                    writing states as agent 5 (in its own partition) all run: the state hash is
                    the unattacked run's (= `swarm sim`), the unkeyed ones never match, the
                    forged states are dropped by their readers, and agent 3's identity is refused
                    a writer in agent 5's partition and a command writer. rogue_cyclonedds also
                    runs the same forger without security against an unsecured run (the control:
                    there the attack changes the run).
  replay_<vendor>   `swarm replay` of a recording into a secured domain reaches a secured
                    recorder only with an identity allowed to write (`replay`); without keys
                    nothing matches, with the recorder's identity the writers are refused.
  interop_mixed     a secured mixed swarm (`swarm launch --dds mixed`: even agent ids Cyclone,
                    odd ids Fast DDS, supervisor Fast DDS, launcher Cyclone) does not form on
                    these versions: the exact failure is asserted (see the function)
<vendor>: cyclonedds | fastdds.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


SHORT = ["--set", "phases[1].t_start=8", "--duration", "16"]
N_EXPECTED = 9 * (800 + 1)


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def states(s):
    st = s.get("states") or {}
    return st.get("count"), st.get("hash")


def start(cmd, log):
    print("$ " + " ".join(cmd), flush=True)
    f = open(log, "w")
    return subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT), f


def finish(proc, f, timeout):
    try:
        rc = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = proc.wait(10)
        rc = f"timeout ({rc})"
    f.close()
    with open(f.name) as g:
        return rc, g.read()


def lockstep_cmd(a, out, vendor, extra=(), secured=True, short=SHORT):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = [a.swarm, "launch", a.scenario, "--time", "lockstep", "--dds", vendor, "--domain",
           str(a.domain), "--seed", "7", "--out", out, "--no-progress", "--no-record"]
    if secured:
        cmd += ["--security", a.keys]
    return cmd + list(short) + list(extra)


def sim_hash(a, out):
    cmd = [a.swarm, "sim", a.scenario, "--seed", "7", "--out", out] + SHORT
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, timeout=120).returncode
    check(rc == 0, "swarm sim exits 0")
    return states(summary(out))


def forge(a, vendor, what, log, security=None, identity=None, partition=None, ident=5,
          seconds=10):
    cmd = [a.forge, "--dds", vendor, "--domain", str(a.domain), "--write", what, "--id",
           str(ident), "--seconds", str(seconds)]
    if security:
        cmd += ["--security", security, "--identity", identity]
    if partition:
        cmd += ["--partition", partition]
    return start(cmd, log)


def matched_of(text):
    for line in text.splitlines():
        if line.startswith("written "):
            return int(line.split()[3])
    return None


def case_keystore(a):
    if os.path.isdir(a.keys):
        shutil.rmtree(a.keys)
    t0 = time.monotonic()
    rc = subprocess.run([a.swarm, "keys", a.keys, "--agents", "9"], timeout=120).returncode
    check(rc == 0, f"swarm keys exits 0 ({time.monotonic() - t0:.1f} s)")
    for name in ["agent_0", "agent_8", "supervisor", "recorder", "launcher", "replay"]:
        check(os.path.isfile(os.path.join(a.keys, "identities", name, "permissions.p7s")),
              f"{name} has its signed permissions")


def case_rogue(a, vendor):
    os.makedirs(a.out, exist_ok=True)
    ref_count, ref_hash = sim_hash(a, os.path.join(a.out, "sim"))
    # Attackers' vendors: in the mixed swarm each comes from the other vendor than its target.
    rogue_vendor = "cyclonedds" if vendor == "mixed" else vendor
    forge_vendor = "fastdds" if vendor == "mixed" else vendor
    out = os.path.join(a.out, "attacked")
    # Paced (rtf 2: 8 s of wall time) so that the attackers are up during the run.
    launch, lf = start(lockstep_cmd(a, out, vendor, ["--rtf", "2"]),
                       os.path.join(a.out, "launch.log"))
    time.sleep(1.0)
    rogue, rf = start([a.swarm, "supervisor", "--scenario", a.scenario, "--dds", rogue_vendor,
                       "--domain", str(a.domain), "--time", "lockstep", "--seed", "7",
                       "--set", "phases[1].t_start=2", "--set", "phases[1].mu=0.9",
                       "--wait-timeout", "8", "--duration", "16", "--rtf", "5"],
                      os.path.join(a.out, "rogue_supervisor.log"))
    cmd_forger, cf = forge(a, rogue_vendor, "command", os.path.join(a.out, "forge_command.log"))
    as5, af = forge(a, forge_vendor, "state", os.path.join(a.out, "forge_as5.log"), a.keys,
                    "agent_3", "agent/3")
    rc_launch, launch_log = finish(launch, lf, 300)
    rc_rogue, rogue_log = finish(rogue, rf, 60)
    rc_cmd, cmd_log = finish(cmd_forger, cf, 60)
    rc_as5, as5_log = finish(as5, af, 60)
    check(rc_launch == 0, f"secured lockstep run under attack exits 0 ({rc_launch})")
    s = summary(out)
    count, h = states(s)
    check(count == N_EXPECTED, f"every state of every step hashed ({count} of {N_EXPECTED})")
    check(h == ref_hash, f"state hash under attack equals the unattacked run = swarm sim "
          f"({h} == {ref_hash})")
    lock = s.get("lockstep", {})
    check(lock.get("removed") == [] and lock.get("complete") is True,
          "complete, nobody removed")
    # The rogue time master (no keys) never saw an agent: "no agent announced", exit 1.
    check(rc_rogue == 1 and "no agent announced" in rogue_log,
          f"rogue supervisor without keys saw no agent (exit {rc_rogue})")
    check(rc_cmd == 0 and matched_of(cmd_log) == 0,
          f"command writer without keys matched no reader ({cmd_log.strip()})")
    # agent 3's identity may write states (in agent/3) and is matched, but what it writes as
    # agent 5 is dropped by every reader that checks the binding.
    check(rc_as5 == 0 and (matched_of(as5_log) or 0) > 0,
          f"agent_3 identity's state writer in agent/3 is matched ({as5_log.strip()})")
    forged = lock.get("forged_dropped", 0)
    agents_forged = 0
    for i in range(9):
        p = os.path.join(out, f"agent_{i}.counters.json")
        if os.path.isfile(p):
            with open(p) as f:
                agents_forged += json.load(f).get("traffic", {}).get("forged_dropped", 0)
    # Which readers the forger matched before the run ended depends on handshake timing (Fast
    # DDS under load: seconds per pair); that the forged states arrived and were dropped does not.
    check(forged + agents_forged > 0, f"the readers dropped the states of agent_3 claiming id 5 "
          f"(time master {forged}, agents {agents_forged})")
    # agent 3's identity is refused a writer in agent 5's partition and a command writer.
    for what, part in (("state", "agent/5"), ("command", None)):
        p, f = forge(a, forge_vendor, what, os.path.join(a.out, f"forge_refused_{what}.log"),
                     a.keys, "agent_3", part, seconds=1)
        rc, text = finish(p, f, 60)
        check(rc == 3, f"agent_3 identity refused a {what} writer"
              f"{' in ' + part if part else ''}: exit {rc}: {text.strip()[:200]}")
    if vendor == "cyclonedds":
        # The control: without security the same command forger does change the run.
        out = os.path.join(a.out, "unsecured_attacked")
        launch, lf = start(lockstep_cmd(a, out, vendor, ["--rtf", "2"], secured=False),
                           os.path.join(a.out, "unsecured_launch.log"))
        time.sleep(1.0)
        cmd_forger, cf = forge(a, vendor, "command", os.path.join(a.out, "unsecured_forge.log"))
        finish(launch, lf, 300)
        _, text = finish(cmd_forger, cf, 60)
        check((matched_of(text) or 0) > 0, f"unsecured: the forger matched ({text.strip()})")
        check(states(summary(out))[1] != ref_hash,
              "unsecured: the forged commands changed the run (hash differs)")


HANDSHAKE_ERROR = "Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer"


def case_interop_mixed(a):
    """A secured mixed swarm does not form on these versions (docs/security.md): where a Fast DDS
    2.9.1 participant sends the authentication handshake request, the Cyclone 0.10.2 replier
    rejects it (its begin_handshake_reply cannot decode the request's DH public key as an ASN.1
    integer) and that pair never authenticates. Asserted as measured, so that a fix upstream
    shows up here as a failure to update the documentation: not every agent becomes a member,
    only Cyclone processes log that error, no Fast DDS process logs a handshake failure, and
    same-vendor pairs authenticate (the Fast DDS time master has every Fast DDS agent)."""
    os.makedirs(a.out, exist_ok=True)
    out = os.path.join(a.out, "mixed")
    # Agents left out of the membership give up 15 s after the 30 s the time master waits.
    p, f = start(lockstep_cmd(a, out, "mixed", ["--agent-arg=--start-timeout",
                                                "--agent-arg=45"]),
                 os.path.join(a.out, "launch.log"))
    rc, launch_log = finish(p, f, 300)
    lock = summary(out).get("lockstep", {})
    members = lock.get("initial_members", [])
    check(len(members) < 9, f"secured mixed lockstep: {len(members)} of 9 agents became members "
          f"({members}; launch exit {rc})")
    check(all(i in members for i in (1, 3, 5, 7)),
          "every Fast DDS agent authenticated with the Fast DDS time master")
    cyclone_failed, fast_failed = [], []
    for i in range(9):
        with open(os.path.join(out, f"agent_{i}.log")) as g:
            text = g.read()
        if HANDSHAKE_ERROR in text:
            (cyclone_failed if i % 2 == 0 else fast_failed).append(i)
        if i % 2 == 1 and "handshake" in text.lower():
            fast_failed.append(i)
    with open(os.path.join(out, "supervisor.log")) as g:
        sup = g.read().lower()
    check(cyclone_failed != [], f"Cyclone agents {cyclone_failed} logged '{HANDSHAKE_ERROR}'")
    check(fast_failed == [] and "handshake" not in sup,
          f"no Fast DDS process logged a handshake error ({fast_failed})")
    check(all(i in members for i in range(0, 9, 2) if i not in cyclone_failed),
          "the Cyclone agents without that error are members (their Fast DDS pairs authenticated)")


def info(a, path):
    out = subprocess.check_output([a.swarm, "info", path, "--json"], timeout=60)
    j = json.loads(out)
    return {t["name"]: t["message_count"] for t in j.get("topics", [])}


def case_replay(a, vendor):
    os.makedirs(a.out, exist_ok=True)
    # A recording of a short secured run.
    src = os.path.join(a.out, "run")
    cmd = lockstep_cmd(a, src, vendor, ["--set", "agents.count=3"], short=["--duration", "4"])
    cmd.remove("--no-record")
    rc = subprocess.run(cmd, timeout=200, stdout=subprocess.DEVNULL).returncode
    check(rc == 0, f"secured recording run exits 0 ({rc})")
    rec = os.path.join(src, "record.swrec")
    recorded = info(a, rec)
    check(recorded.get("swarm_state", 0) >= 3 * 200, f"the record holds the states ({recorded})")
    player_vendor = "fastdds" if vendor == "mixed" else vendor
    recorder_vendor = "cyclonedds" if vendor == "mixed" else vendor
    for label, sec, want in (("no_keys", None, "none"), ("recorder_identity", "recorder", "refused"),
                             ("replay_identity", "replay", "all")):
        got = os.path.join(a.out, f"{label}.swrec")
        rcmd = [a.swarm, "record", "--out", got, "--overwrite", "--dds", recorder_vendor,
                "--domain", str(a.domain), "--duration", "8", "--security", a.keys]
        recorder, rf = start(rcmd, os.path.join(a.out, f"{label}.record.log"))
        time.sleep(1.5)
        pcmd = [a.swarm, "replay", rec, "--dds", player_vendor, "--domain", str(a.domain),
                "--rate", "4", "--match-timeout", "3"]
        if sec:
            pcmd += ["--security", a.keys, "--identity", sec]
        print("$ " + " ".join(pcmd), flush=True)
        p = subprocess.run(pcmd, timeout=60, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
        rc_rec, _ = finish(recorder, rf, 60)
        check(rc_rec == 0, f"{label}: secured recorder exits 0 ({rc_rec})")
        counts = info(a, got)
        if want == "none":
            check(sum(counts.values()) == 0, f"{label}: nothing reached the secured recorder "
                  f"({counts})")
        elif want == "refused":
            check(p.returncode != 0 and "permissions" in p.stdout,
                  f"{label}: replay refused its writers (exit {p.returncode}): "
                  f"{p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ''}")
            check(sum(counts.values()) == 0, f"{label}: nothing reached the recorder ({counts})")
        else:
            check(p.returncode == 0, f"{label}: replay exits 0 ({p.returncode})")
            # swarm_state is BEST_EFFORT: under load a sample may be lost on loopback UDP.
            check(counts.get("swarm_state", 0) >= 0.98 * recorded.get("swarm_state", 0),
                  f"{label}: the recorded states arrived ({counts.get('swarm_state')} of "
                  f"{recorded.get('swarm_state')}, at least 98 %)")
            check(counts.get("swarm_command", 0) >= 1, f"{label}: the commands arrived")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--swarm", required=True)
    p.add_argument("--forge", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--case", required=True)
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--keys", required=True)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    cases = {"keystore": lambda: case_keystore(a)}
    for v in ("cyclonedds", "fastdds"):
        cases[f"rogue_{v}"] = (lambda v=v: case_rogue(a, v))
        cases[f"replay_{v}"] = (lambda v=v: case_replay(a, v))
    cases["interop_mixed"] = lambda: case_interop_mixed(a)
    cases[a.case]()
    print(f"{a.case}: {len(FAILURES)} failure(s) in {time.time() - t0:.1f} s")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
