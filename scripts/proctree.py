"""The process tree from /proc (Linux), for the scripts and tests that check that a run leaves
no process behind: the fault campaign (scripts/faults.py), tests/integration/robust,
tests/integration/faults and tests/integration/dds. A process is named by its pid and its start
time (field 22 of /proc/PID/stat, clock ticks since boot), so a reused pid is not taken for it.
"""
import os


def proc_table():
    """{pid: (ppid, starttime, command line)} of every process."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                stat = f.read()
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        out[int(d)] = (int(fields[1]), int(fields[19]), cmd)
    return out


def descendants(pid, table=None):
    """{pid: (starttime, command line)} of every descendant of pid."""
    table = table or proc_table()
    out, todo = {}, [pid]
    while todo:
        p = todo.pop()
        for c, (pp, start, cmd) in table.items():
            if pp == p and c not in out:
                out[c] = (start, cmd)
                todo.append(c)
    return out


def child_with_word(pid, word, table=None):
    """The pid of a direct child of pid whose command line has the word ` word `, or None."""
    table = table or proc_table()
    for c, (pp, _, cmd) in table.items():
        if pp == pid and f" {word} " in cmd + " ":
            return c
    return None


def alive(pid, start):
    """pid is alive and is the same process (its start time), not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            stat = f.read()
    except OSError:
        return False
    fields = stat[stat.rindex(")") + 2:].split()
    return fields[0] != "Z" and int(fields[19]) == start
