"""A plant given by Python callables, through the same ClosedLoop / simulate templates."""
import math

import numpy as np
import pytest

import fxsmc

# The manipulator of eq. (32)-(36), written here from the paper (J = 1, B = 2, MGL = 10).
THETA1, THETA2, ETA, DDOT, C1 = -2.0, -10.0, 1.0, 1.1, 1e-4


def f(t, x1, x2):
    return THETA1 * x2 + THETA2 * math.sin(x1)


def g(t, x1):
    return 1.0


def d(t, x1, x2):
    return 0.1 * math.sqrt(x1 * x1 + x2 * x2) + 0.1 * math.sin(10.0 * t)


def delta1(t, x1, xh2):
    return abs(THETA1) * (abs(xh2) + ETA)


def delta2(t, x1, xh2):
    return abs(THETA1) * (abs(C1 * xh2) + delta1(t, x1, xh2) + DDOT)


MANIPULATOR = fxsmc.Plant(f, g, d, delta1, delta2, ETA)
KEYS = ("ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1", "IAE_xtilde2", "IAE_Z")


@pytest.mark.parametrize("method", ["ffsmc", "ofsmc"])
def test_python_manipulator_matches_the_builtin(method):
    ov = ["simulation.t_final=2"]
    ref = fxsmc.simulate(f"configs/paper/{method}.toml", ov)
    py = fxsmc.simulate(f"configs/paper/{method}.toml", ov, plant=MANIPULATOR)
    assert py.plant == "python" and py.metrics["run"]["plant"] == "python callables"
    assert len(py) == len(ref)
    # Not bit-identical: Python's sqrt(x1^2 + x2^2) vs C++ std::hypot differ in the last ulp,
    # and the switching laws amplify such differences a little. 1e-9 relative is far below
    # any difference between methods or step sizes (those are >= 1e-3).
    for k in KEYS:
        assert py.metrics[k] == pytest.approx(ref.metrics[k], rel=1e-9), k
    np.testing.assert_allclose(py.x1, ref.x1, rtol=0, atol=1e-9)
    np.testing.assert_allclose(py.d, ref.d, rtol=0, atol=1e-9)


def test_a_different_python_plant_changes_the_run():
    heavy = fxsmc.Plant(lambda t, x1, x2: THETA1 * x2 + THETA2 * math.sin(x1), lambda t, x1: 0.5, d, delta1, delta2, ETA)
    a = fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=1"], plant=MANIPULATOR)
    b = fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=1"], plant=heavy)
    assert a.ok and b.ok
    assert abs(a.metrics["ISV_u"] - b.metrics["ISV_u"]) > 1e-3 * a.metrics["ISV_u"]


def test_call_counts_d_only_in_the_plant():
    calls = {k: 0 for k in ("f", "g", "d", "delta1", "delta2")}

    def counted(name, fn):
        def w(*a):
            calls[name] += 1
            return fn(*a)
        return w

    p = fxsmc.Plant(counted("f", f), counted("g", g), counted("d", d), counted("delta1", delta1),
                    counted("delta2", delta2), ETA)
    r = fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=0.01"], plant=p)
    steps, n = len(r) - 1, len(r)
    # Per sample (n): one evaluation that is both the log and RK4's k1 (controller f, g, delta1,
    # delta2 + plant f, g, d), d once more for the logged true d, and g for the eq. (8) check
    # |g| > g_min. Per step: RK4 stages 2-4, each controller 4 + plant 3.
    # d is called by the plant side only (the model has no d).
    assert calls["d"] == 3 * steps + 2 * n
    assert calls["delta1"] == calls["delta2"] == 3 * steps + n
    assert calls["f"] == 6 * steps + 2 * n
    assert calls["g"] == 6 * steps + 3 * n
    assert sum(calls.values()) == 21 * steps + 9 * n  # the "30 calls per step" of the docs
    assert 21 * steps + 9 * n == 30 * steps + 9


def test_exceptions_from_callables_are_re_raised():
    def bad_d(t, x1, x2):
        if t > 0.05:
            raise ZeroDivisionError("boom at t > 0.05")
        return 0.0

    p = fxsmc.Plant(f, g, bad_d, delta1, delta2, ETA)
    with pytest.raises(ZeroDivisionError, match="boom"):
        fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=1"], plant=p)
    with pytest.raises(TypeError, match="Plant.d returned 'x', which is not a real number"):
        fxsmc.simulate("configs/paper/ffsmc.toml", ["simulation.t_final=0.01"],
                       plant=fxsmc.Plant(f, g, lambda t, x1, x2: "x", delta1, delta2, ETA))


def test_plant_arguments_are_checked():
    with pytest.raises(TypeError, match="d = 1.0 must be callable"):
        fxsmc.Plant(f, g, 1.0, delta1, delta2, ETA)
    with pytest.raises(TypeError, match="fxsmc.Plant or None"):
        fxsmc.simulate("configs/paper/ffsmc.toml", plant=f)
    with pytest.raises(ValueError, match="eta"):
        fxsmc.Plant(f, g, d, delta1, delta2, 0.0)


def test_python_plant_runs_sampled_mode_sensor_and_actuator():
    """The Python plant goes through the same composition as the built-in plants: the sampled
    controller, the [measurement] sensor and the [actuator] limit all apply (they used to be
    ignored silently)."""
    cfg = "configs/robustness/ffsmc_levant_sampled.toml"
    ov = ["simulation.t_final=1", "actuator.u_max=20.0", "actuator.anti_windup=true"]
    ref = fxsmc.simulate(cfg, ov)
    py = fxsmc.simulate(cfg, ov, plant=MANIPULATOR)
    assert py.metrics["run"]["controller_mode"] == "sampled"
    # 1e-4 rad of sensor noise reaches the controller, the applied u is limited
    assert np.max(np.abs(py.x1_meas - py.x1)) > 1e-5
    assert np.max(np.abs(py.u)) <= 20.0 < np.max(np.abs(py.u_cmd))
    # sqrt vs std::hypot in d differ in the last ulp (see above); the sampled loop keeps it small
    for k in KEYS:
        assert py.metrics[k] == pytest.approx(ref.metrics[k], rel=1e-6), k
