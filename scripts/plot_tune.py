#!/usr/bin/env python3
"""Draws the front of an `fxsmc tune` folder: DIR/pareto.png and DIR/pareto.svg.

Usage: plot_tune.py DIR

Reads DIR/tune.json (objective names, the base configuration's own point), DIR/pareto.csv (the
feasible front) and DIR/history.csv (every evaluation: the feasible ones are drawn in grey).
Two objectives: one panel; more: one panel per pair; one objective: the objective of every
feasible evaluation against its index, the best marked. Started by `fxsmc tune` (apps/cmd_tune.cpp).
"""
import csv
import itertools
import json
import math
import os
import sys


def fail(msg):
    print(f"plot_tune: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_tune.py DIR")
    d = sys.argv[1]
    try:
        meta = json.load(open(os.path.join(d, "tune.json")))
        front = read_csv(os.path.join(d, "pareto.csv"))
        hist = read_csv(os.path.join(d, "history.csv"))
    except OSError as e:
        fail(f"{d} is not a finished tune folder ({e})")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    objs = meta["objectives"]
    base = meta.get("base_point")
    ok = [h for h in hist if h["status"] == "ok"]
    knee = meta.get("best", {}).get("knee")
    if len(objs) == 1:
        o = objs[0]
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([int(h["index"]) for h in ok], [number(h[o]) for h in ok], ".", color="0.6",
                label="feasible evaluations")
        if knee:
            ax.axhline(knee[o], color="C0", label=f"best {o} = {knee[o]:.6g}")
        if base and base.get("status") == "ok":
            ax.axhline(base[o], color="C3", ls="--", label=f"base configuration {base[o]:.6g}")
        ax.set_xlabel("evaluation")
        ax.set_ylabel(o)
        ax.legend()
    else:
        pairs = list(itertools.combinations(range(len(objs)), 2))
        cols = min(3, len(pairs))
        rows = (len(pairs) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols, 4.5 * rows), squeeze=False)
        for k, (i, j) in enumerate(pairs):
            ax = axes[k // cols][k % cols]
            a, b = objs[i], objs[j]
            ax.plot([number(h[a]) for h in ok], [number(h[b]) for h in ok], ".", color="0.75",
                    ms=3, label="feasible evaluations")
            pts = sorted((number(r[a]), number(r[b])) for r in front)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color="C0", ms=4,
                    label=f"front ({len(front)} points)")
            if knee:
                ax.plot(knee[a], knee[b], "*", color="C2", ms=14, label="knee point")
            if base and base.get("status") == "ok":
                ax.plot(base[a], base[b], "s", color="C3", ms=8, label="base configuration")
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            if all(number(r[b]) > 0 for r in front):
                ax.set_yscale("log")
            ax.legend(fontsize=8)
        for k in range(len(pairs), rows * cols):
            axes[k // cols][k % cols].axis("off")
    fig.suptitle(f"fxsmc tune: {os.path.basename(meta['spec'])} ({meta['algorithm']}, "
                 f"{meta['population']} x {meta['generations']})")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, f"pareto.{ext}"), dpi=100)


if __name__ == "__main__":
    main()
