#!/usr/bin/env python3
"""`swarm view --live` with Foxglove's own client, and `swarm record --format mcap` (issue 17).

Real processes over real DDS on loopback (domain range 56-65):
  1. `swarm view --live --dds cyclonedds --port 0 --ready-file F` (the Foxglove WebSocket server)
     and `swarm record --format mcap --dds fastdds` (straight to MCAP) start first;
  2. a 9-agent realtime `swarm launch` (mixed vendors, 50 Hz states) runs;
  3. tools/node/live-check.mjs connects with @foxglove/ws-protocol's FoxgloveClient (over `ws`):
     serverInfo, every channel advertised with its JSON schema, subscribe to swarm_state, every
     agent's states counted over a few seconds (asserted here: each agent >= 50 % of 50 Hz, as
     the machine may be loaded), finite positions, the scene channel streaming 9 UAVs,
     unsubscribe stops the states;
  4. bad clients (a non-WebSocket request, a frame that is not JSON) are refused / closed with a
     reason and the server keeps serving;
  5. SIGINT stops the live view cleanly (exit 0);
  6. the MCAP recording (zstd chunks) passes tools/node/mcap-check.mjs (CRCs of the decompressed
     chunks, index, seek) with per-channel
     counts equal to what the recorder says it stored; `swarm info` on it exits 2 naming MCAP.
"""
import argparse, base64, json, os, re, shutil, signal, socket, struct, subprocess, sys, time

ap = argparse.ArgumentParser()
ap.add_argument("--swarm", required=True)
ap.add_argument("--node", required=True)
ap.add_argument("--tools", required=True)
ap.add_argument("--source", required=True)
ap.add_argument("--work", required=True)
ap.add_argument("--domain", default="56")
ap.add_argument("--agents", type=int, default=9)
ap.add_argument("--seconds", type=float, default=5.0)
a = ap.parse_args()

for pkg in ("@foxglove/ws-protocol", "ws", "@mcap/core", "fzstd"):
    if not os.path.isdir(os.path.join(a.tools, "node_modules", pkg)):
        print(f"FAIL: {a.tools}/node_modules/{pkg} is missing: run scripts/setup.sh (npm ci in tools/node)")
        sys.exit(1)
fails = []
procs = []
shutil.rmtree(a.work, ignore_errors=True)
os.makedirs(a.work)


def start(cmd, name):
    print("+ " + " ".join(cmd), flush=True)
    log = open(os.path.join(a.work, name + ".log"), "w")
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    procs.append(p)
    return p


def log_of(name):
    return open(os.path.join(a.work, name + ".log")).read()


def cleanup():
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def finish():
    cleanup()
    for f in fails:
        print("FAIL: " + f)
    if fails:
        for name in ("live", "record", "launch"):
            path = os.path.join(a.work, name + ".log")
            if os.path.exists(path):
                print(f"--- {name}.log (tail)\n" + log_of(name)[-3000:])
        sys.exit(1)
    print("PASS")
    sys.exit(0)


try:
    ready = os.path.join(a.work, "port")
    live = start([a.swarm, "view", "--live", "--dds", "cyclonedds", "--domain", a.domain,
                  "--port", "0", "--ready-file", ready], "live")
    mcap = os.path.join(a.work, "run.mcap")
    rec = start([a.swarm, "record", "--format", "mcap", "--mcap-chunk-size", "65536",
                 "--mcap-compression", "zstd", "--out", mcap,
                 "--dds", "fastdds", "--domain", a.domain, "--duration", "60"], "record")
    deadline = time.time() + 30
    while not os.path.exists(ready) and time.time() < deadline and live.poll() is None:
        time.sleep(0.1)
    if not os.path.exists(ready):
        fails.append("swarm view --live never wrote its --ready-file")
        finish()
    port = int(open(ready).read().strip())
    print(f"live view on port {port}")

    scenario = os.path.join(a.source, "scenarios", "paper_table2_pointmass.yaml")
    launch = start([a.swarm, "launch", scenario, "--agents", str(a.agents), "--duration", "25",
                    "--dds", "mixed", "--domain", a.domain, "--seed", "4", "--no-record",
                    "--out", os.path.join(a.work, "run"), "--no-progress"], "launch")
    def cpu_s(pid):  # user + system CPU of a process [s]
        f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
        return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")
    cpu0, wall0 = cpu_s(live.pid), time.time()
    check = subprocess.run([a.node, os.path.join(a.tools, "live-check.mjs"), f"ws://127.0.0.1:{port}",
                            "--agents", str(a.agents), "--seconds", str(a.seconds), "--wait", "60",
                            "--settle", "3"], capture_output=True, text=True, timeout=120)
    live_cpu = (cpu_s(live.pid) - cpu0) / (time.time() - wall0)
    print(check.stdout.strip()[-2000:])
    print(check.stderr.strip()[-2000:])
    got = None
    if check.returncode != 0:
        fails.append(f"live-check failed: {check.stderr.strip()[-500:]}")
    else:
        got = json.loads(check.stdout.strip().splitlines()[-1])
        expected = 50.0 * got["window_s"]  # 50 Hz per agent
        low = [i for i, n in enumerate(got["per_agent"]) if n < 0.5 * expected]
        if low:
            fails.append(f"agents {low} delivered {[got['per_agent'][i] for i in low]} states in "
                         f"{got['window_s']:.2f} s (< 50 % of {expected:.0f})")
        if got["scene_updates"] < 1 or got["scene_uavs"] != a.agents:
            fails.append(f"scene: {got['scene_updates']} updates, {got['scene_uavs']} UAVs")
        print(f"live: {got['rate_per_s']:.0f} states/s delivered to the client "
              f"({a.agents} agents x 50 Hz = {50 * a.agents}), latency p50 "
              f"{got['latency_ms']['p50']:.1f} ms p95 {got['latency_ms']['p95']:.1f} ms (DDS reception "
              f"in the live view -> the client), CPU of swarm view --live {100 * live_cpu:.1f} % "
              f"of a core while serving")

    # Bad clients: a plain HTTP request gets 400 naming the missing upgrade ...
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n")
    resp = s.recv(4096).decode(errors="replace")
    s.close()
    if not resp.startswith("HTTP/1.1 400") or "Upgrade" not in resp:
        fails.append(f"plain HTTP request answered {resp[:80]!r}")
    # ... and a WebSocket client sending a text frame that is not JSON is closed with 1007.
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
               f"Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
    payload = b"{not json"
    mask = b"\x01\x02\x03\x04"
    s.sendall(bytes([0x81, 0x80 | len(payload)]) + mask +
              bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
    data = b""
    t_end = time.time() + 5
    while time.time() < t_end:
        try:
            chunk = s.recv(65536)
        except socket.timeout:
            break
        if not chunk:
            break
        data += chunk
    s.close()
    if b"101 Switching Protocols" not in data:
        fails.append("bad-JSON client: no 101 response")
    else:
        body = data[data.index(b"\r\n\r\n") + 4:]
        codes = []
        while len(body) >= 2:  # server frames: unmasked
            op, n = body[0] & 0x0F, body[1] & 0x7F
            at = 2
            if n == 126:
                n, at = struct.unpack(">H", body[2:4])[0], 4
            elif n == 127:
                n, at = struct.unpack(">Q", body[2:10])[0], 10
            if op == 8:
                codes.append(struct.unpack(">H", body[at:at + 2])[0])
            body = body[at + n:]
        if codes != [1007]:
            fails.append(f"bad-JSON client: close codes {codes}, expected [1007]")

    # SIGINT: clean stop.
    live.send_signal(signal.SIGINT)
    try:
        rc = live.wait(timeout=15)
    except subprocess.TimeoutExpired:
        rc = None
    live_log = log_of("live")
    if rc != 0:
        fails.append(f"swarm view --live exited {rc} after SIGINT")
    if "stopped after" not in live_log:
        fails.append("swarm view --live did not report its stop")
    if "not JSON" not in live_log or "Upgrade" not in live_log:
        fails.append("the live view did not log why it closed the bad clients")
    m = re.search(r"(\d+) messages from DDS.*?(\d+) frames to clients, (\d+) dropped", live_log)
    if m:
        print(f"live view: {m.group(0)}")

    # The launch ends by itself (RunControl stop); the recorder stops on it.
    try:
        launch.wait(timeout=120)
    except subprocess.TimeoutExpired:
        fails.append("swarm launch did not finish")
    try:
        rrc = rec.wait(timeout=30)
    except subprocess.TimeoutExpired:
        rec.send_signal(signal.SIGINT)
        rrc = rec.wait(timeout=15)
    rec_log = log_of("record")
    if rrc != 0:
        fails.append(f"swarm record --format mcap exited {rrc}")
    stored = {t: int(n) for t, n in re.findall(r"\s(swarm_\w+): (\d+) samples", rec_log)}
    print(f"recorder stored {stored}")
    mm = re.search(r"mcap: (\d+) messages written, (\d+) skipped.*?(\d+) bytes, ([\d.]+) s", rec_log)
    if not mm or int(mm.group(2)) != 0:
        fails.append(f"record --format mcap: {mm.group(0) if mm else 'no summary line'}")
    info = {"topics": [{"name": t, "message_count": n} for t, n in stored.items() if n > 0]}
    info_path = os.path.join(a.work, "stored.json")
    json.dump(info, open(info_path, "w"))
    r = subprocess.run([a.node, os.path.join(a.tools, "mcap-check.mjs"), mcap, "--info", info_path,
                        "--compression", "zstd"],
                       capture_output=True, text=True, timeout=180)
    print(r.stdout.strip()[-1500:])
    if r.returncode != 0:
        fails.append(f"mcap-check on the MCAP recording: {r.stderr.strip()[-500:]}")
    elif stored.get("swarm_state", 0) < a.agents * 50 * 5:
        fails.append(f"the MCAP recording holds only {stored.get('swarm_state')} states")
    else:
        res = json.loads(r.stdout.strip().splitlines()[-1])
        print(f"record --format mcap: {res['messages']} messages, {res['bytes']} bytes, "
              f"{res['chunks']} zstd chunks, {res['chunk_bytes']} -> {res['chunk_bytes_stored']} "
              f"bytes (ratio {res['chunk_bytes'] / res['chunk_bytes_stored']:.2f})")
    r = subprocess.run([a.swarm, "info", mcap], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "MCAP" not in r.stderr:
        fails.append(f"swarm info on an MCAP file: exit {r.returncode}, {r.stderr.strip()!r}")
except subprocess.TimeoutExpired as e:
    fails.append(f"timeout: {e}")
finish()
