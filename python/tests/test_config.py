"""Configurations from Python: same keys, same validation, same messages as the CLI."""
import tomllib

import pytest

import fxsmc
from conftest import PAPER, cli_errors, run_cli


def cli_validate_errors(path, overrides):
    args = ["validate", path]
    for o in overrides:
        args += ["--set", o]
    p = run_cli(*args)
    assert p.returncode == 2, p.stderr
    return cli_errors(p.stderr)


def leaves(d, prefix=""):
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from leaves(v, key + ".")
        else:
            yield key, v


def test_load_reads_every_key_of_the_paper_files():
    # Independent reader (Python's tomllib) vs what the C++ loader stored.
    for m in ("ffsmc", "ftsmc", "ofsmc"):
        path = PAPER / f"{m}.toml"
        with open(path, "rb") as f:
            raw = tomllib.load(f)
        cfg = fxsmc.load_config(str(path))
        assert cfg.method == m
        assert cfg.source == str(path)
        for key, value in leaves(raw):
            assert cfg.get(key) == value, key


@pytest.mark.parametrize("overrides", [
    ["gains.p=[100, 101, 101, 101]"],
    ["gains.p=[100, 101, 101, 101]", "simulation.step=-1", "plant.J=0"],
    ["gains.alpha=3"],                      # unknown key, did-you-mean
    ["method=\"pid\""],
    ["simulation.step=0.003"],              # does not divide t_final
    ["gains.a=[1, 2]"],
    ["nonsense"],                           # not key=value
    ["gains.a.x=1"],                        # descends into a non-table
])
def test_override_errors_equal_the_cli(overrides):
    path = "configs/paper/ffsmc.toml"
    expected = cli_validate_errors(path, overrides)
    assert expected  # the CLI rejected it
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.load_config(path, overrides)
    assert e.value.violations == expected
    assert str(e.value) == "\n".join(expected)
    assert isinstance(e.value, ValueError)


def test_set_is_the_cli_set_and_leaves_config_unchanged_on_error():
    cfg = fxsmc.load_config("configs/paper/ffsmc.toml")
    expected = cli_validate_errors("configs/paper/ffsmc.toml", ["gains.p=" + fxsmc.toml_value([100, 101, 101, 101])])
    with pytest.raises(fxsmc.ConfigError) as e:
        cfg.set("gains.p", [100, 101, 101, 101])
    assert e.value.violations == expected
    assert len(expected) == 1 and expected[0].startswith("configs/paper/ffsmc.toml: gains.p[0] = 100 must be odd")
    assert cfg.get("gains.p") == [101, 101, 101, 101]
    assert cfg.overrides == []
    cfg.set("gains.a", [7, 7, 30, 11]).set("method", "ofsmc")
    assert cfg.get("gains.a") == [7.0, 7.0, 30.0, 11.0]
    assert cfg.method == "ofsmc"
    assert cfg.overrides == ["gains.a=[7, 7, 30, 11]", 'method="ofsmc"']


def test_missing_file_and_syntax_error_messages_equal_the_cli(tmp_path):
    missing = str(tmp_path / "nope.toml")
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.load_config(missing)
    assert e.value.violations == cli_validate_errors(missing, [])
    bad = tmp_path / "bad.toml"
    bad.write_text("method = \"ffsmc\"\n[gains\na = 1\n")
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.load_config(str(bad))
    assert e.value.violations == cli_validate_errors(str(bad), [])


def test_to_dict_keys_are_the_loader_keys():
    # Every key to_dict reports is accepted by the loader and round-trips its value.
    base = fxsmc.Config()
    d = base.to_dict()
    for key, value in leaves(d):
        c = fxsmc.Config().set(key, value)
        assert c.to_dict() == d, key
    assert fxsmc.Config().set("simulation.t_final", 5).t_final == 5.0


def test_toml_value():
    import numpy as np
    assert fxsmc.toml_value([7, 7.5, True, "a\"b"]) == '[7, 7.5, true, "a\\"b"]'
    assert fxsmc.toml_value(np.array([1.0, 2.0])) == "[1.0, 2.0]"
    assert fxsmc.toml_value(np.int64(3)) == "3"
    assert fxsmc.toml_value(1e-4) == "0.0001"
    with pytest.raises(TypeError):
        fxsmc.toml_value(object())


def test_config_pickles_and_copies_by_value():
    import copy
    import pickle
    cfg = fxsmc.paper_config("ofsmc").set("simulation.t_final", 3)
    back = pickle.loads(pickle.dumps(cfg))
    assert back.to_dict() == cfg.to_dict() and back.overrides == cfg.overrides and back.source == cfg.source
    c2 = copy.copy(cfg).set("simulation.t_final", 4)
    assert cfg.t_final == 3.0 and c2.t_final == 4.0


@pytest.mark.parametrize("path, key, value", [
    ("configs/robustness/ffsmc_levant_sampled.toml", "simulation.controller_mode", "sampled"),
    ("configs/examples/manipulator_expression.toml", "plant.model", "expression"),
    ("configs/examples/two_link.toml", "plant.model", "two-link"),
])
def test_get_reports_the_configured_model_and_mode(path, key, value):
    # Config.get used to answer "continuous" / "manipulator" / "paper" whatever the file said.
    cfg = fxsmc.load_config(path)
    with open(path, "rb") as f:
        raw = tomllib.load(f)
    section, leaf = key.split(".")
    assert raw[section][leaf] == value
    assert cfg.get(key) == value
    assert cfg.to_dict()[section][leaf] == value


def test_get_reference_model_and_elements():
    cfg = fxsmc.load_config("configs/examples/user_pendulum.toml")
    with open("configs/examples/user_pendulum.toml", "rb") as f:
        raw = tomllib.load(f)
    assert cfg.get("reference.model") == raw.get("reference", {}).get("model", "paper")
    paper = fxsmc.load_config("configs/paper/ffsmc.toml")
    assert paper.get("gains.a[2]") == 30.0
    assert paper.set("gains.a[0]", 8).get("gains.a") == [8.0, 7.0, 30.0, 10.0]
    with pytest.raises(KeyError):
        paper.get("gains.a[4]")
    with pytest.raises(KeyError):
        paper.get("gains.alpha")


def test_method_default_gains_are_table1():
    cfg = fxsmc.Config.from_toml('method = "ofsmc"\n')
    assert cfg.get("gains.a") == [35.0, 35.0, 30.0, 10.0]
    assert cfg.get("gains.iota") == [1.0, 1.0]


def test_levant_order_rule_is_the_cli_message():
    text = ('method = "ffsmc"\n[simulation]\nderivatives = "levant"\ncontroller_mode = "sampled"\n'
            "[levant]\norder = 1\n")
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.Config.from_toml(text, "t.toml")
    assert e.value.violations == [
        "t.toml: levant.order = 1 must be at least 2 for simulation.derivatives = \"levant\" "
        "(s2 needs x1'')"]
