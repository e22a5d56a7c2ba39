#!/usr/bin/python3
"""Settling time against |e1(0)| per method (fxsmc settle): plot_settle.py settle.csv STEM -> STEM.png, STEM.svg.

Panels: the settling times of e1, x~1, Z and xi (all seven are in the CSV). A run that diverged, or
whose error is still (or again) outside tol in the last 1 % of t_end, counts as "not settled by t_f"
and is drawn as a cross above the grey t_f line.
The bounds of the fixed-time methods (paper's T = T1 + T2 and the exact one) are horizontal lines.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
stem = sys.argv[2]
for r in rows:  # a joint of a multi-joint plant (column "joint") is its own curve, METHOD.JOINT
    r["curve"] = f"{r['method']}.{r['joint']}" if r.get("joint") else r["method"]
methods = []
for r in rows:
    if r["curve"] not in methods:
        methods.append(r["curve"])
colors = {"ffsmc": "tab:blue", "ftsmc": "tab:red", "ofsmc": "tab:green"}
t_end = max(float(r["t_end"]) for r in rows if r["t_end"] not in ("", "nan"))
fig, axes = plt.subplots(1, 4, figsize=(16, 4.4), sharey=True)


def settled(r, col):
    return r["status"] == "ok" and r[col] != "" and float(r[col]) < 0.99 * t_end


for ax, col, title in ((axes[0], "T_e1", "e1 (tracking error)"), (axes[1], "T_xtilde1", "x~1 (state observer)"),
                       (axes[2], "T_Z", "Z (disturbance observer)"), (axes[3], "T_xi", "xi (DO surface)")):
    for m in methods:
        mr = [r for r in rows if r["curve"] == m]
        x = [float(r["e1_0"]) for r in mr if settled(r, col)]
        y = [max(float(r[col]), 1e-4) for r in mr if settled(r, col)]
        c = colors.get(m, None)
        ax.plot(x, y, "o-", color=c, label=m.upper(), ms=4)
        bad = [float(r["e1_0"]) for r in mr if not settled(r, col)]
        if bad:
            ax.plot(bad, [t_end * {"ffsmc": 1.3, "ftsmc": 1.7, "ofsmc": 2.2}.get(m, 1.3)] * len(bad), "x",
                    color=c, ms=7, label=f"{m.upper()}: not settled by t_f")
    drawn = set()
    for m in methods:
        r0 = next(r for r in rows if r["curve"] == m)
        if r0["bound_T_paper"] == "":
            continue
        for key, style, name in (("bound_T_paper", "--", "paper T = T1 + T2"), ("bound_T_exact", ":", "exact T")):
            v = float(r0[key])
            if (key, v) in drawn:
                continue
            drawn.add((key, v))
            ax.axhline(v, ls=style, color=colors.get(m, "k"), lw=1)
            if ax is axes[0]:
                k = len(drawn) - 1
                ax.text(float(rows[0]["e1_0"]), v * (2.2 ** (k // 2 + 1) if key == "bound_T_paper" else 0.45 ** (k // 2 + 1)),
                        f"{m.upper()} bound, {name} = {v:.4g} s", fontsize=7, color=colors.get(m, "k"))
    ax.axhline(t_end, color="0.6", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(5e-5, 3e6)
    ax.set_xlabel("|e1(0)| = |x1(0) - x1d(0)|  (rad)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
axes[0].set_ylabel(f"settling time (s), |error| <= {rows[0]['tol']} for good")
axes[3].legend(fontsize=7, loc="center left")
fig.suptitle("fxsmc settle: settling time vs initial error, Table 1 gains, h = 1e-3 s (grey line: t_f; "
             "floor 1e-4 s = settled at t = 0)", fontsize=11)
fig.tight_layout()
fig.savefig(stem + ".png", dpi=110)
fig.savefig(stem + ".svg")
