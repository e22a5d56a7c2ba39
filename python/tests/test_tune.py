"""fxsmc.tune: the CLI's `fxsmc tune` from Python, the front as NumPy arrays (docs/tuning.md)."""
import csv

import numpy as np
import pytest

import fxsmc

from conftest import ROOT, run_cli

tune = fxsmc.tune


def small_spec(tmp_path, algorithm="nsga2"):
    p = tmp_path / "spec.toml"
    p.write_text(
        f'base = "{ROOT}/configs/paper/ffsmc.toml"\nseed = 2\n'
        f'[optimizer]\nalgorithm = "{algorithm}"\npopulation = 8\ngenerations = 3\n'
        '[parameters]\n"gains.a[0]" = [1.0, 60.0]\n'
        '"gains.iota[0]" = { low = 0.01, high = 10.0, scale = "log" }\n'
        '[[scenario]]\n"simulation.t_final" = 2.0\n'
        '[objectives]\nIAE_e1 = "mean"\nISV_u = "mean"\n'
        '[constraints]\n"convergence.e1" = { max = 1.5 }\n')
    return p


def test_tune_returns_the_front_the_cli_writes(tmp_path):
    spec = small_spec(tmp_path)
    r = tune(str(spec), out=str(tmp_path / "py"), threads=2)
    assert r["parameters"] == ["gains.a[0]", "gains.iota[0]"]
    assert r["objectives"] == ["IAE_e1", "ISV_u"]
    assert r["constraints"] == ["convergence.e1"]
    assert r["evaluations"] == 8 * 4
    front = r["front"]
    assert set(front) == {"gains.a[0]", "gains.iota[0]", "IAE_e1", "ISV_u", "convergence.e1"}
    assert all(isinstance(v, np.ndarray) and v.dtype == np.float64 for v in front.values())
    n = len(front["IAE_e1"])
    assert n >= 1
    assert np.all(front["convergence.e1"] <= 1.5)
    assert any(p.endswith("best/knee.toml") for p in r["paths"])
    # the same files as the CLI with the same spec (same seed: any thread count)
    cli = run_cli("tune", spec, "--out", tmp_path / "cli", "--no-plot", "--threads", "1")
    assert cli.returncode == 0, cli.stderr
    for f in ("pareto.csv", "history.csv", "best/knee.toml"):
        assert (tmp_path / "py" / f).read_text() == (tmp_path / "cli" / f).read_text(), f
    rows = list(csv.DictReader(open(tmp_path / "cli" / "pareto.csv")))
    assert len(rows) == n
    assert [float(x["IAE_e1"]) for x in rows] == list(front["IAE_e1"])


def test_a_bad_spec_raises_config_error_and_writes_nothing(tmp_path):
    spec = small_spec(tmp_path, algorithm="nsga3")
    out = tmp_path / "o"
    with pytest.raises(fxsmc.ConfigError, match="must be one of"):
        tune(str(spec), out=str(out))
    assert not out.exists()
    with pytest.raises(fxsmc.ConfigError, match="engine"):
        tune(str(small_spec(tmp_path)), out=str(out), engine="gpu")
