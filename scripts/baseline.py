#!/usr/bin/env python3
"""Record every output of every configuration, and compare two recordings value by value.

  scripts/baseline.py record DIR [--cli build/bin/fxsmc]   # run everything, keep the files
  scripts/baseline.py compare OLD NEW [--allow-growth run]  # numbers compared to the last bit

`record` runs `fxsmc simulate` on every run configuration under configs/ (and the two-link
folders), `fxsmc sweep` on every sweep spec under configs/sweeps and tests/data, `fxsmc settle` on
the settle specs and `fxsmc validate` on every file of tests/data/bad_configs and
tests/data/fuzz_regressions (their messages and exit codes). `compare` parses CSV cells and JSON
numbers as binary64 and requires them equal bit for bit (NaN equals NaN); CSV columns and JSON
keys that only one side has are reported, except JSON keys under `--allow-growth` objects (the
configuration echo in metrics.json may gain keys). It exits 1 on the first file set that differs
and lists every difference it found (at most 20 per file).
"""
import argparse
import json
import math
import re
import os
import struct
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_configs():
    out = []
    for sub in ("paper", "examples", "robustness"):
        out += sorted((ROOT / "configs" / sub).glob("*.toml"))
    return out


def record(dest: Path, cli: str) -> int:
    if dest.exists() and any(dest.iterdir()):
        sys.exit(f"baseline: {dest} is not empty")
    dest.mkdir(parents=True, exist_ok=True)
    log = {}

    def run(name, args):
        p = subprocess.run([cli] + args, cwd=ROOT, capture_output=True, text=True)
        log[name] = {"rc": p.returncode, "stdout": p.stdout, "stderr": p.stderr}

    for cfg in run_configs():
        rel = cfg.relative_to(ROOT)
        name = str(rel).replace("/", "__")
        run(name, ["simulate", str(rel), "--out", str(dest / "simulate" / name), "--force", "--mat"])
    for spec in sorted((ROOT / "configs" / "sweeps").glob("*.toml")) + sorted(
            (ROOT / "tests" / "data").glob("sweep_*.toml")):
        rel = spec.relative_to(ROOT)
        name = str(rel).replace("/", "__")
        cmd = "settle" if "settle" in spec.name else "sweep"
        run(name, [cmd, str(rel), "--out", str(dest / cmd / name)])
    run("reproduce", ["reproduce", "--out", str(dest / "reproduce"), "--no-figures", "--at", "1",
                      "5"])
    for folder in ("bad_configs", "fuzz_regressions"):
        for cfg in sorted((ROOT / "tests" / "data" / folder).glob("*.toml")):
            rel = cfg.relative_to(ROOT)
            run(str(rel), ["validate", str(rel)])
    (dest / "commands.json").write_text(json.dumps(log, indent=1, sort_keys=True))
    print(f"recorded {len(log)} commands into {dest}")
    return 0


def bits(s: str):
    try:
        v = float(s)
    except ValueError:
        return s
    if math.isnan(v):
        return "nan"
    return struct.pack("<d", v)


REL = []  # (relative difference, where) of every differing pair of finite numbers


def note_rel(x: str, y: str, where: str):
    try:
        a, b = float(x), float(y)
    except ValueError:
        return
    if math.isfinite(a) and math.isfinite(b) and a != b:
        REL.append((abs(a - b) / max(abs(a), abs(b)), where))


def cmp_csv(a: Path, b: Path, diffs):
    la = a.read_text().splitlines()
    lb = b.read_text().splitlines()
    ha, hb = la[0].split(","), lb[0].split(",")
    common = [c for c in ha if c in hb]
    for c in ha:
        if c not in hb:
            diffs.append(f"{b}: column {c} missing")
    for c in hb:
        if c not in ha:
            diffs.append(f"{b}: new column {c}")
    if len(la) != len(lb):
        diffs.append(f"{b}: {len(lb) - 1} rows, was {len(la) - 1}")
    ia = {c: ha.index(c) for c in common}
    ib = {c: hb.index(c) for c in common}
    for r, (ra, rb) in enumerate(zip(la[1:], lb[1:])):
        va, vb = ra.split(","), rb.split(",")
        for c in common:
            if bits(va[ia[c]]) != bits(vb[ib[c]]):
                note_rel(va[ia[c]], vb[ib[c]], f"{b.name} {c}")
                if len(diffs) <= 20:
                    diffs.append(f"{b}: row {r} column {c}: {va[ia[c]]} -> {vb[ib[c]]}")


def cmp_json(x, y, where, diffs, growth):
    if isinstance(x, dict) and isinstance(y, dict):
        grow = where.split(".")[-1] in growth
        for k in x:
            if k not in y:
                diffs.append(f"{where}.{k}: missing")
            else:
                cmp_json(x[k], y[k], f"{where}.{k}", diffs, growth)
        if not grow:
            for k in y:
                if k not in x:
                    diffs.append(f"{where}.{k}: new key")
    elif isinstance(x, list) and isinstance(y, list):
        if len(x) != len(y):
            diffs.append(f"{where}: length {len(x)} -> {len(y)}")
        for i, (p, q) in enumerate(zip(x, y)):
            cmp_json(p, q, f"{where}[{i}]", diffs, growth)
    elif isinstance(x, float) or isinstance(y, float):
        if not (isinstance(x, (int, float)) and isinstance(y, (int, float))) or bits(
                repr(float(x))) != bits(repr(float(y))):
            diffs.append(f"{where}: {x!r} -> {y!r}")
            if isinstance(x, (int, float)) and isinstance(y, (int, float)):
                note_rel(repr(float(x)), repr(float(y)), where)
    elif x != y:
        diffs.append(f"{where}: {x!r} -> {y!r}")


TIMING = re.compile(r"in [0-9.]+ s on (.*?) \([0-9.]+ runs/s\)")


def normalised(path: Path, root: Path) -> str:
    """The text with the recording's own folder and the sweep timings replaced by tokens."""
    text = path.read_text(errors="replace").replace(str(root.resolve()), "RECORDING")
    return TIMING.sub(r"in T s on \1 (R runs/s)", text)


def compare(old: Path, new: Path, growth) -> int:
    bad = 0
    files_a = sorted(p.relative_to(old) for p in old.rglob("*") if p.is_file())
    files_b = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
    for rel in files_a:
        if rel.suffix in (".mat", ".png", ".svg") or rel.name.startswith(".fxsmc"):
            continue
        diffs = []
        if rel not in files_b:
            diffs.append(f"{new / rel}: missing")
        elif rel.suffix == ".csv":
            cmp_csv(old / rel, new / rel, diffs)
        elif rel.suffix == ".json":
            cmp_json(json.loads(normalised(old / rel, old)),
                     json.loads(normalised(new / rel, new)), str(rel), diffs, growth)
        elif normalised(old / rel, old) != normalised(new / rel, new):
            diffs.append(f"{rel}: text differs")
        if diffs:
            bad += 1
            print(f"DIFF {rel}:")
            for d in diffs[:20]:
                print("   ", d)
    for rel in sorted(files_b - set(files_a)):
        print(f"NEW  {rel}")
    print(f"{len(files_a)} files compared, {bad} differ")
    if REL:
        worst = max(REL)
        metric = [r for r in REL if ".json" in r[1] or "results.csv" in r[1]]
        print(f"{len(REL)} numbers differ; largest relative difference {worst[0]:.3g} ({worst[1]})")
        if metric:
            w = max(metric)
            print(f"  in metrics (metrics.json, sweep results): {len(metric)} numbers, largest "
                  f"{w[0]:.3g} ({w[1]})")
    return 1 if bad else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("dir")
    r.add_argument("--cli", default=str(ROOT / "build" / "bin" / "fxsmc"))
    c = sub.add_parser("compare")
    c.add_argument("old")
    c.add_argument("new")
    c.add_argument("--allow-growth", action="append", default=[])
    a = ap.parse_args()
    if a.cmd == "record":
        return record(Path(a.dir).resolve(), a.cli)
    return compare(Path(a.old), Path(a.new), set(a.allow_growth))


if __name__ == "__main__":
    sys.exit(main())
