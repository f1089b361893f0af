#!/usr/bin/python3
"""Counts RTPS datagrams and submessages by kind on the loopback interface (issue 15).

Listens on an AF_PACKET socket bound to `lo` (root), keeps the UDP datagrams whose source or
destination port is in [PORT_LO, PORT_HI] (one DDS domain: 7400 + 250 d ... 7400 + 250 d + 249),
parses each RTPS message's submessage headers (RTPS 2.x: id, flags, octetsToNextHeader in the
byte order of flag bit 0) and, on SIGINT/SIGTERM, prints one JSON object: datagrams, bytes,
submessages per kind, and datagrams by their first non-INFO submessage kind.

    rtps-count.py --domain D [--out FILE]      # runs until SIGINT / SIGTERM

socket_drops_all_ports: packets the socket dropped because the script fell behind (any port;
the counts miss those). Loopback delivers every packet twice to a packet socket (outgoing and incoming); only the
incoming copy is counted, as tcpdump does.
"""
import argparse, json, signal, socket, struct, sys

KINDS = {0x01: "PAD", 0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x09: "INFO_TS",
         0x0c: "INFO_SRC", 0x0d: "INFO_REPLY_IP4", 0x0e: "INFO_DST", 0x0f: "INFO_REPLY",
         0x12: "NACK_FRAG", 0x13: "HEARTBEAT_FRAG", 0x15: "DATA", 0x16: "DATA_FRAG"}
INFO = {"PAD", "INFO_TS", "INFO_SRC", "INFO_REPLY_IP4", "INFO_DST", "INFO_REPLY"}
PACKET_OUTGOING = 4

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--domain", type=int, required=True)
ap.add_argument("--out")
a = ap.parse_args()
if not 0 <= a.domain <= 232:
    sys.exit(f"rtps-count.py: --domain {a.domain}: want 0..232")
lo_port, hi_port = 7400 + 250 * a.domain, 7400 + 250 * a.domain + 249

s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
s.bind(("lo", 0))
s.setsockopt(socket.SOL_SOCKET, 33, 64 << 20)  # SO_RCVBUFFORCE (root): past rmem_max
stop = False
def on_signal(*_):
    global stop
    stop = True
signal.signal(signal.SIGINT, on_signal)
signal.signal(signal.SIGTERM, on_signal)
s.settimeout(0.2)
print("ready", file=sys.stderr, flush=True)

datagrams = bytes_ = non_rtps = 0
sub, first = {}, {}
while not stop:
    try:
        pkt, addr = s.recvfrom(65600)
    except socket.timeout:
        continue
    except InterruptedError:
        continue
    if addr[2] == PACKET_OUTGOING or len(pkt) < 14 + 20 + 8:
        continue
    if pkt[12:14] != b"\x08\x00":
        continue
    ip = pkt[14:]
    ihl = (ip[0] & 0x0F) * 4
    if ip[9] != 17:
        continue
    udp = ip[ihl:]
    sport, dport = struct.unpack("!HH", udp[:4])
    if not (lo_port <= sport <= hi_port or lo_port <= dport <= hi_port):
        continue
    payload = udp[8:]
    datagrams += 1
    bytes_ += len(payload)
    if payload[:4] != b"RTPS":
        non_rtps += 1
        continue
    off, kind0 = 20, None
    while off + 4 <= len(payload):
        sid, flags = payload[off], payload[off + 1]
        n = struct.unpack("<H" if flags & 1 else ">H", payload[off + 2:off + 4])[0]
        k = KINDS.get(sid, f"0x{sid:02x}")
        sub[k] = sub.get(k, 0) + 1
        if kind0 is None and k not in INFO:
            kind0 = k
        if n == 0:
            break
        off += 4 + n
    first[kind0 or "INFO only"] = first.get(kind0 or "INFO only", 0) + 1

# PACKET_STATISTICS (struct tpacket_stats: packets, drops since the last read): the packets the
# socket lost because this script fell behind; the counts above miss that many, of all kinds.
_, dropped = struct.unpack("II", s.getsockopt(263, 6, 8))  # SOL_PACKET, PACKET_STATISTICS
out = json.dumps({"domain": a.domain, "socket_drops_all_ports": dropped, "datagrams": datagrams, "bytes": bytes_, "non_rtps": non_rtps,
                  "submessages": dict(sorted(sub.items())),
                  "datagrams_by_first_kind": dict(sorted(first.items()))})
if a.out:
    open(a.out, "w").write(out + "\n")
print(out)
