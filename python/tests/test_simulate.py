"""simulate(): the same numbers as `fxsmc simulate`, NumPy views without copies."""
import gc
import math

import numpy as np
import pytest

import fxsmc
from conftest import PAPER, load_json, run_cli

METHODS = ("ffsmc", "ftsmc", "ofsmc")


def cli_simulate(tmp_path, path, overrides=()):
    out = tmp_path / "out"
    args = ["simulate", path, "--out", out]
    for o in overrides:
        args += ["--set", o]
    p = run_cli(*args)
    return p, out


@pytest.mark.parametrize("method", METHODS)
def test_metrics_equal_the_cli_exactly(tmp_path, method):
    # Exact equality (not a tolerance): Python calls the same compiled fxsmc::run and the same
    # run_json builder; nlohmann writes each double in shortest round-trip form, so parsing
    # metrics.json gives back the identical double.
    path = f"configs/paper/{method}.toml"
    p, out = cli_simulate(tmp_path, path)
    assert p.returncode == 0, p.stderr
    r = fxsmc.simulate(path)
    assert r.metrics == load_json(out / "metrics.json")
    assert r.ok and r.status == "ok" and r.method == method


def test_signals_equal_the_cli_timeseries_exactly(tmp_path):
    path = "configs/paper/ofsmc.toml"
    p, out = cli_simulate(tmp_path, path, ["simulation.t_final=2"])
    assert p.returncode == 0, p.stderr
    csv = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    r = fxsmc.simulate(path, ["simulation.t_final=2"])
    assert len(csv) == len(r)
    for name in csv.dtype.names:
        np.testing.assert_array_equal(r[name], csv[name], err_msg=name)


def test_shapes_and_column_mapping():
    cfg = fxsmc.load_config(str(PAPER / "ffsmc.toml"), ["simulation.t_final=1.5", "simulation.step=0.0005"])
    r = fxsmc.simulate(cfg)
    n = 3001  # t_final / step + 1 samples
    assert len(r) == n
    ncol = len(r.names)  # 26: one per double of the C++ Signals row
    assert r.table.shape == (n, ncol) and len(set(r.names)) == ncol == 26
    for name in r.names:
        a = r[name]
        assert a.shape == (n,) and a.dtype == np.float64
        np.testing.assert_array_equal(a, r.table[:, r.names.index(name)])
        assert getattr(r, name) is not a  # a new view per access ...
        np.testing.assert_array_equal(getattr(r, name), a)  # ... of the same data
    # t_k = t0 + k h, and the relations of eq. (10) and the reference of eq. (35), computed here.
    np.testing.assert_array_equal(r.t, np.arange(n) / 2000.0)  # t_k = k / R, R = 1/h = 2000
    np.testing.assert_allclose(r.x1d, np.cos(r.t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.x2d, -np.sin(r.t), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(r.e1, r.x1 - r.x1d)
    np.testing.assert_array_equal(r.xtilde2, r.xhat2 - r.x2)
    np.testing.assert_array_equal(r.dtilde, r.dhat - r.d)
    # d of eq. (35) from the logged true state.
    np.testing.assert_allclose(r.d, 0.1 * np.hypot(r.x1, r.x2) + 0.1 * np.sin(10 * r.t), rtol=0, atol=1e-14)
    assert r.x1[0] == 2.0 and r.x2[0] == -1.0  # eq. (34)


def test_views_do_not_copy_and_keep_the_result_alive():
    r = fxsmc.simulate("configs/paper/ffsmc.toml", {"simulation.t_final": 1})
    x1, u, tab = r.x1, r.u, r.table
    for a in (x1, u, tab):
        assert a.flags.owndata is False
        assert a.flags.writeable is False
        assert a.base is r
    # One buffer: each column shares bytes with the (n, 26) table; two columns interleave in it
    # (their byte ranges overlap, their elements are distinct).
    assert np.shares_memory(x1, tab) and np.shares_memory(u, tab)
    assert np.may_share_memory(x1, u) and not np.shares_memory(x1, u)
    row = 8 * len(r.names)  # one logged row of doubles
    assert x1.strides == (row,) and tab.strides == (row, 8)
    assert x1.__array_interface__["data"][0] == tab.__array_interface__["data"][0] + 8 * r.names.index("x1")
    with pytest.raises(ValueError):
        x1[0] = 1.0
    expected = np.array(x1)  # an owned copy
    assert expected.flags.owndata
    del r, tab, u
    gc.collect()
    np.testing.assert_array_equal(x1, expected)  # the view kept the log alive


def test_config_object_path_and_overrides_agree():
    a = fxsmc.simulate("configs/paper/ftsmc.toml", ["simulation.t_final=1", "gains.a=[7, 7, 30, 12]"])
    b = fxsmc.simulate(fxsmc.load_config("configs/paper/ftsmc.toml").set("simulation.t_final", 1)
                       .set("gains.a", [7, 7, 30, 12]))
    c = fxsmc.simulate(fxsmc.load_config("configs/paper/ftsmc.toml"), {"simulation.t_final": 1, "gains.a": [7, 7, 30, 12]})
    assert a.metrics == b.metrics == c.metrics
    np.testing.assert_array_equal(a.u, c.u)


def test_bad_config_raises_the_cli_message(tmp_path):
    p, out = cli_simulate(tmp_path, "configs/paper/ffsmc.toml", ["gains.beta1=2"])
    assert p.returncode == 2 and not out.exists()
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.simulate("configs/paper/ffsmc.toml", ["gains.beta1=2"])
    assert [f"fxsmc: error: {v}" for v in e.value.violations] == p.stderr.splitlines()[:-1]


def test_divergence_returns_the_partial_result_like_the_cli(tmp_path):
    ov = ["simulation.max_abs=5"]  # |u| grows past 5 early on: the run stops there
    p, out = cli_simulate(tmp_path, "configs/paper/ofsmc.toml", ov)
    assert p.returncode == 3, p.stderr
    with pytest.warns(fxsmc.DivergenceWarning):
        r = fxsmc.simulate("configs/paper/ofsmc.toml", ov)
    assert r.status == "diverged" and not r.ok
    m = load_json(out / "metrics.json")
    assert r.metrics == m and m["partial"] is True
    assert r.message == m["diverged"]["message"]
    assert len(r) == round(m["diverged"]["t"] / 0.001) + 1 < 10001


def test_g_failure_returns_the_partial_result_like_the_cli(tmp_path):
    # g = (x1 + 0.2)/J changes sign as x1 rises from -1 (eq. 8): the one outcome, not an exception
    ov = ['plant.g="(x1 + 0.2)/J"']
    p, out = cli_simulate(tmp_path, "configs/examples/user_pendulum.toml", ov)
    assert p.returncode == 3, p.stderr
    assert 'plant.g = "(x1 + 0.2)/J" reached g = ' in p.stderr
    with pytest.warns(fxsmc.DivergenceWarning):
        r = fxsmc.simulate("configs/examples/user_pendulum.toml", ov)
    assert r.status == "g-failure" and not r.ok
    m = load_json(out / "metrics.json")
    assert r.metrics == m and m["status"] == "g-failure" and m["partial"] is True
    assert "diverged" not in m and m["stopped"]["status"] == "g-failure"
    assert 'plant.g = "(x1 + 0.2)/J" reached g = ' in r.message
    # the failing step is not logged: the samples end one step before the stop
    assert len(r) == round(m["stopped"]["t"] / 0.001)


def test_bounds_equal_metrics_json_and_the_closed_form(tmp_path):
    p, out = cli_simulate(tmp_path, "configs/paper/ffsmc.toml", ["simulation.t_final=0.1"])
    assert p.returncode == 0
    assert fxsmc.bounds("configs/paper/ffsmc.toml") == load_json(out / "metrics.json")["bounds"]
    ft = fxsmc.bounds(fxsmc.paper_config("ftsmc"))
    assert ft["T"] is None and "finite-time" in ft["note"]
    # The closed form against a quadrature written here: T* = ∫_0^∞ dy / (alpha y^a + beta y^b).
    from scipy.integrate import quad
    alpha, a, beta, b = 2.0, 0.5, 3.0, 1.5
    f = lambda y: 1.0 / (alpha * y**a + beta * y**b)  # noqa: E731
    T = quad(f, 0, 1)[0] + quad(f, 1, math.inf)[0]
    assert fxsmc.exact_fixed_time_bound(alpha, a, beta, b) == pytest.approx(T, rel=1e-8)


def test_reproduce_equals_the_cli_table2(tmp_path):
    p = run_cli("reproduce", "--out", tmp_path / "rep")
    assert p.returncode == 0, p.stderr
    rep = fxsmc.reproduce()
    assert rep.table2 == load_json(tmp_path / "rep" / "table2.json")
    for m in METHODS:
        # The CLI's reproduce also writes timeseries.mat and records it as run.mat; the Python
        # reproduce writes no files. Everything else must be identical.
        cli = load_json(tmp_path / "rep" / m / "metrics.json")
        ours = dict(rep[m].metrics)
        cli["run"] = {k: v for k, v in cli["run"].items() if k != "mat"}
        ours["run"] = {k: v for k, v in ours["run"].items() if k != "mat"}
        for run in (cli["run"], ours["run"]):  # the same flag in the full echo, [output] mat
            run["output"].pop("mat")
        assert ours == cli
    assert rep.table2["paper_as_printed"]["ffsmc"]["IAE_e1"] == 0.5550  # the paper's column, labelled


def test_help_says_what_simulate_takes():
    doc = fxsmc.simulate.__doc__
    for word in ("config", "overrides", "plant", "shape (n,)", "metrics.json", "ConfigError", "SI units"):
        assert word in doc


def test_metric_table_names_every_index_of_the_metrics_dict():
    table = fxsmc.metric_table()
    assert [e["name"] for e in table][:3] == ["t_end", "ISV_u", "IAE_e1"]
    r = fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=0.5"])
    for e in table:
        if e["json"] is None:
            continue
        v = r.metrics
        for part in e["json"].split("/"):
            v = v[part]
        assert v is None or isinstance(v, float), e
    rows = sorted((e["paper_table2_row"], e["name"]) for e in table if e["paper_table2_row"] is not None)
    assert [n for _, n in rows] == ["ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1",
                                    "IAE_xtilde2", "IAE_Z"]
    assert {e["kind"] for e in table} == {"time", "integral", "convergence", "chattering"}


def test_warnings_are_the_cli_metrics_json_warnings(tmp_path):
    # Issue 30: the run's warnings (the DC motor sampled with the paper's known_input.lipschitz
    # given by hand) are metrics.json's, and a plain "ok" has none.
    overrides = ['simulation.controller_mode="sampled"', "simulation.sample_time=0.002",
                 "known_input.lipschitz=2"]
    path = "configs/examples/dc_motor.toml"
    r = fxsmc.simulate(path, overrides=overrides)
    assert r.ok
    assert [w["signal"] for w in r.warnings] == ["x1_meas - xhat1", "e1"]
    p, out = cli_simulate(tmp_path, path, overrides)
    assert p.returncode == 0
    assert r.warnings == load_json(out / "metrics.json")["warnings"]
    assert fxsmc.simulate(str(PAPER / "ffsmc.toml")).warnings == []


def test_engine_simd_agrees_and_says_so(tmp_path):
    # The single-run SIMD engine (docs/performance.md): the same metrics as the scalar engine
    # within docs/sweeps.md's rule (1e-10 relative on the integrals: the packed powers differ from
    # glibc's pow in the last bits, grown by the chattering loop); the CLI's --engine simd writes
    # the same metrics.json, "engine" included.
    path = "configs/paper/ffsmc.toml"
    a = fxsmc.simulate(path, engine="simd")
    b = fxsmc.simulate(path)
    assert a.metrics["engine"].startswith(("simd (", "scalar ("))
    assert "engine" not in b.metrics
    for k in ("ISV_u", "IAE_e1", "IAE_e2"):
        assert a.metrics[k] == pytest.approx(b.metrics[k], rel=1e-10)
    out = tmp_path / "out"
    p = run_cli("simulate", path, "--out", out, "--engine", "simd")
    assert p.returncode == 0, p.stderr
    assert load_json(out / "metrics.json") == a.metrics
    with pytest.raises(fxsmc.ConfigError, match="engine"):
        fxsmc.simulate(path, ["simulation.controller_mode='sampled'"], engine="simd")
    with pytest.raises(fxsmc.ConfigError, match="engine"):
        fxsmc.simulate(path, engine="avx")
