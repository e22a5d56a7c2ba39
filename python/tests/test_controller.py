"""The deployable controller from Python: the same object the sampled mode runs."""
import math

import fxsmc
import pytest


@pytest.mark.parametrize("extra", [[], ["simulation.switching=\"implicit\"",
                                         "simulation.derivatives=\"known-input\""]])
def test_controller_in_a_loop_matches_sampled_mode(extra):
    # Drive the paper's manipulator by hand (RK4, u held) with fxsmc.Controller and compare with
    # the library's own sampled-mode run: identical equations and order -> agreement to 1e-9.
    # With extra keys (issue 16): fxsmc.Controller honours switching and the known-input source.
    sets = ["simulation.controller_mode=\"sampled\"", "simulation.t_final=1"] + extra
    cfg = fxsmc.load_config("configs/paper/ffsmc.toml", sets)
    ref = fxsmc.simulate(cfg)
    ctrl = fxsmc.Controller(cfg)
    assert ctrl.sample_time == pytest.approx(1e-3)
    J, B, MGL, h = 1.0, 2.0, 10.0, 1e-3

    def acc(t, x1, x2, u):  # eq. (33) with d of eq. (35): the plant side only
        d = 0.1 * math.hypot(x1, x2) + 0.1 * math.sin(10 * t)
        return -B / J * x2 - MGL / J * math.sin(x1) + u / J + d

    x1, x2 = 2.0, -1.0
    us = []
    for k in range(1001):
        t = k * h
        u = ctrl.update(t, x1)
        us.append(u)
        f = lambda tt, a, b: (b, acc(tt, a, b, u))  # noqa: E731
        k1 = f(t, x1, x2)
        k2 = f(t + h / 2, x1 + h / 2 * k1[0], x2 + h / 2 * k1[1])
        k3 = f(t + h / 2, x1 + h / 2 * k2[0], x2 + h / 2 * k2[1])
        k4 = f(t + h, x1 + h * k3[0], x2 + h * k3[1])
        x1 += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        x2 += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    for k in (0, 10, 500, 1000):
        assert us[k] == pytest.approx(ref.u[k], rel=1e-9, abs=1e-9), k
    assert set(ctrl.last) >= {"u", "dhat", "s1", "s2", "sigma", "xi", "Z"}


def test_controller_rejects_oracle_with_the_cli_message():
    cfg = fxsmc.load_config("configs/paper/ffsmc.toml", ["simulation.derivatives=\"oracle\""])
    with pytest.raises(fxsmc.ConfigError, match="oracle"):
        fxsmc.Controller(cfg)
