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
