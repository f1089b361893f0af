#!/usr/bin/env python3
"""Runs a command and checks its exit code, its stderr and the files it must write.

Usage: run_and_check.py --rc N [--stderr REGEX] [--stdout REGEX] [--file PATH]... [--sigint-after SECONDS]
                        [--json-true PATH:KEY] -- COMMAND...
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time


def main():
    argv = sys.argv[1:]
    if "--" not in argv:
        print("usage: run_and_check.py [options] -- COMMAND...")
        return 2
    split = argv.index("--")
    ap = argparse.ArgumentParser()
    ap.add_argument("--rc", type=int, required=True)
    ap.add_argument("--stderr", default=None)
    ap.add_argument("--stdout", default=None)
    ap.add_argument("--file", action="append", default=[])
    ap.add_argument("--sigint-after", type=float, default=None)
    ap.add_argument("--json-true", action="append", default=[])
    a = ap.parse_args(argv[:split])
    cmd = argv[split + 1:]

    for f in a.file:
        if os.path.exists(f):
            os.remove(f)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if a.sigint_after is not None:
        time.sleep(a.sigint_after)
        proc.send_signal(signal.SIGINT)
    try:
        out, errtext = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        print("FAIL: command timed out")
        return 1
    ok = True
    if proc.returncode != a.rc:
        print(f"FAIL: exit code {proc.returncode}, expected {a.rc}")
        ok = False
    if a.stderr is not None and not re.search(a.stderr, errtext):
        print(f"FAIL: stderr does not match /{a.stderr}/")
        ok = False
    if a.stdout is not None and not re.search(a.stdout, out):
        print(f"FAIL: stdout does not match /{a.stdout}/")
        ok = False
    for f in a.file:
        if not os.path.exists(f):
            print(f"FAIL: {f} was not written")
            ok = False
    for spec in a.json_true:
        path, key = spec.rsplit(":", 1)
        try:
            with open(path) as fh:
                if json.load(fh).get(key) is not True:
                    print(f"FAIL: {path}: '{key}' is not true")
                    ok = False
        except (OSError, ValueError) as e:
            print(f"FAIL: {path}: {e}")
            ok = False
    print("stderr:", errtext.strip()[-2000:])
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
