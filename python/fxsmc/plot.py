"""Plotting helpers (matplotlib) for fxsmc results: the paper's Figs. 3-9 and free comparisons.

Every function takes one Result, a list of Results, a dict {label: Result}, or a Reproduction,
and returns a matplotlib Figure. Two lines for the paper's Fig. 9:

    import fxsmc, fxsmc.plot
    fxsmc.plot.fig9(fxsmc.reproduce()).savefig('fig9.png')
"""
import os

import matplotlib.pyplot as plt

# Fig. n: (title, [(panel y-label, [(signal, style, label template), ...]), ...]).
# A label template may use {m} (the run's label); signals drawn once (the reference, d) use None.
_FIGS = {
    3: ("Fig. 3: angle x1, estimate x̂1 and reference x1d",
        [("angle (rad)", [("x1", "-", "x1 {m}"), ("xhat1", "--", "x̂1 {m}"), ("x1d", "k:", "x1d")])]),
    4: ("Fig. 4: angular velocity x2, estimate x̂2 and reference x2d",
        [("angular velocity (rad/s)", [("x2", "-", "x2 {m}"), ("xhat2", "--", "x̂2 {m}"), ("x2d", "k:", "x2d")])]),
    5: ("Fig. 5: estimation errors x̃1, x̃2",
        [("x̃1 (rad)", [("xtilde1", "-", "{m}")]), ("x̃2 (rad/s)", [("xtilde2", "-", "{m}")])]),
    6: ("Fig. 6: tracking errors e1, e2",
        [("e1 (rad)", [("e1", "-", "{m}")]), ("e2 (rad/s)", [("e2", "-", "{m}")])]),
    7: ("Fig. 7: disturbance-estimation error Z", [("Z", [("Z", "-", "{m}")])]),
    8: ("Fig. 8: estimated d̂ and actual d", [("d, d̂ (rad/s²)", [("dhat", "-", "d̂ {m}"), ("d", "k:", "d")])]),
    9: ("Fig. 9: control signal u", [("u (N m)", [("u", "-", "{m}")])]),
}
_ONCE = {"x1d", "x2d", "d"}  # the same for every run of one plant and reference


def _runs(results):
    """-> list of (label, Result)."""
    if hasattr(results, "results") and hasattr(results, "table2"):  # Reproduction
        return [(m.upper(), r) for m, r in results.results.items()]
    if isinstance(results, dict):
        return [(str(k), v) for k, v in results.items()]
    if hasattr(results, "metrics"):  # a single Result
        results = [results]
    return [(r.method.upper(), r) for r in results]


def _window(r, xlim):
    t = r.t
    if xlim is None:
        return slice(None)
    lo, hi = t.searchsorted(xlim[0]), t.searchsorted(xlim[1], side="right")
    return slice(lo, hi)


def paper_figure(n, results, xlim=None, ax=None):
    """The paper's Fig. n (3..9) from one or more results; xlim=(t0, t1) zooms (s).

    ax: an Axes (single-panel figures) or a sequence of Axes (Figs. 5, 6) to draw into.
    """
    if n not in _FIGS:
        raise ValueError(f"paper figure {n} must be one of {sorted(_FIGS)}")
    title, panels = _FIGS[n]
    if ax is None:
        fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                                 figsize=(7.0, 2.8 * len(panels) + 0.6))
        axes = list(axes[:, 0])
    else:
        axes = list(ax) if isinstance(ax, (list, tuple)) else [ax]
        fig = axes[0].figure
    runs = _runs(results)
    for a, (ylabel, lines) in zip(axes, panels):
        for sig, style, label in lines:
            drawn = runs[:1] if sig in _ONCE else runs
            for m, r in drawn:
                w = _window(r, xlim)
                a.plot(r.t[w], r[sig][w], style, label=label.format(m=m), linewidth=1.0)
        a.set_ylabel(ylabel)
        a.grid(True, alpha=0.3)
        a.legend(fontsize="small", ncol=2)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


def fig3(results, **kw): return paper_figure(3, results, **kw)  # noqa: E704
def fig4(results, **kw): return paper_figure(4, results, **kw)  # noqa: E704
def fig5(results, **kw): return paper_figure(5, results, **kw)  # noqa: E704
def fig6(results, **kw): return paper_figure(6, results, **kw)  # noqa: E704
def fig7(results, **kw): return paper_figure(7, results, **kw)  # noqa: E704
def fig8(results, **kw): return paper_figure(8, results, **kw)  # noqa: E704
def fig9(results, **kw): return paper_figure(9, results, **kw)  # noqa: E704


def paper_figures(results, xlim=None):
    """All of Figs. 3-9: {3: Figure, ..., 9: Figure}."""
    return {n: paper_figure(n, results, xlim=xlim) for n in _FIGS}


def save_paper_figures(results, out_dir, ext="png", xlim=None, dpi=150):
    """Writes OUT_DIR/fig3.EXT .. fig9.EXT; returns the paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for n, fig in paper_figures(results, xlim=xlim).items():
        p = os.path.join(out_dir, f"fig{n}.{ext}")
        fig.savefig(p, dpi=dpi)
        plt.close(fig)
        paths.append(p)
    return paths


def compare(results, signals=("e1", "u"), xlim=None):
    """Any comparison: one panel per signal name (see Result.names), one line per run."""
    runs = _runs(results)
    fig, axes = plt.subplots(len(signals), 1, sharex=True, squeeze=False, figsize=(7.0, 2.4 * len(signals) + 0.6))
    for a, sig in zip(axes[:, 0], signals):
        for m, r in runs:
            w = _window(r, xlim)
            a.plot(r.t[w], r[sig][w], label=m, linewidth=1.0)
        a.set_ylabel(sig)
        a.grid(True, alpha=0.3)
        a.legend(fontsize="small")
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    return fig
