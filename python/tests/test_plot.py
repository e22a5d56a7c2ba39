"""Plot helpers draw the logged data (the lines hold the Result's arrays)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fxsmc  # noqa: E402
import fxsmc.plot  # noqa: E402


def runs():
    return {m.upper(): fxsmc.simulate(f"configs/paper/{m}.toml", ["simulation.t_final=0.5"])
            for m in ("ffsmc", "ftsmc", "ofsmc")}


def test_paper_figures_layout_and_data(tmp_path):
    rs = runs()
    fig = fxsmc.plot.fig3(rs)
    (ax,) = fig.axes
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels == ["x1 FFSMC", "x1 FTSMC", "x1 OFSMC", "x̂1 FFSMC", "x̂1 FTSMC", "x̂1 OFSMC", "x1d"]
    np.testing.assert_array_equal(ax.get_lines()[2].get_ydata(), rs["OFSMC"].x1)
    fig5 = fxsmc.plot.fig5(rs)
    assert len(fig5.axes) == 2
    np.testing.assert_array_equal(fig5.axes[1].get_lines()[0].get_ydata(), rs["FFSMC"].xtilde2)
    zoom = fxsmc.plot.fig9(rs, xlim=(0.1, 0.2))
    t = zoom.axes[0].get_lines()[0].get_xdata()
    assert t[0] >= 0.1 and t[-1] <= 0.2 and len(t) == 101
    paths = fxsmc.plot.save_paper_figures(rs, tmp_path)
    assert [p.rsplit("/", 1)[1] for p in paths] == [f"fig{n}.png" for n in range(3, 10)]
    cmp = fxsmc.plot.compare(rs["FFSMC"], signals=("e1", "dhat", "u"))
    assert len(cmp.axes) == 3 and cmp.axes[0].get_lines()[0].get_label() == "FFSMC"
    plt.close("all")


def test_cli_plot_envelope_keeps_every_bins_extremes():
    """scripts/fxsmc_plot.py draws the whole-run panel as a min/max envelope: each bin keeps its
    minimum and maximum (in time order), so peaks and the chattering band are not thinned away."""
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "fxsmc_plot.py"
    spec = importlib.util.spec_from_file_location("fxsmc_plot_script", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    t = np.linspace(0.0, 10.0, 10001)
    y = np.sin(t) + 0.5 * np.sign(np.sin(2000.0 * t))  # a chattering signal
    y[1234] = 7.0  # an isolated spike
    tt, yy = mod.envelope(t, y, 650)
    assert len(tt) < len(t) / 5
    assert np.all(np.diff(tt) >= 0.0)  # still a function of time
    assert yy.max() == 7.0 and yy.min() == y.min()
    per = len(t) // 650
    for b in (0, 100, 649):  # every bin's extremes are kept
        seg = y[b * per:(b + 1) * per]
        assert seg.max() in yy[2 * b:2 * b + 2] and seg.min() in yy[2 * b:2 * b + 2]
    short_t, short_y = mod.envelope(t[:100], y[:100], 650)  # fewer than 4 samples a bin: as is
    np.testing.assert_array_equal(short_y, y[:100])


def test_cli_plot_draws_a_multi_joint_run_per_joint(tmp_path):
    """A multi-joint run folder (joint1/, joint2/) is drawn per joint: one row of panels per joint
    and quantity, each with that joint's own run and reference, one legend entry per run."""
    import importlib.util
    import os
    import pathlib
    import subprocess

    root = pathlib.Path(__file__).resolve().parents[2]
    run = tmp_path / "two_link"
    subprocess.run([os.environ["FXSMC_CLI"], "simulate", str(root / "configs/robots/two_link.toml"),
                    "--out", str(run), "--set", "simulation.t_final=0.5"], check=True, capture_output=True)
    spec = importlib.util.spec_from_file_location("fxsmc_plot_script", root / "scripts" / "fxsmc_plot.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    runs = mod.collect([str(run)])
    assert [(r.label, r.joint) for r in runs] == [("two_link", 1), ("two_link", 2)]
    assert runs[0].color == runs[1].color  # one run, one colour
    captured = {}
    real_close = mod.plt.close
    mod.plt.close = lambda fig: captured.setdefault("fig", fig)
    try:
        mod.draw("fig3", runs, mod.windows(runs, 1.0, 0.1), str(tmp_path), 20, ["png"])
    finally:
        mod.plt.close = real_close
    fig = captured["fig"]
    assert fig.get_size_inches()[1] == mod.EXTRA_IN + 2 * mod.ROW_IN  # two joints x one row
    whole = [ax for ax in fig.axes if ax.get_ylabel()]
    assert [ax.get_ylabel().split(":")[0] for ax in whole] == ["joint 1", "joint 2"]
    for ax, r in zip(whole, runs):  # each joint's row: its x1 and its own reference x1d
        ys = [ln.get_ydata() for ln in ax.get_lines()]
        assert any(np.array_equal(y, r.col["x1d"]) for y in ys)  # 501 samples at dpi 20: no envelope
        assert any(np.array_equal(y, r.col["x1"]) for y in ys)
    assert not np.allclose(runs[0].col["x1d"], runs[1].col["x1d"])
    real_close(fig)
