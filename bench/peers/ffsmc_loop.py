#!/usr/bin/python3
"""The paper's FFSMC case (Section 5.1, Table 1) as a Python user would write it: a plain loop,
classical RK4, h = 0.001, t_f = 10, numpy arrays for the state.

Same equations and same reading as fxsmc (configs/paper/ffsmc.toml, derivatives =
"backward-difference"): x1', x1'' and q' are backward differences of the sampled x1 and of
q = e1' - int p dt, computed once per step at t_k and held over the four RK4 stages; a difference
whose stencil lacks samples is 0. The controller reads only x1 and its own states.

Prints one JSON object: the Table 2 metrics (trapezoid IAE/ISV, eq. 29-30) and the wall time of
the simulation loop (interpreter start-up excluded).
Usage: ffsmc_loop.py [--t-final 10] [--step 0.001]
"""
import argparse
import json
import math
import time

import numpy as np

# Table 1 (FFSMC column) and eq. (32)-(36)
A = [7.0, 7.0, 30.0, 10.0]
B = [7.0, 7.0, 30.0, 10.0]
PQ = 101.0 / 103.0          # p_j / q_j
MN = 105.0 / 103.0          # m_j / n_j
IOTA = [0.1, 0.1]
R = [0.1, 0.1]
C = [1e-4] * 5
BETA1, BETA2 = 0.5, 1.1
EPS = 1e-9                  # singularity_eps (interp-9)
J, BD, MGL, ETA, DDOT = 1.0, 2.0, 10.0, 1.0, 1.1
TH1, TH2, INV_J = -BD / J, -MGL / J, 1.0 / J


def sign(a):                # eq. (1), sign(0) = 0
    return 1.0 if a > 0.0 else (-1.0 if a < 0.0 else 0.0)


def sig(a, b):              # Definition 1
    return 0.0 if a == 0.0 else sign(a) * abs(a) ** b


def abs_pow(a, b):
    return 0.0 if a == 0.0 else abs(a) ** b


def AB(j, rho):             # A_j + B_j, eq. (12)
    return A[j] * sig(rho, PQ) + B[j] * sig(rho, MN)


def reference(t):           # eq. (35)
    return math.cos(t), -math.sin(t), -math.cos(t)


def controller(t, x1, c, est, ref):
    """eq. (12)-(15). c = [xh1, xh11, xh2, u1, h, P, Xi]; est = (x1', x1'', q')."""
    xh1, xh11, xh2, u1, h, P, Xi = c
    x1dot, x1ddot, qdot = est
    x1d, x2d, x2d_dot = ref
    f_hat = TH1 * xh2 + TH2 * math.sin(x1)
    d1 = abs(TH1) * (abs(xh2) + ETA)
    d2 = abs(TH1) * (abs(C[0] * xh2) + d1 + DDOT)
    e1 = x1 - x1d
    e1dot = x1dot - x2d
    s1 = e1dot + AB(0, e1)
    dab1 = (A[0] * PQ * max(abs(e1), EPS) ** (PQ - 1.0) * e1dot
            + B[0] * MN * abs_pow(e1, MN - 1.0) * e1dot)
    ab2 = AB(1, s1)
    xt1 = xh1 - x1
    ab3 = AB(2, xt1)
    xh1dot = -ab3 + xh11
    sigma = (xh1dot - x1dot) + ab3
    q = e1dot - P
    Z = h - q
    xi = Z + Xi
    ab4 = AB(3, Z)
    h1 = -(R[0] * abs_pow(xi, BETA1) + R[1] * abs_pow(xi, BETA2)) * sign(xi)
    dhat = h1 - ab4 + qdot
    u = (-f_hat + x2d_dot - dab1 - ab2 - dhat + u1) / INV_J
    gu = INV_J * u
    xh2dot = -C[0] * xh2 + f_hat + gu
    s2 = ((x1ddot - x2d_dot) + dab1) + ab2
    w = abs(xh2) + ETA
    q1 = -C[1] * abs_pow(sigma, BETA1) - C[2] * w ** BETA1
    q1 += -C[3] * abs_pow(sigma, BETA2) - C[4] * w ** BETA2
    Q = -2.0 * (abs(dhat) + d1) - abs(C[0] * xh2) + q1
    k = d2 + IOTA[0] * abs_pow(s2, BETA1) + IOTA[1] * abs_pow(s2, BETA2)
    rate = [xh1dot, Q * sign(sigma) + f_hat + gu, xh2dot, -k * sign(s2), dhat,
            f_hat + gu - x2d_dot, ab4]
    return u, dhat, Z, rate


def disturbance(t, x1, x2):  # eq. (35)
    return 0.1 * math.hypot(x1, x2) + 0.1 * math.sin(10.0 * t)


def rhs(t, x, est):
    u, _, _, rate = controller(t, x[0], x[2:], est, reference(t))
    dx = np.empty(9)
    dx[0] = x[1]
    dx[1] = TH1 * x[1] + TH2 * math.sin(x[0]) + INV_J * u + disturbance(t, x[0], x[1])
    dx[2:] = rate
    return dx


def rk4_step(f, t, x, h):
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, x + (0.5 * h) * k1)
    k3 = f(t + 0.5 * h, x + (0.5 * h) * k2)
    k4 = f(t + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class BackwardDifference:
    """x1', x1'' and q' at t_k, held over the step (zero until the stencil has samples)."""

    def __init__(self, h):
        self.inv_h = 1.0 / h
        self.y = [0.0, 0.0, 0.0]
        self.q0 = 0.0
        self.count = 0

    def push(self, x1, x2d, p_int):
        self.y = [x1, self.y[0], self.y[1]]
        q_prev = self.q0
        self.count += 1
        y0, y1, y2 = self.y
        x1dot = (y0 - y1) * self.inv_h if self.count >= 2 else 0.0
        x1ddot = (y0 - 2.0 * y1 + y2) * self.inv_h * self.inv_h if self.count >= 3 else 0.0
        self.q0 = (x1dot - x2d) - p_int
        qdot = (self.q0 - q_prev) * self.inv_h if self.count >= 3 else 0.0
        return (x1dot, x1ddot, qdot)


def simulate(t_final=10.0, h=1e-3):
    n = round(t_final / h)
    x = np.array([2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # eq. (34); xhat11 = xhat2
    bd = BackwardDifference(h)
    rows = np.empty((n + 1, 10))
    for k in range(n + 1):
        t = k * h
        ref = reference(t)
        est = bd.push(x[0], ref[1], x[7])
        u, dhat, Z, _ = controller(t, x[0], x[2:], est, ref)
        d = disturbance(t, x[0], x[1])
        rows[k] = [u, x[0] - ref[0], x[1] - ref[1], x[2] - ref[0], x[4] - ref[1],
                   x[2] - x[0], x[4] - x[1], Z, dhat - d, t]
        if k == n:
            break
        x = rk4_step(lambda tt, xx: rhs(tt, xx, est), t, x, h)
    return rows


def trapz(v, h):            # eq. (29)-(30), uniform step
    return (0.5 * (v[0] + v[-1]) + v[1:-1].sum()) * h


def metrics(rows, h):
    names = ["IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1", "IAE_xtilde2", "IAE_Z",
             "IAE_dtilde"]
    m = {"ISV_u": trapz(rows[:, 0] ** 2, h)}
    for i, name in enumerate(names):
        m[name] = trapz(np.abs(rows[:, i + 1]), h)
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-final", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=1e-3)
    a = ap.parse_args()
    t0, c0 = time.perf_counter(), time.process_time()
    rows = simulate(a.t_final, a.step)
    m = metrics(rows, a.step)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"peer": "python-loop", "metrics": m, "wall_s": wall, "cpu_s": cpu}))


if __name__ == "__main__":
    main()
