#!/usr/bin/env python3
"""Checks that the code's includes follow the README's layer table.

The README holds a table between the markers `<!-- layers:begin -->` and `<!-- layers:end -->`:
one row per layer, `| layer | code | may include |`, the code given as path patterns (a pattern
ending in `/` is a folder; otherwise a glob on the path; the first row whose pattern matches a
file owns it). Every `#include "swarm/..."` of a tracked C++ file is resolved to the file it names
and so to that file's layer; an include of another layer must be listed in the including layer's
"may include" column, and every listed layer must really be included (an arrow in the table is an
include). Prints each violation with FILE:LINE and exits 1; exits 0 when the table and the code
agree. Tests, benchmarks and idl/ are outside the layers; any other source
must belong to a layer. Usage: scripts/check-layers.py [REPO_ROOT]  (the test lint.layers).
"""
import fnmatch
import re
import subprocess
import sys
from pathlib import Path

root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
readme = root / "README.md"
text = readme.read_text(encoding="utf-8")
m = re.search(r"<!-- layers:begin -->(.*?)<!-- layers:end -->", text, re.S)
if not m:
    print(f"{readme}: no layer table (<!-- layers:begin --> ... <!-- layers:end -->)")
    sys.exit(2)
start_line = text[: m.start()].count("\n") + 1

layers = []  # (name, patterns, allowed, readme line)
for offset, line in enumerate(m.group(1).splitlines()):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) != 3 or cells[0] in ("layer", "") or set(cells[0]) <= set("-: "):
        continue
    ticks = lambda s: re.findall(r"`([^`]+)`", s)
    name = ticks(cells[0])
    if len(name) != 1:
        print(f"{readme}:{start_line + offset}: layer name must be one `code` span: {cells[0]!r}")
        sys.exit(2)
    layers.append((name[0], ticks(cells[1]), set(ticks(cells[2])), start_line + offset))
names = {l[0] for l in layers}
for name, _, allowed, line in layers:
    for a in sorted(allowed - names):
        print(f"{readme}:{line}: layer `{name}` may include unknown layer `{a}`")
        sys.exit(2)


def layer_of(path):
    for name, patterns, _, _ in layers:
        for p in patterns:
            if (p.endswith("/") and path.startswith(p)) or fnmatch.fnmatch(path, p):
                return name
    return None


files = subprocess.check_output(["git", "-C", str(root), "ls-files", "*.cpp", "*.hpp", "*.h"],
                                text=True).split()
headers = {}
for f in files:
    hm = re.search(r"(?:^|/)include/(swarm/.+)$", f)
    if hm:
        headers.setdefault(hm.group(1), f)

errors = []
used = {}
# Tests, benchmarks and generated DDS code may include anything; every other source has a layer.
for f in files:
    if layer_of(f) is None and not f.startswith(("tests/", "bench/", "idl/")):
        errors.append(f"{f}: belongs to no layer of the README's table (add its folder to a row)")
include_re = re.compile(r'\s*#\s*include\s+"(swarm/[^"]+)"')
for f in files:
    owner = layer_of(f)
    if owner is None:
        continue
    allowed = next(l[2] for l in layers if l[0] == owner)
    for n, line in enumerate((root / f).read_text(encoding="utf-8").splitlines(), 1):
        im = include_re.match(line)
        if not im or im.group(1) not in headers:
            continue  # generated (idl) or system headers
        target = layer_of(headers[im.group(1)])
        if target is None or target == owner:
            continue
        used.setdefault(owner, set()).add(target)
        if target not in allowed:
            errors.append(f"{f}:{n}: layer `{owner}` includes `{target}` ({im.group(1)}), "
                          f"which the README's layer table does not allow")
for name, _, allowed, line in layers:
    for a in sorted(allowed - used.get(name, set())):
        errors.append(f"{readme}:{line}: layer `{name}` is said to include `{a}` but no file does")
for e in errors:
    print(e)
if errors:
    print(f"check-layers: {len(errors)} disagreement(s) between the code and README's layer table")
    sys.exit(1)
print(f"layers as in the README: {len(layers)} layers, {len(files)} files")
