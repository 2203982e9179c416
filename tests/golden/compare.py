"""Compares two golden output trees (run_golden.sh) number for number: every file, stdout, stderr
and exit code, with wall-clock times masked. Prints each difference; exit 1 when there is one.
   compare.py REFERENCE CANDIDATE"""
import json
import re
import sys
from pathlib import Path

MASKS = [
    (re.compile(r'"wall_seconds": [-0-9.e+]+'), '"wall_seconds": T'),
    (re.compile(r', [0-9.]+ s$', re.M), ', T s'),          # run's first line
    (re.compile(r'[0-9.]+ s wall'), 'T s wall'),
    (re.compile(r'"(wall|elapsed|seconds)[a-z_]*": ?[-0-9.e+]+'), '"wall": T'),
    (re.compile(r'in [0-9.]+ s\b'), 'in T s'),
    (re.compile(r'<td>[0-9.]+ s</td>'), '<td>T s</td>'),
]


def text(p):
    t = p.read_text(errors="replace")
    for rx, rep in MASKS:
        t = rx.sub(rep, t)
    return t


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k != "wall_seconds"}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def same_json(pa, pb):
    """summary.json and the Python results: the same values (every number to the bit), whatever
    the layout of the text."""
    try:
        return strip(json.loads(pa.read_text())) == strip(json.loads(pb.read_text()))
    except ValueError:
        return False


def main(a, b):
    a, b = Path(a), Path(b)
    fa = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    fb = {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    bad = 0
    for p in sorted(fa - fb):
        print(f"only in reference: {p}"); bad += 1
    for p in sorted(fb - fa):
        print(f"only in candidate: {p}"); bad += 1
    for p in sorted(fa & fb):
        if p.suffix == ".json" and same_json(a / p, b / p):
            continue
        x, y = text(a / p), text(b / p)
        if x != y:
            bad += 1
            xl, yl = x.splitlines(), y.splitlines()
            for i, (u, v) in enumerate(zip(xl, yl)):
                if u != v:
                    print(f"{p}:{i + 1}:\n  - {u[:300]}\n  + {v[:300]}")
                    break
            else:
                print(f"{p}: {len(xl)} lines against {len(yl)}")
    print(f"{len(fa & fb)} files compared, {bad} differ")
    return 1 if bad else 0


sys.exit(main(*sys.argv[1:3]))
