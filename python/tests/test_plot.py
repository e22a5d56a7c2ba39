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
