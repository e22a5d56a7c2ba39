"""Issue 13 item 5: every argument of the Python API is checked like the CLI checks its input.

A bad argument raises fxsmc.ConfigError naming the function and the argument
("fxsmc.FUNCTION: ARGUMENT = VALUE RULE", the format of the configuration messages); a wrong type
raises fxsmc.ConfigTypeError (a ConfigError that is also a TypeError). Rules of configuration keys
come from the C++ validator, with its messages.
"""
import math
import pathlib

import pytest

import fxsmc
from conftest import cli_errors, run_cli

FFSMC = "configs/paper/ffsmc.toml"


def one_error(excinfo, cls=fxsmc.ConfigError):
    """The single violation line of a raised ConfigError."""
    e = excinfo.value
    assert isinstance(e, cls), type(e)
    assert len(e.violations) == 1, e.violations
    assert str(e) == e.violations[0]
    return e.violations[0]


# Every public entry point that takes overrides, called with one string instead of a list.
OVERRIDE_CALLS = {
    "fxsmc.simulate": lambda o: fxsmc.simulate(FFSMC, overrides=o),
    "fxsmc.load_config": lambda o: fxsmc.load_config(FFSMC, o),
    "fxsmc.bounds": lambda o: fxsmc.bounds(FFSMC, o),
    "fxsmc.paper_config": lambda o: fxsmc.paper_config("ffsmc", o),
    "fxsmc.reproduce": lambda o: fxsmc.reproduce(t_final=0.01, at=(), overrides=o),
    "fxsmc.Config.from_toml": lambda o: fxsmc.Config.from_toml('method = "ffsmc"\n', "t.toml", o),
    "fxsmc.Config.with_overrides": lambda o: fxsmc.Config().with_overrides(o),
}


@pytest.mark.parametrize("where", sorted(OVERRIDE_CALLS))
def test_a_string_as_overrides_is_one_error_naming_overrides(where):
    # Used to iterate the string character by character: 16 errors about keys 'g', 'a', ...
    with pytest.raises(fxsmc.ConfigError) as e:
        OVERRIDE_CALLS[where]("gains.iota=[1,1]")
    line = one_error(e, fxsmc.ConfigTypeError)
    assert line.startswith(f"{where}: overrides = 'gains.iota=[1,1]' must be a list of 'key=value' strings")
    assert "write ['gains.iota=[1,1]']" in line
    assert isinstance(e.value, TypeError)


@pytest.mark.parametrize("where", sorted(OVERRIDE_CALLS))
def test_a_non_string_override_is_named_by_its_index(where):
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        OVERRIDE_CALLS[where](["simulation.t_final=1", 3])
    assert one_error(e).startswith(f"{where}: overrides[1] = 3 must be a 'key=value' str")


def test_dict_overrides_name_the_key_of_a_bad_value():
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.simulate(FFSMC, {"gains.a": [7, 7, object(), 10]})
    assert one_error(e).startswith("fxsmc.simulate: overrides['gains.a'][2] = <object object at")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.simulate(FFSMC, {1: 2})
    assert one_error(e).startswith("fxsmc.simulate: overrides key = 1 must be a str")
    with pytest.raises(fxsmc.ConfigError) as e:
        fxsmc.load_config(FFSMC, {"gains.a=1": 2})
    assert one_error(e).startswith("fxsmc.load_config: overrides key = 'gains.a=1' must be a TOML key")


def test_controller_sample_time_is_checked_not_replaced():
    cfg = fxsmc.load_config(FFSMC)
    # sample_time = -1 used to run silently at 0.001 s.
    for bad in (-1, 0, math.inf, math.nan):
        with pytest.raises(fxsmc.ConfigError) as e:
            fxsmc.Controller(cfg, sample_time=bad)
        assert one_error(e) == f"fxsmc.Controller: sample_time = {bad!r} must be a positive number of seconds"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.Controller(cfg, sample_time="0.002")
    assert one_error(e) == "fxsmc.Controller: sample_time = '0.002' must be a real number"
    assert fxsmc.Controller(cfg, sample_time=0.002).sample_time == 0.002
    assert fxsmc.Controller(cfg).sample_time == 0.001  # None: the configuration's (simulation.step)
    assert fxsmc.Controller(FFSMC).sample_time == 0.001  # a path, as simulate takes


@pytest.mark.parametrize("path, key, value", [
    # expression plants are supported since issue 30 (test_controller.py); multi-joint are not
    ("configs/examples/two_link.toml", "plant.model", '"two-link"'),
])
def test_controller_on_an_unsupported_plant_raises_config_error(path, key, value):
    with pytest.raises(fxsmc.ConfigError) as e:  # used to be a plain ValueError
        fxsmc.Controller(fxsmc.load_config(path))
    line = e.value.violations[0]
    assert line.startswith(f"{path}: {key} = {value} is not supported by fxsmc.Controller")


def test_controller_update_arguments():
    ctrl = fxsmc.Controller(FFSMC)
    with pytest.raises(fxsmc.ConfigError) as e:
        ctrl.update(0.0, math.nan)
    assert one_error(e) == "fxsmc.Controller.update: x1 = nan must be a finite number"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        ctrl.update("0", 2.0)
    assert one_error(e) == "fxsmc.Controller.update: t = '0' must be a real number"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.Controller(42)
    assert one_error(e).startswith("fxsmc.Controller: config = 42 must be a fxsmc.Config or the path")


def test_plant_arguments_raise_config_errors():
    def f(t, x1, x2):
        return 0.0
    with pytest.raises(fxsmc.ConfigError) as e:  # used to be a plain ValueError
        fxsmc.Plant(f, f, f, f, f, eta=-1.0)
    assert one_error(e) == "fxsmc.Plant: eta = -1.0 must be positive and finite (Assumption 1: |x2| <= eta)"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.Plant(f, f, f, f, f, eta="1")
    assert one_error(e) == "fxsmc.Plant: eta = '1' must be a real number"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.Plant(f, 2.0, f, f, f, eta=1.0)
    assert one_error(e) == "fxsmc.Plant: g = 2.0 must be callable as g(t, x1) -> float"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.simulate(FFSMC, plant="manipulator")
    assert one_error(e) == "fxsmc.simulate: plant = 'manipulator' must be a fxsmc.Plant or None"


def test_simulate_on_a_multi_joint_configuration_raises_config_error():
    with pytest.raises(fxsmc.ConfigError) as e:  # used to be a plain ValueError about run_multi()
        fxsmc.simulate("configs/examples/two_link.toml")
    assert one_error(e).startswith(
        'configs/examples/two_link.toml: plant.model = "two-link" is not supported by fxsmc.simulate')


def test_result_item_is_a_signal_name():
    r = fxsmc.simulate(FFSMC, ["simulation.t_final=0.01"])
    with pytest.raises(fxsmc.ConfigTypeError) as e:  # used to be pybind's "incompatible arguments"
        r[0]
    assert one_error(e).startswith("fxsmc.Result: name = 0 must be a signal name (one of Result.names)")
    with pytest.raises(KeyError, match="no signal 'x3'"):
        r["x3"]
    assert r["x1"][0] == 2.0


def test_config_and_path_arguments():
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.simulate(42)
    assert one_error(e).startswith("fxsmc.simulate: config = 42 must be a fxsmc.Config or the path")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.bounds(None)
    assert one_error(e).startswith("fxsmc.bounds: config = None must be a path")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.Config.from_toml(b'method = "ffsmc"\n')
    assert one_error(e).startswith("fxsmc.Config.from_toml: text = b'method = \"ffsmc\"\\n' must be a str")
    assert fxsmc.load_config(pathlib.Path(FFSMC)).method == "ffsmc"  # os.PathLike, as simulate


def test_config_set_and_get_check_key_and_value():
    cfg = fxsmc.paper_config("ffsmc")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        cfg.set(3, 1.0)
    assert one_error(e).startswith("fxsmc.Config.set: key = 3 must be a str")
    with pytest.raises(fxsmc.ConfigError) as e:
        cfg.set("gains.a=[1, 1, 1, 1]", 2)  # would have been split at the first '='
    assert one_error(e).startswith("fxsmc.Config.set: key = 'gains.a=[1, 1, 1, 1]' must be a TOML key")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        cfg.set("gains.a", {"x": 1})
    assert one_error(e).startswith("fxsmc.Config.set: gains.a = {'x': 1} cannot be written as a TOML value")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        cfg.get(0)
    assert one_error(e).startswith("fxsmc.Config.get: key = 0 must be a str")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        cfg.set_toml(["gains.a=[7, 7, 30, 10]"])
    assert one_error(e).startswith("fxsmc.Config.set_toml: key_value = ['gains.a=[7, 7, 30, 10]'] must be")
    assert cfg.overrides == []  # nothing applied
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.toml_value(object())
    assert one_error(e).startswith("fxsmc.toml_value: value = <object object at")


def test_paper_config_method_uses_the_schema_message():
    with pytest.raises(fxsmc.ConfigError) as e:  # used to be a plain ValueError
        fxsmc.paper_config("pid")
    p = run_cli("validate", FFSMC, "--set", 'method="pid"')
    assert p.returncode == 2
    cli = [line.split(": ", 1)[1] for line in cli_errors(p.stderr)]
    assert [line.split(": ", 1)[1] for line in e.value.violations] == cli
    assert e.value.violations[0].startswith('fxsmc.paper_config: method = "pid"')
    with pytest.raises(fxsmc.ConfigTypeError):
        fxsmc.paper_config(["ffsmc"])


def test_reproduce_arguments():
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.reproduce(t_final="10")  # used to run: float("10")
    assert one_error(e) == "fxsmc.reproduce: t_final = '10' must be a real number"
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.reproduce(t_final=1.0, at=0.5)  # used to fail with "'float' object is not iterable"
    assert one_error(e).startswith("fxsmc.reproduce: at = 0.5 must be a sequence of final times")
    with pytest.raises(fxsmc.ConfigTypeError) as e:
        fxsmc.reproduce(t_final=1.0, at=[0.5, "1"])
    assert one_error(e) == "fxsmc.reproduce: at[1] = '1' must be a real number"
    with pytest.raises(fxsmc.ConfigError) as e:  # the range: simulation.t_final's rule, the CLI's words
        fxsmc.reproduce(t_final=-1.0)
    assert any("simulation.t_final = -1" in v for v in e.value.violations)


def test_exact_fixed_time_bound_checks_its_exponents():
    assert fxsmc.exact_fixed_time_bound(1.0, 0.5, 1.0, 1.5) > 0
    for args, line in [((1.0, 1.5, 1.0, 2.0), "a = 1.5 must lie in (0, 1)"),
                       ((1.0, 0.5, 1.0, 0.9), "b = 0.9 must be greater than 1 and finite"),
                       ((-1.0, 0.5, 1.0, 2.0), "alpha = -1.0 must be positive and finite"),
                       ((1.0, 0.5, 0, 2.0), "beta = 0 must be positive and finite")]:
        with pytest.raises(fxsmc.ConfigError) as e:  # used to return a meaningless number or nan
            fxsmc.exact_fixed_time_bound(*args)
        assert one_error(e) == "fxsmc.exact_fixed_time_bound: " + line
    with pytest.raises(fxsmc.ConfigTypeError):
        fxsmc.exact_fixed_time_bound(1.0, "0.5", 1.0, 2.0)
