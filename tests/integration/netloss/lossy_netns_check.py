#!/usr/bin/env python3
"""Integration test of scripts/lossy-netns.sh (issue 19): real UDP loss in a network namespace.

Usage: lossy_netns_check.py SOURCE_DIR CASE
  drop     for p = 0 and p = 0.3: a sender and a receiver inside the namespace exchange 5000 UDP
           datagrams; the fraction the receiver misses lies in the binomial 99.9 % interval around
           p (p = 0: none is missed) and equals what the iptables counters say; the namespace is
           gone after the wrapper exits
  signals  SIGTERM and SIGINT of the wrapper: forwarded to the command, exit 143 / 130, namespace
           and command gone; after a SIGKILL of the wrapper the next start removes its namespace
  udp N    (internal) the sender/receiver run inside the namespace; prints a JSON line
Exits 77 (CTest SKIP) when not root or when network namespaces / iptables do not work here.
"""
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time

PREFIX = "sf19-it"  # namespace names of this test (issue 19's range)
SKIP = 77


def udp(n):
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    rx.bind(("127.0.0.1", 0))
    rx.setblocking(False)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    seen = set()

    def drain():
        while True:
            try:
                data = rx.recv(64)
            except BlockingIOError:
                return
            seen.add(int(data))

    for i in range(n):
        tx.sendto(str(i).encode(), rx.getsockname())
        if i % 64 == 63:
            drain()  # keep the socket buffer far from full: only the rule may drop
    deadline = time.monotonic() + 0.5
    while time.monotonic() < deadline:
        drain()
        time.sleep(0.01)
    print(json.dumps({"sent": n, "received": len(seen)}))


def namespaces():
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def ours():
    return [ns for ns in namespaces() if ns.startswith(PREFIX + "-")]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def wait_for(pred, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.05)
    fail("timed out waiting for " + what)


def binomial_interval(n, p, conf=0.999):
    """Two-sided interval of the count of successes of Binomial(n, p) holding >= conf."""
    if p == 0:
        return 0, 0
    # Exact: accumulate the pmf (log space) to find the tail quantiles.
    logpmf = [math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1)
              + k * math.log(p) + (n - k) * math.log1p(-p) for k in range(n + 1)]
    pmf = [math.exp(v) for v in logpmf]
    tail = (1 - conf) / 2
    lo, acc = 0, 0.0
    while acc + pmf[lo] <= tail:
        acc += pmf[lo]
        lo += 1
    hi, acc = n, 0.0
    while acc + pmf[hi] <= tail:
        acc += pmf[hi]
        hi -= 1
    return lo, hi


def wrapper(src, *args, stats=None, **kw):
    cmd = [os.path.join(src, "scripts", "lossy-netns.sh"), "--prefix", PREFIX]
    if stats:
        cmd += ["--stats", stats]
    return cmd + list(args)


def check_drop(src):
    n = 5000
    for p in (0.0, 0.3):
        stats = f"/tmp/{PREFIX}-{os.getpid()}-stats.json"
        cmd = wrapper(src, "--loss", str(p), "--", sys.executable, os.path.abspath(__file__),
                      src, "udp", str(n), stats=stats)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        if r.returncode != 0:
            fail(f"p={p}: wrapper exited {r.returncode}: {r.stderr.strip()}")
        got = json.loads(r.stdout.strip().splitlines()[-1])
        with open(stats) as f:
            st = json.load(f)
        os.unlink(stats)
        missed = got["sent"] - got["received"]
        lo, hi = binomial_interval(n, p)
        print(f"p={p}: {missed} of {n} datagrams lost ({missed / n:.4f}); 99.9 % interval "
              f"[{lo}, {hi}]; iptables: {st['udp_received']} received, {st['udp_dropped']} dropped")
        if not lo <= missed <= hi:
            fail(f"p={p}: {missed} lost, outside the binomial 99.9 % interval [{lo}, {hi}]")
        if st["udp_received"] != n or st["udp_dropped"] != missed:
            fail(f"p={p}: iptables counters {st} disagree with the receiver ({missed} lost)")
        if ours():
            fail(f"p={p}: namespaces left after a normal exit: {ours()}")


def check_signals(src):
    for sig, want in ((signal.SIGTERM, 143), (signal.SIGINT, 130)):
        marker = f"/tmp/{PREFIX}-{os.getpid()}-child"
        # The command records its pid and handles the signal like the swarm commands do
        # (exit 128 + signal); `sleep` would do too for SIGTERM.
        script = ("import os, signal, sys, time\n"
                  f"open({marker!r}, 'w').write(str(os.getpid()))\n"
                  f"signal.signal({int(sig)}, lambda *a: sys.exit({want}))\n"
                  "time.sleep(60)\n")
        p = subprocess.Popen(wrapper(src, "--loss", "0.1", "--", sys.executable, "-c", script))
        wait_for(lambda: os.path.exists(marker) and ours(), 10, "the namespace and the command")
        child = int(open(marker).read())
        os.unlink(marker)
        p.send_signal(sig)
        rc = p.wait(timeout=15)
        if rc != want:
            fail(f"{sig.name}: wrapper exited {rc}, expected {want} (the command's code)")
        if ours():
            fail(f"{sig.name}: namespace left: {ours()}")
        if os.path.exists(f"/proc/{child}"):
            fail(f"{sig.name}: command (pid {child}) still running")
        print(f"{sig.name}: exit {rc}, namespace removed, command gone")
    # SIGKILL: the wrapper cannot clean up; the command dies with it (parent-death signal), the
    # namespace stays until the next start removes it.
    marker = f"/tmp/{PREFIX}-{os.getpid()}-child"
    p = subprocess.Popen(wrapper(src, "--loss", "0", "--", "sh", "-c",
                                 f"echo $$ > {marker}; exec sleep 60"))
    wait_for(lambda: os.path.exists(marker) and os.path.getsize(marker) > 0 and ours(), 10,
             "the namespace and the command")
    child = int(open(marker).read())
    os.unlink(marker)
    stale = ours()
    p.kill()
    p.wait()
    wait_for(lambda: not os.path.exists(f"/proc/{child}"), 5, "the command to die with the wrapper")
    if ours() != stale:
        fail(f"after SIGKILL expected the namespace {stale} to remain, got {ours()}")
    r = subprocess.run(wrapper(src, "--loss", "0", "--", "true"), capture_output=True, text=True,
                       timeout=30)
    if r.returncode != 0 or "stale" not in r.stderr:
        fail(f"next start: exit {r.returncode}, stderr {r.stderr!r} (expected a stale removal)")
    if ours():
        fail(f"stale namespace not removed: {ours()}")
    print(f"SIGKILL: {stale[0]} left behind, removed by the next start")


def main():
    src, case = sys.argv[1], sys.argv[2]
    if case == "udp":
        udp(int(sys.argv[3]))
        return
    if os.geteuid() != 0:
        print("SKIP: needs root (ip netns, iptables)")
        sys.exit(SKIP)
    probe = subprocess.run(wrapper(src, "--loss", "0.5", "--", "true"), capture_output=True,
                           text=True)
    if probe.returncode != 0:
        print(f"SKIP: lossy-netns.sh cannot run here: {probe.stderr.strip()}")
        sys.exit(SKIP)
    {"drop": check_drop, "signals": check_signals}[case](src)
    print("PASS")


if __name__ == "__main__":
    main()
