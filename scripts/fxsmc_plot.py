#!/usr/bin/python3
"""Draws the paper's Figs 3-9 (Section 5) from fxsmc run folders.

Usage:  fxsmc_plot.py [--out FIGDIR] [--dpi N] [--formats png,svg] DIR [DIR ...]

Each DIR is either a run folder (timeseries.csv + metrics.json, as written by `fxsmc simulate`)
or a folder whose sub-folders (one or two levels down) are run folders (`fxsmc reproduce`, or
a multi-joint run with joint1/, joint2/). Every run found is one line in every figure, with the
same colour and line style in all figures. Several DIRs compare their runs.

A multi-joint run (two-link, URDF: metrics.json has "joint_count") is drawn per joint: each
quantity gets one row of panels per joint ("joint j" on its y-axis), each row with that joint's
own reference, and the runs of several multi-joint DIRs are compared joint by joint.

Figures (one PNG and one SVG each, FIGDIR/figN.{png,svg}):
  fig3 x1, x^1, x1d   fig4 x2, x^2, x2d   fig5 x~1, x~2   fig6 e1, e2
  fig7 Z              fig8 d^ against d   fig9 u
Each quantity is one row of three panels: the whole run, the first second (transient) and a
short steady-state window where chattering shows.

A URDF run (its folder has links.csv: each link's frame origin over time, docs/robots.md) also
gets the arm's motion: FIGDIR/motion.{png,svg} (a stick figure of the links, joined parent to
child, at five instants, and the last link's path) and FIGDIR/motion.gif (the animation, drawn
with matplotlib's Pillow writer: Debian's python3-pil). A planar motion is drawn in its plane,
any other in 3-D. Several DIRs: FIGDIR/motion_<DIR>.{png,svg,gif}.

Image size (a contract the tests check): width = 12 in, height = 1.5 + 3.25 * rows in, at --dpi
(default 100): 1-row figures 1200 x 475 px, 2-row figures 1200 x 800 px.

When a run's transient peaks are more than 20 times the range after the first second (e.g. the
OFSMC control u), the whole-run panel's y-axis is clipped to the post-transient range, and says
so in the panel; the transient panel always shows the full range.

Exit status: 0 ok, 2 bad input (no runs, unreadable CSV), 4 matplotlib/numpy missing.
Needs only numpy and matplotlib (Debian: python3-numpy python3-matplotlib), and Pillow
(python3-pil) for a URDF run's motion.gif.
"""

import argparse
import json
import os
import sys

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 4

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the machine
    sys.stderr.write(
        f"fxsmc_plot: cannot import numpy/matplotlib ({exc}); install them with\n"
        "  sudo apt-get install python3-numpy python3-matplotlib   (or: make deps)\n"
    )
    sys.exit(EXIT_NO_MATPLOTLIB)

WIDTH_IN = 12.0
ROW_IN = 3.25
EXTRA_IN = 1.5  # title + legend (1.5 and 3.25 are exact in binary: whole pixel sizes)
CLIP_RATIO = 20.0  # whole-run panel: clip y to the post-transient range when the peaks are this much larger

# Fixed style of the paper's three methods (the same in every figure and every invocation);
# other runs take the next free palette entry and line style in the order they are given.
# (colour, line style, line width, z-order); OFSMC is solid, thinner and drawn underneath: its
# chattering is unreadable with a dash pattern and would hide the others.
KNOWN = {
    "ffsmc": ("#1f77b4", "-", 1.3, 2),
    "ftsmc": ("#2ca02c", "--", 1.3, 2),
    "ofsmc": ("#d62728", "-", 1.0, 1),
}
PALETTE = ["#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]
STYLES = ["-", "--", "-.", (0, (3, 1, 1, 1, 1, 1)), (0, (5, 2)), (0, (1, 1))]

UNIT = {
    "x1": "rad", "x2": "rad/s", "xtilde1": "rad", "xtilde2": "rad/s", "e1": "rad", "e2": "rad/s",
    "Z": "rad/s$^2$", "d": "rad/s$^2$", "u": "N m",
}



def read_table(csv):
    """The header and the rows (2-D) of a CSV fxsmc wrote; a clear error when it cannot."""
    try:
        with open(csv, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        return header, np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        raise SystemExit(f"fxsmc_plot: error: cannot read {csv}: {exc}") from None


class Run:
    def __init__(self, path, label):
        self.path = path
        self.label = label
        csv = os.path.join(path, "timeseries.csv")
        header, data = read_table(csv)
        if data.shape[0] < 2 or data.shape[1] != len(header):
            raise SystemExit(f"fxsmc_plot: error: {csv}: {data.shape[0]} rows of {data.shape[1]} values "
                             f"for {len(header)} header columns")
        self.col = {name: data[:, i] for i, name in enumerate(header)}
        need = ["t", "x1", "x2", "x1d", "x2d", "xhat1", "xhat2", "d", "dhat", "u", "e1", "e2",
                "xtilde1", "xtilde2", "Z"]
        lack = [c for c in need if c not in self.col]
        if lack:
            raise SystemExit(f"fxsmc_plot: error: {csv} lacks column(s) {', '.join(lack)}")
        self.oracle = "ORACLE_DIAGNOSTIC" in self.col
        self.meta = {}
        mj = os.path.join(path, "metrics.json")
        if os.path.exists(mj):
            with open(mj, encoding="utf-8") as f:
                self.meta = json.load(f)
        self.joint = None  # j (from 1) of a multi-joint run's joint<j>/ folder, drawn per joint
        self.method = self.meta.get("run", {}).get("method", "")
        self.partial = bool(self.meta.get("partial", False))
        self.color = None
        self.style = None
        self.lw = 1.3
        self.z = 2

    @property
    def display(self):
        s = self.label.upper() if self.label.lower() in KNOWN else self.label
        if self.oracle:
            s += " [ORACLE diagnostic]"
        if self.partial:
            s += " [diverged, partial]"
        return s


def is_run(path):
    """A single-joint run folder; a multi-joint folder (metrics.json has "joint_count") is not:
    its joint1/, joint2/ sub-folders are the runs."""
    if not os.path.isfile(os.path.join(path, "timeseries.csv")):
        return False
    try:
        with open(os.path.join(path, "metrics.json")) as f:
            return "joint_count" not in json.load(f)
    except (OSError, ValueError):
        return True


def find_runs(root):
    """[(path, label)] of the run folders at root, or one or two levels below it."""
    if is_run(root):
        return [(root, os.path.basename(os.path.normpath(root)) or root)]
    found = []
    for depth in (1, 2):
        for dirpath, dirnames, _ in os.walk(root):
            dirnames.sort()
            rel = os.path.relpath(dirpath, root)
            level = 0 if rel == "." else rel.count(os.sep) + 1
            if level == depth and is_run(dirpath):
                found.append((dirpath, rel))
            if level >= depth:
                dirnames[:] = []
        if found:
            break
    return found


def collect(dirs):
    runs = []
    for d in dirs:
        if not os.path.isdir(d):
            raise SystemExit(f"fxsmc_plot: error: {d} is not a folder")
        found = find_runs(d)
        if not found:
            raise SystemExit(f"fxsmc_plot: error: {d} holds no run (no timeseries.csv in it or in its "
                             "sub-folders)")
        prefix = len(dirs) > 1 and not is_run(d)
        base = os.path.basename(os.path.normpath(d))
        for path, label in found:
            run = Run(path, f"{base}/{label}" if prefix else label)
            parent = os.path.dirname(os.path.normpath(path))
            leaf = os.path.basename(os.path.normpath(path))
            if leaf.startswith("joint") and leaf[5:].isdigit() and not is_run(parent) \
                    and os.path.isfile(os.path.join(parent, "metrics.json")):
                run.joint = int(leaf[5:])  # the multi-joint run is one run, drawn per joint
                up = os.path.dirname(label) if os.sep in label else ""
                run.label = up or os.path.basename(parent) or parent
                if prefix:
                    run.label = f"{base}/{up}" if up else base
            runs.append(run)
    per_joint = bool(runs) and all(r.joint is not None for r in runs)
    if not per_joint:  # mixed with single-joint runs: every joint is a run of its own
        for r in runs:
            if r.joint is not None:
                r.label = f"{r.label}/joint{r.joint}"
                r.joint = None
    keys = [(r.label, r.joint) for r in runs]
    for r in runs:  # disambiguate equal labels by their folder
        if keys.count((r.label, r.joint)) > 1:
            r.label = os.path.normpath(r.path)
    used_colors, used_styles = set(), set()
    for r in runs:
        key = r.label.lower()
        if key in KNOWN and KNOWN[key][0] not in used_colors:
            r.color, r.style, r.lw, r.z = KNOWN[key]
            used_colors.add(r.color)
            used_styles.add(KNOWN[key][1])
    free_c = [c for c in PALETTE if c not in used_colors] + PALETTE
    free_s = [s for s in STYLES if s not in used_styles] + STYLES
    k = 0
    style_of = {}  # one colour and style per run label: a multi-joint run's joints share them
    for r in runs:
        if r.color is not None:
            style_of.setdefault(r.label, (r.color, r.style, r.lw, r.z))
    for r in runs:
        if r.label in style_of:
            r.color, r.style, r.lw, r.z = style_of[r.label]
        elif r.color is None:
            r.color, r.style = free_c[k % len(free_c)], free_s[k % len(free_s)]
            style_of[r.label] = (r.color, r.style, r.lw, r.z)
            k += 1
    return runs


def windows(runs, start_len, steady_len):
    t0 = min(r.col["t"][0] for r in runs)
    tf = max(r.col["t"][-1] for r in runs)
    span = tf - t0
    start = (t0, t0 + min(start_len, span))
    steady_from = min(float(r.meta.get("run", {}).get("steady_from", 1.0)) for r in runs)
    # steady window: from mid-run, or from steady_from (metrics.steady_from) when the run is short
    if span > 2.0 * steady_from or steady_from >= span:
        ts = t0 + 0.5 * span
    else:
        ts = t0 + steady_from
    te = min(tf, ts + steady_len)
    return start, (ts, te)


def envelope(t, y, bins):
    """Min/max decimation for a panel about `bins` pixels wide: each bin of samples keeps its
    first/last-in-time minimum and maximum, so the drawn envelope (peaks, chattering band) is
    the one the full series would draw at that width, with far fewer vertices to render."""
    n = t.size
    per = n // bins
    if per < 4:
        return t, y
    m = per * bins
    tb, yb = t[:m].reshape(bins, per), y[:m].reshape(bins, per)
    lo, hi = yb.argmin(axis=1), yb.argmax(axis=1)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    rows = np.arange(bins)
    tt = np.stack([tb[rows, first], tb[rows, second]], axis=1).ravel()
    yy = np.stack([yb[rows, first], yb[rows, second]], axis=1).ravel()
    return np.concatenate([tt, t[m:]]), np.concatenate([yy, y[m:]])


def limits(arrays, margin=0.06):
    lo = min(float(np.min(a)) for a in arrays if a.size)
    hi = max(float(np.max(a)) for a in arrays if a.size)
    if hi - lo < 1e-12:
        pad = max(abs(hi), 1.0) * 0.05
    else:
        pad = (hi - lo) * margin
    return lo - pad, hi + pad


# A panel row: (ylabel, [(column, role, legend name)]); role "main" uses the run's style,
# "est" the run's colour thinner/dotted, "ref" is drawn once in black.
FIGURES = {
    "fig3": ("Fig. 3: angle x$_1$, its estimate $\\hat{x}_1$ and reference x$_{1d}$",
             [("x$_1$, $\\hat{x}_1$, x$_{1d}$ [rad]", [("x1", "main", "x$_1$"), ("xhat1", "est", "$\\hat{x}_1$"),
                                                    ("x1d", "ref", "x$_{1d}$ (reference)")])]),
    "fig4": ("Fig. 4: angular velocity x$_2$, its estimate $\\hat{x}_2$ and reference x$_{2d}$",
             [("x$_2$, $\\hat{x}_2$, x$_{2d}$ [rad/s]", [("x2", "main", "x$_2$"), ("xhat2", "est", "$\\hat{x}_2$"),
                                                      ("x2d", "ref", "x$_{2d}$ (reference)")])]),
    "fig5": ("Fig. 5: state estimation errors $\\tilde{x}_1 = \\hat{x}_1 - x_1$, $\\tilde{x}_2 = \\hat{x}_2 - x_2$ (as logged)",
             [("$\\tilde{x}_1$ [rad]", [("xtilde1", "main", "$\\tilde{x}_1$")]),
              ("$\\tilde{x}_2$ [rad/s]", [("xtilde2", "main", "$\\tilde{x}_2$")])]),
    "fig6": ("Fig. 6: tracking errors e$_1$, e$_2$",
             [("e$_1$ [rad]", [("e1", "main", "e$_1$")]), ("e$_2$ [rad/s]", [("e2", "main", "e$_2$")])]),
    "fig7": ("Fig. 7: disturbance-observer error Z",
             [("Z [rad/s$^2$]", [("Z", "main", "Z")])]),
    "fig8": ("Fig. 8: estimated disturbance $\\hat{d}$ against the true d",
             [("$\\hat{d}$, d [rad/s$^2$]", [("dhat", "main", "$\\hat{d}$"), ("d", "est", "d (true)")])]),
    "fig9": ("Fig. 9: control signal u",
             [("u [N m]", [("u", "main", "u")])]),
}



def save_figure(fig, out_dir, stem, formats, dpi):
    """Writes out_dir/stem.<fmt> for each format, each through a temporary file (never half a
    figure); returns the paths."""
    written = []
    for fmt in formats:
        path = os.path.join(out_dir, f"{stem}.{fmt}")
        tmp = f"{path}.tmp-{os.getpid()}.{fmt}"
        fig.savefig(tmp, dpi=dpi, format=fmt)
        os.replace(tmp, path)
        written.append(path)
    return written


def units_of(runs):
    """(position unit, input unit) of the runs' configurations (metrics.json "run"."plant")."""
    def unit(key, default):
        found = {r.meta.get("run", {}).get("plant", {}).get(key, default) or default for r in runs}
        return found.pop() if len(found) == 1 else default
    return unit("position_unit", "rad"), unit("input_unit", "N m")


def draw(name, runs, wins, out_dir, dpi, formats):
    title, rows = FIGURES[name]
    # Per joint (multi-joint runs): each row once per joint, with that joint's runs only.
    joints = sorted({r.joint for r in runs if r.joint is not None})
    if joints:
        rows = [(f"joint {j}: {ylabel}", series, j) for j in joints for ylabel, series in rows]
        title += " (per joint)"
    else:
        rows = [(ylabel, series, None) for ylabel, series in rows]
    # The configuration's units (plant.position_unit, plant.input_unit; labels only) when every
    # run states the same ones; the built-in plant's rad and N m otherwise.
    pos, inp = units_of(runs)
    rows = [(ylabel.replace("[rad", f"[{pos}").replace("[N m]", f"[{inp}]"), series, joint)
            for ylabel, series, joint in rows]
    labels_seen = []
    for r in runs:
        if r.label not in labels_seen:
            labels_seen.append(r.label)
    legend_runs = [next(r for r in runs if r.label == lab) for lab in labels_seen]
    nrows = len(rows)
    height = EXTRA_IN + ROW_IN * nrows
    (s0, s1), (w0, w1) = wins
    # legend layout: one column per run (main + estimate stacked), the reference first
    n_per_run = max(sum(1 for _, role, _ in series if role != "ref") for _, series, _ in rows)
    has_ref = any(role == "ref" for _, series, _ in rows for _, role, _ in series)
    ncol = len(legend_runs) + (1 if has_ref else 0)
    leg_rows = n_per_run
    while ncol > 6:  # many runs: wrap
        ncol = (ncol + 1) // 2
        leg_rows *= 2
    top_in = 0.5 + 0.26 * leg_rows + 0.5
    fig = plt.figure(figsize=(WIDTH_IN, height), dpi=dpi)
    gs = fig.add_gridspec(nrows, 3, width_ratios=[2.2, 1, 1], left=0.07, right=0.985,
                          bottom=0.55 / height, top=1.0 - top_in / height, hspace=0.45, wspace=0.22)
    ref_handles, run_handles = {}, {r.label: [] for r in runs}
    for ri, (ylabel, series, joint) in enumerate(rows):
        spans = [None, (s0, s1), (w0, w1)]
        for ci in range(3):
            ax = fig.add_subplot(gs[ri, ci])
            shown, after = [], []
            ref_drawn = False
            for r in runs:
                if r.joint != joint:
                    continue
                t = r.col["t"]
                m = np.ones_like(t, dtype=bool) if spans[ci] is None else (t >= spans[ci][0]) & (t <= spans[ci][1])
                if not m.any():
                    continue
                # the whole-run panel is ~600 px wide at dpi 100: draw its min/max envelope
                bins = int(6.5 * dpi) if ci == 0 else 0
                for col, role, legend in series:
                    y = r.col[col][m]
                    tp, yp = envelope(t[m], y, bins) if bins else (t[m], y)
                    if role == "ref":
                        if ref_drawn:
                            continue
                        ref_drawn = True
                        h, = ax.plot(tp, yp, color="black", lw=1.0, ls=(0, (4, 2)), alpha=0.8, zorder=4)
                        ref_handles.setdefault(legend, h)
                    elif role == "est":
                        h, = ax.plot(tp, yp, color=r.color, lw=0.9, ls=":", alpha=0.95, zorder=3)
                        key = f"{legend} {r.display}"
                    else:
                        h, = ax.plot(tp, yp, color=r.color, lw=r.lw, ls=r.style, zorder=r.z)
                        key = f"{legend} {r.display}" if len(series) > 1 else r.display
                    if role != "ref" and ci == 0 and key not in [k for k, _ in run_handles[r.label]]:
                        run_handles[r.label].append((key, h))
                    shown.append(y)
                    after.append(y[t[m] >= s1])
            if spans[ci] is not None:
                ax.set_xlim(*spans[ci])
            if shown:
                lo, hi = limits(shown)
                if ci == 0 and any(a.size for a in after):
                    alo, ahi = limits([a for a in after if a.size], margin=0.1)
                    if (hi - lo) > CLIP_RATIO * (ahi - alo):
                        ax.text(0.99, 0.97, f"y clipped to t > {s1:g} s; full range {lo:.3g} to {hi:.3g} "
                                "in the transient panel", transform=ax.transAxes, ha="right", va="top", fontsize=7,
                                bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.9, pad=2), zorder=10)
                        lo, hi = alo, ahi
                ax.set_ylim(lo, hi)
            ax.grid(True, lw=0.4, alpha=0.5)
            ax.tick_params(labelsize=8)
            ax.set_xlabel("t [s]", fontsize=9)
            if ci == 0:
                ax.set_ylabel(ylabel, fontsize=10)
            if ri == 0:
                ax.set_title(["whole run", f"transient {s0:g}-{s1:g} s",
                              f"steady state {w0:g}-{w1:g} s (zoom)"][ci], fontsize=9, pad=16)
    fig.suptitle(title, fontsize=12, y=1.0 - 0.1 / height, va="top")
    handles, labels = [], []
    blank = matplotlib.lines.Line2D([], [], linestyle="none")
    if has_ref:
        for k, h in ref_handles.items():
            handles.append(h)
            labels.append(k)
        while len(handles) % n_per_run:
            handles.append(blank)
            labels.append("")
    for r in legend_runs:
        entries = run_handles[r.label]
        for k, h in entries:
            handles.append(h)
            labels.append(k)
        for _ in range(n_per_run - len(entries)):
            handles.append(blank)
            labels.append("")
    fig.legend(handles, labels, loc="upper center", ncol=ncol, fontsize=9, frameon=False,
               bbox_to_anchor=(0.5, 1.0 - 0.45 / height), handlelength=3.0, columnspacing=2.0)
    written = save_figure(fig, out_dir, name, formats, dpi)
    plt.close(fig)
    return written


# --- A URDF run's motion (links.csv) ------------------------------------------------------------
MOTION_INSTANTS = 5  # stick figures in motion.png
GIF_FRAMES = 60      # at most, evenly spaced over the run
GIF_FPS = 15


class Motion:
    """links.csv of a URDF run folder: t and each link's frame origin (x, y, z, world frame), and
    the chain (metrics.json "urdf": "links", "link_parents"; without it, each link's parent is
    the column before it)."""

    def __init__(self, path, label):
        self.path = path
        self.label = label
        csv = os.path.join(path, "links.csv")
        header, data = read_table(csv)
        if header[0] != "t" or (len(header) - 1) % 3 or data.shape[1] != len(header) or data.shape[0] < 1:
            raise SystemExit(f"fxsmc_plot: error: {csv}: expected t then x, y, z per link, "
                             f"got {len(header)} columns and {data.shape[1]} values a row")
        self.names = [h[:-2] for h in header[1::3]]
        self.t = data[:, 0]
        self.p = data[:, 1:].reshape(data.shape[0], len(self.names), 3)
        keep = np.isfinite(self.p).all(axis=(1, 2))  # a diverged run's bad last sample
        self.t, self.p = self.t[keep], self.p[keep]
        if self.t.size < 1:
            raise SystemExit(f"fxsmc_plot: error: {csv} has no finite row")
        meta = {}
        try:
            with open(os.path.join(path, "metrics.json"), encoding="utf-8") as f:
                meta = json.load(f).get("urdf", {})
        except (OSError, ValueError):
            pass
        parents = meta.get("link_parents")
        if meta.get("links") != self.names or not isinstance(parents, list):
            parents = list(range(-1, len(self.names) - 1))
        self.parents = parents
        self.robot = os.path.splitext(os.path.basename(str(meta.get("file", ""))))[0] or label

    def bones(self):
        """[(parent, child)] link index pairs to join."""
        return [(pa, i) for i, pa in enumerate(self.parents) if 0 <= pa < len(self.names)]

    def view(self):
        """(axis labels, projected points [samples, links, 2 or 3]): a motion in a coordinate
        plane keeps that plane's axes, one in another plane its two principal directions, any
        other motion all three coordinates."""
        pts = self.p.reshape(-1, 3)
        span = float(np.ptp(pts, axis=0).max()) or 1.0
        flat = np.ptp(pts, axis=0) <= 1e-9 * span
        if flat.sum() == 1:
            keep = [i for i in range(3) if not flat[i]]
            return [["x [m]", "y [m]", "z [m]"][i] for i in keep], self.p[:, :, keep]
        c = pts.mean(axis=0)
        _, sv, vt = np.linalg.svd(pts - c, full_matrices=False)
        if sv.size == 3 and sv[2] <= 1e-9 * max(sv[0], 1e-300) and not flat.all():
            return ["u [m] (motion plane)", "v [m] (motion plane)"], (self.p - c) @ vt[:2].T
        return ["x [m]", "y [m]", "z [m]"], self.p


def motion_axes(fig, labels, proj):
    dim = len(labels)
    ax = fig.add_subplot(111, projection="3d" if dim == 3 else None)
    lo, hi = proj.reshape(-1, dim).min(axis=0), proj.reshape(-1, dim).max(axis=0)
    mid, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3) * 1.1
    if dim == 3:
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_xlabel(labels[0], fontsize=9)
        ax.set_ylabel(labels[1], fontsize=9)
        ax.set_zlabel(labels[2], fontsize=9)
        try:
            ax.set_box_aspect((1, 1, 1))
        except AttributeError:  # pragma: no cover - old matplotlib
            pass
    else:
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_aspect("equal")
        ax.set_xlabel(labels[0], fontsize=9)
        ax.set_ylabel(labels[1], fontsize=9)
        ax.grid(True, lw=0.4, alpha=0.5)
    ax.tick_params(labelsize=8)
    return ax


def stick(ax, pts, bones, **kw):
    """Draws one posture: a line per (parent, child) and a marker at each frame origin."""
    lines = []
    for a, b in bones:
        seg = pts[[a, b]]
        lines += ax.plot(*seg.T, "-", **kw)
    kw = {k: v for k, v in kw.items() if k != "lw"}
    lines += ax.plot(*pts.T, "o", ms=4, **kw)
    return lines


def draw_motion(m, out_dir, stem, dpi, formats):
    """FIGDIR/<stem>.{formats} (the links at MOTION_INSTANTS instants) and FIGDIR/<stem>.gif."""
    labels, proj = m.view()
    bones = m.bones()
    tip = len(m.names) - 1
    written = []
    fig = plt.figure(figsize=(6.5, 6.0), dpi=dpi)
    ax = motion_axes(fig, labels, proj)
    ax.plot(*proj[:, tip].T, color="0.6", lw=0.8, ls=":", label=f"path of {m.names[tip]}")
    ks = np.unique(np.linspace(0, m.t.size - 1, MOTION_INSTANTS).round().astype(int))
    cmap = plt.get_cmap("viridis")
    for n, k in enumerate(ks):
        col = cmap(n / max(len(ks) - 1, 1))
        h = stick(ax, proj[k], bones, color=col, lw=2.0, alpha=0.9)
        h[0].set_label(f"t = {m.t[k]:g} s")
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"Motion of {m.robot}: links joined parent to child ({m.label})", fontsize=10)
    fig.tight_layout()
    written += save_figure(fig, out_dir, stem, formats, dpi)
    plt.close(fig)
    written.append(draw_motion_gif(m, labels, proj, bones, out_dir, stem, dpi))
    return written


def draw_motion_gif(m, labels, proj, bones, out_dir, stem, dpi):
    from matplotlib import animation
    writer = animation.PillowWriter(fps=GIF_FPS)
    ks = np.unique(np.linspace(0, m.t.size - 1, min(GIF_FRAMES, m.t.size)).round().astype(int))
    fig = plt.figure(figsize=(5.0, 5.0), dpi=dpi)
    ax = motion_axes(fig, labels, proj)
    tip = len(m.names) - 1
    ax.plot(*proj[:, tip].T, color="0.7", lw=0.8, ls=":")
    title = ax.set_title("", fontsize=10)
    drawn = []

    def frame(k):
        for h in drawn:
            h.remove()
        drawn[:] = stick(ax, proj[k], bones, color="#1f77b4", lw=2.5)
        title.set_text(f"{m.robot}: t = {m.t[k]:.3f} s")
        return drawn + [title]

    anim = animation.FuncAnimation(fig, frame, frames=list(ks), blit=False)
    path = os.path.join(out_dir, f"{stem}.gif")
    tmp = f"{path}.tmp-{os.getpid()}.gif"
    anim.save(tmp, writer=writer, dpi=dpi)
    os.replace(tmp, path)
    plt.close(fig)
    return path


def find_motions(dirs):
    """[Motion] of the DIRs that are URDF run folders (hold links.csv)."""
    found = []
    for d in dirs:
        if os.path.isfile(os.path.join(d, "links.csv")):
            found.append(Motion(d, os.path.basename(os.path.normpath(d)) or d))
    return found


# [runs, windows, out_dir, dpi, formats, motions, number of DIRs], set by main() before the fork
_SHARED = []


def draw_shared(task):
    """Figure `task` (a name of FIGURES), or motions[task] (an index)."""
    runs, wins, out_dir, dpi, formats, motions, ndirs = _SHARED
    if isinstance(task, int):
        m = motions[task]
        return draw_motion(m, out_dir, "motion" if ndirs == 1 else f"motion_{m.label}", dpi, formats)
    return draw(task, runs, wins, out_dir, dpi, formats)


def main(argv):
    ap = argparse.ArgumentParser(description="Draw the paper's Figs 3-9 from fxsmc run folders.")
    ap.add_argument("dirs", nargs="+", help="run folder(s), or folder(s) whose sub-folders are runs")
    ap.add_argument("--out", help="figure folder (default: DIR/figures for one DIR; required for several)")
    ap.add_argument("--dpi", type=int, default=100, help="dots per inch (default 100: 1200 px wide)")
    ap.add_argument("--formats", default="png,svg", help="comma-separated matplotlib formats (default png,svg)")
    ap.add_argument("--start", type=float, default=1.0, help="length of the transient zoom, s (default 1)")
    ap.add_argument("--steady", type=float, default=0.1, help="length of the steady-state zoom, s (default 0.1)")
    ap.add_argument("--only", default="", help="comma-separated subset of fig3..fig9, motion")
    a = ap.parse_args(argv)
    if a.out is None:
        if len(a.dirs) > 1:
            sys.stderr.write("fxsmc_plot: error: --out is required when several folders are compared\n")
            return EXIT_BAD_INPUT
        a.out = os.path.join(a.dirs[0], "figures")
    formats = [f.strip() for f in a.formats.split(",") if f.strip()]
    bad = [f for f in formats if f not in ("png", "svg", "pdf", "eps")]
    if bad or not formats:
        sys.stderr.write(f"fxsmc_plot: error: --formats = {a.formats} must list png, svg, pdf or eps\n")
        return EXIT_BAD_INPUT
    names = [n.strip() for n in a.only.split(",") if n.strip()] or list(FIGURES) + ["motion"]
    bad = [n for n in names if n not in FIGURES and n != "motion"]
    if bad:
        sys.stderr.write(f"fxsmc_plot: error: --only = {a.only}: unknown figure(s) {', '.join(bad)}\n")
        return EXIT_BAD_INPUT
    if a.dpi < 10 or a.dpi > 600:
        sys.stderr.write(f"fxsmc_plot: error: --dpi = {a.dpi} must be between 10 and 600\n")
        return EXIT_BAD_INPUT
    want_motion = "motion" in names
    names = [n for n in names if n != "motion"]
    try:
        runs = collect(a.dirs)
        motions = find_motions(a.dirs) if want_motion else []
    except SystemExit as exc:
        sys.stderr.write(f"{exc}\n")
        return EXIT_BAD_INPUT
    if motions:
        try:
            import PIL  # noqa: F401  (matplotlib's PillowWriter draws motion.gif with it)
        except ImportError as exc:
            sys.stderr.write(f"fxsmc_plot: cannot import Pillow ({exc}) for motion.gif; install it with\n"
                             "  sudo apt-get install python3-pil   (or: make deps)\n")
            return EXIT_NO_MATPLOTLIB
    wins = windows(runs, a.start, a.steady)
    os.makedirs(a.out, exist_ok=True)
    # Figures are independent: draw them in parallel worker processes (fork; one per core), the
    # drawing dominates the run time. Each worker writes its own files; the order is irrelevant.
    # The forked workers inherit the loaded runs (_SHARED): only the figure name is sent to them,
    # not megabytes of pickled series.
    # A URDF run's motion figures are tasks of their own (index into motions), drawn first: the
    # GIF is the longest.
    _SHARED[:] = [runs, wins, a.out, a.dpi, formats, motions, len(a.dirs)]
    tasks = list(range(len(motions))) + names
    names = names + (["motion"] if motions else [])
    workers = min(len(tasks), os.cpu_count() or 1)
    if workers > 1:
        import multiprocessing
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            n = sum(len(files) for files in pool.map(draw_shared, tasks, chunksize=1))
    else:
        n = sum(len(draw_shared(task)) for task in tasks)
    print(f"fxsmc_plot: wrote {n} files ({', '.join(names[:1] + (['...', names[-1]] if len(names) > 1 else []))}"
          f" as {'/'.join(formats)}{', motion.gif' if motions else ''}) to {a.out} for {len(runs)} run(s): "
          f"{', '.join(r.display + ('' if r.joint is None else f' joint {r.joint}') for r in runs)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
