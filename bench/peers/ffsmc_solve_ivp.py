#!/usr/bin/python3
"""The paper's FFSMC case with scipy's solve_ivp, where it applies.

solve_ivp integrates x' = F(t, x) with its own (adaptive) steps and evaluates F wherever its
method needs it. The backward-difference reading (configs/paper/ffsmc.toml) is not such an F:
x1', x1'' and q' are sampled at t_k = k h from the stored samples x1(t_k), x1(t_{k-1}), ... and
held constant over [t_k, t_k+1] (a sampled-data element with memory). A single solve_ivp call
over [0, t_f] can neither sample at t_k nor hold a value between samples, so it cannot reproduce
the reading. What applies is what a Simulink/MATLAB user does for a sampled-data block: one
solve_ivp call per sample interval [t_k, t_k + h], with the held estimate passed through `args`
and the state carried across intervals. Inside each interval the integrator is RK45 (adaptive,
rtol/atol below) instead of fixed-step RK4, so the result agrees with fxsmc only to the
integration tolerance, not to round-off; the comparison uses a looser, stated tolerance for it.

Prints one JSON object like ffsmc_loop.py.
Usage: ffsmc_solve_ivp.py [--t-final 10] [--step 0.001] [--rtol 1e-9] [--atol 1e-12]
"""
import argparse
import json
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ffsmc_loop as m  # noqa: E402  (same equations: controller, plant, reference, metrics)


def simulate(t_final, h, rtol, atol):
    n = round(t_final / h)
    x = np.array([2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # eq. (34)
    bd = m.BackwardDifference(h)
    rows = np.empty((n + 1, 10))
    for k in range(n + 1):
        t = k * h
        ref = m.reference(t)
        est = bd.push(x[0], ref[1], x[7])
        u, dhat, Z, _ = m.controller(t, x[0], x[2:], est, ref)
        d = m.disturbance(t, x[0], x[1])
        rows[k] = [u, x[0] - ref[0], x[1] - ref[1], x[2] - ref[0], x[4] - ref[1],
                   x[2] - x[0], x[4] - x[1], Z, dhat - d, t]
        if k == n:
            break
        t_next = (k + 1) * h
        sol = solve_ivp(m.rhs, (t, t_next), x, method="RK45", args=(est,),
                        rtol=rtol, atol=atol, first_step=t_next - t)
        x = sol.y[:, -1]
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-final", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=1e-12)
    a = ap.parse_args()
    t0, c0 = time.perf_counter(), time.process_time()
    rows = simulate(a.t_final, a.step, a.rtol, a.atol)
    met = m.metrics(rows, a.step)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"peer": "python-solve_ivp", "metrics": met, "wall_s": wall, "cpu_s": cpu}))


if __name__ == "__main__":
    main()
