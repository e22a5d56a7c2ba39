#!/usr/bin/python3
"""The paper's FFSMC case (Section 5.1, Table 1) as the fastest plain Python a user would write:
the loop of ffsmc_loop.py (classical RK4, h = 0.001, t_f = 10, backward-difference derivatives
held over the four RK4 stages) with the 9-element state in local floats instead of a numpy array,
`math` functions and every constant in locals, the RHS written out in each of the four RK4 stages
(no call), the RK4 combination element by element, and the metrics summed in the loop.

It does the same floating-point operations in the same order as ffsmc_loop.py, on the same libm,
with these exact rewrites only (so it agrees with fxsmc to round-off, like ffsmc_loop.py;
bench/compare.py checks it at 1e-9 relative):
- sig(rho, b) = sign(rho) |rho|^b by a branch on the sign (negation is exact);
- |x|^0.5 (beta1) by math.sqrt, correctly rounded, as fxsmc does (pow(x, 0.5) is within 1 ulp);
- sin x1 once per stage (f(t, x^) and the plant); cos t, sin t and sin 10t once per distinct time
  point (stages 2 and 3 share t + h/2; stage 4's t + h is the next step's t_k when both are the
  same double);
- the logged sample at t_k is RK4's first stage (the same evaluation with the same arguments);
- the trapezoid sums accumulate in the loop (numpy sums pairwise: the round-off differs, ~1e-15).

The four copies of the RHS in the loop are the same text (a change to one is a change to all four).

Prints one JSON object like ffsmc_loop.py.
Usage: ffsmc_fast.py [--t-final 10] [--step 0.001]
"""
import argparse
import json
import math
import time


def simulate(t_final=10.0, h=1e-3):
    """The Table 2 metrics (eq. 29-30, trapezoid rule) of one run, as a dict."""
    sin, cos, hypot, sqrt, abs_ = math.sin, math.cos, math.hypot, math.sqrt, abs  # locals
    # Table 1 (FFSMC column; a_j = b_j) and eq. (32)-(36)
    A0, A1, A2, A3 = 7.0, 7.0, 30.0, 10.0
    PQ = 101.0 / 103.0          # p_j / q_j
    MN = 105.0 / 103.0          # m_j / n_j
    PQM1, MNM1 = PQ - 1.0, MN - 1.0
    EPS = 1e-9                  # singularity_eps (interp-9)
    A0PQ, B0MN = A0 * PQ, A0 * MN
    A0PQ_EPS = A0PQ * EPS ** PQM1
    I0, I1 = 0.1, 0.1           # iota_1, iota_2
    R0, R1 = 0.1, 0.1           # r_1, r_2
    C0, C2, C4 = 1e-4, 1e-4, 1e-4   # c_1..c_5 = 1e-4; NC1 = -c_2, NC3 = -c_4
    NC1, NC3 = -1e-4, -1e-4
    BETA2 = 1.1                 # beta1 = 0.5: sqrt
    J, BD, MGL, ETA, DDOT = 1.0, 2.0, 10.0, 1.0, 1.1
    TH1, TH2, INV_J = -BD / J, -MGL / J, 1.0 / J
    ATH1 = abs(TH1)

    n = round(t_final / h)
    half, h6, inv_h = 0.5 * h, h / 6.0, 1.0 / h
    x1, x2, xh1, xh11, xh2, u1, hs, P, Xi = 2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0  # eq. (34)
    y0 = y1 = q0 = 0.0          # backward-difference stencil: x1 at t_k-1, t_k-2; q at t_k-1
    t4 = None                   # t + h of the last step, with its cos, sin, sin 10t
    c4 = s4 = s104 = 0.0
    isv = ia1 = ia2 = ia3 = ia4 = ia5 = ia6 = ia7 = ia8 = 0.0
    for k in range(n + 1):
        t = k * h
        if t == t4:
            c, s, s10 = c4, s4, s104
        else:
            c, s, s10 = cos(t), sin(t), sin(10.0 * t)
        # x1', x1'', q' at t_k (zero until the stencil has samples), held over the four stages;
        # q = e1' - int p dt with x2d = -sin t
        y2, y1, y0 = y1, y0, x1
        x1dot = (y0 - y1) * inv_h if k >= 1 else 0.0
        x1ddot = (y0 - 2.0 * y1 + y2) * inv_h * inv_h if k >= 2 else 0.0
        q_prev = q0
        q0 = (x1dot + s) - P
        qdot = (q0 - q_prev) * inv_h if k >= 2 else 0.0
        # stage 1 at (t_k, x): also the logged sample
        # The RHS below, repeated in every stage: z = the stage's state (x1, x2, x^1, x^11, x^2,
        # u1, h, P, Xi); c, s, s10 = cos, sin, sin 10 of the stage's time (reference and d,
        # eq. 35); rates r1..r9; eq. (12)-(15), plant eq. (33).
        z1 = x1
        z2 = x2
        z3 = xh1
        z4 = xh11
        z5 = xh2
        z6 = u1
        z7 = hs
        z8 = P
        z9 = Xi
        sx1 = sin(z1)                    # sin x1 of f(t, x^) and of the plant
        f_hat = TH1 * z5 + TH2 * sx1
        d1 = ATH1 * (abs_(z5) + ETA)
        d2 = ATH1 * (abs_(C0 * z5) + d1 + DDOT)
        e1 = z1 - c                      # x1 - x1d
        e1dot = x1dot + s                # x1' - x2d
        ae = abs_(e1)                    # s1 = e1' + A_1 + B_1, dab1 = (A_1 + B_1)' (eps: interp-9)
        if ae != 0.0:
            ab = A0 * ae ** PQ + A0 * ae ** MN
            s1 = e1dot + ab if e1 > 0.0 else e1dot - ab
            dab1 = (A0PQ * (ae if ae > EPS else EPS) ** PQM1 * e1dot
                    + B0MN * ae ** MNM1 * e1dot)
        else:
            s1 = e1dot
            dab1 = A0PQ_EPS * e1dot
        if s1 > 0.0:                     # A_2 + B_2 of s1
            ab2 = A1 * s1 ** PQ + A1 * s1 ** MN
        elif s1 < 0.0:
            a = -s1
            ab2 = -(A1 * a ** PQ + A1 * a ** MN)
        else:
            ab2 = 0.0
        xt1 = z3 - z1                    # A_3 + B_3 of x~1
        if xt1 > 0.0:
            ab3 = A2 * xt1 ** PQ + A2 * xt1 ** MN
        elif xt1 < 0.0:
            a = -xt1
            ab3 = -(A2 * a ** PQ + A2 * a ** MN)
        else:
            ab3 = 0.0
        r3 = -ab3 + z4                   # x^1'
        sigma = (r3 - x1dot) + ab3
        Z = z7 - (e1dot - z8)            # h - q
        xi = Z + z9
        if Z > 0.0:                      # A_4 + B_4 of Z
            r9 = A3 * Z ** PQ + A3 * Z ** MN
        elif Z < 0.0:
            a = -Z
            r9 = -(A3 * a ** PQ + A3 * a ** MN)
        else:
            r9 = 0.0
        if xi > 0.0:
            h1 = -(R0 * sqrt(xi) + R1 * xi ** BETA2)
        elif xi < 0.0:
            a = -xi
            h1 = R0 * sqrt(a) + R1 * a ** BETA2
        else:
            h1 = 0.0
        dhat = h1 - r9 + qdot
        r7 = dhat
        u = (-f_hat - c - dab1 - ab2 - dhat + z6) / INV_J
        gu = INV_J * u
        w = abs_(z5) + ETA
        if sigma != 0.0:
            a = abs_(sigma)
            q1 = NC1 * sqrt(a) - C2 * sqrt(w)
            q1 += NC3 * a ** BETA2 - C4 * w ** BETA2
        else:
            q1 = -C2 * sqrt(w)
            q1 += -C4 * w ** BETA2
        Q = -2.0 * (abs_(dhat) + d1) - abs_(C0 * z5) + q1
        s2 = ((x1ddot + c) + dab1) + ab2
        if s2 > 0.0:                     # -k sign(s2)
            r6 = -(d2 + I0 * sqrt(s2) + I1 * s2 ** BETA2)
        elif s2 < 0.0:
            a = -s2
            r6 = d2 + I0 * sqrt(a) + I1 * a ** BETA2
        else:
            r6 = 0.0
        if sigma > 0.0:                  # Q sign(sigma) + f^ + g u
            r4 = Q + f_hat + gu
        elif sigma < 0.0:
            r4 = -Q + f_hat + gu
        else:
            r4 = f_hat + gu
        r5 = -C0 * z5 + f_hat + gu
        r8 = f_hat + gu + c
        d = 0.1 * hypot(z1, z2) + 0.1 * s10
        r1 = z2
        r2 = TH1 * z2 + TH2 * sx1 + INV_J * u + d
        # the logged sample at t_k: integrands of eq. (29)-(30); the ends weigh 1/2
        v0, v1, v2, v3, v4 = u * u, abs_(x1 - c), abs_(x2 + s), abs_(xh1 - c), abs_(xh2 + s)
        v5, v6, v7, v8 = abs_(xh1 - x1), abs_(xh2 - x2), abs_(Z), abs_(dhat - d)
        if k == n:
            isv += 0.5 * v0
            ia1 += 0.5 * v1
            ia2 += 0.5 * v2
            ia3 += 0.5 * v3
            ia4 += 0.5 * v4
            ia5 += 0.5 * v5
            ia6 += 0.5 * v6
            ia7 += 0.5 * v7
            ia8 += 0.5 * v8
            break
        isv += v0
        ia1 += v1
        ia2 += v2
        ia3 += v3
        ia4 += v4
        ia5 += v5
        ia6 += v6
        ia7 += v7
        ia8 += v8
        if k == 0:
            isv, ia1, ia2, ia3, ia4 = 0.5 * isv, 0.5 * ia1, 0.5 * ia2, 0.5 * ia3, 0.5 * ia4
            ia5, ia6, ia7, ia8 = 0.5 * ia5, 0.5 * ia6, 0.5 * ia7, 0.5 * ia8
        # S = k1 + 2 k2 + 2 k3 + k4, summed in that order
        S1 = r1
        S2 = r2
        S3 = r3
        S4 = r4
        S5 = r5
        S6 = r6
        S7 = r7
        S8 = r8
        S9 = r9
        z1 = x1 + half * r1
        z2 = x2 + half * r2
        z3 = xh1 + half * r3
        z4 = xh11 + half * r4
        z5 = xh2 + half * r5
        z6 = u1 + half * r6
        z7 = hs + half * r7
        z8 = P + half * r8
        z9 = Xi + half * r9
        # stage 2 at t + h/2
        t2 = t + half
        c, s, s10 = cos(t2), sin(t2), sin(10.0 * t2)
        sx1 = sin(z1)                    # sin x1 of f(t, x^) and of the plant
        f_hat = TH1 * z5 + TH2 * sx1
        d1 = ATH1 * (abs_(z5) + ETA)
        d2 = ATH1 * (abs_(C0 * z5) + d1 + DDOT)
        e1 = z1 - c                      # x1 - x1d
        e1dot = x1dot + s                # x1' - x2d
        ae = abs_(e1)                    # s1 = e1' + A_1 + B_1, dab1 = (A_1 + B_1)' (eps: interp-9)
        if ae != 0.0:
            ab = A0 * ae ** PQ + A0 * ae ** MN
            s1 = e1dot + ab if e1 > 0.0 else e1dot - ab
            dab1 = (A0PQ * (ae if ae > EPS else EPS) ** PQM1 * e1dot
                    + B0MN * ae ** MNM1 * e1dot)
        else:
            s1 = e1dot
            dab1 = A0PQ_EPS * e1dot
        if s1 > 0.0:                     # A_2 + B_2 of s1
            ab2 = A1 * s1 ** PQ + A1 * s1 ** MN
        elif s1 < 0.0:
            a = -s1
            ab2 = -(A1 * a ** PQ + A1 * a ** MN)
        else:
            ab2 = 0.0
        xt1 = z3 - z1                    # A_3 + B_3 of x~1
        if xt1 > 0.0:
            ab3 = A2 * xt1 ** PQ + A2 * xt1 ** MN
        elif xt1 < 0.0:
            a = -xt1
            ab3 = -(A2 * a ** PQ + A2 * a ** MN)
        else:
            ab3 = 0.0
        r3 = -ab3 + z4                   # x^1'
        sigma = (r3 - x1dot) + ab3
        Z = z7 - (e1dot - z8)            # h - q
        xi = Z + z9
        if Z > 0.0:                      # A_4 + B_4 of Z
            r9 = A3 * Z ** PQ + A3 * Z ** MN
        elif Z < 0.0:
            a = -Z
            r9 = -(A3 * a ** PQ + A3 * a ** MN)
        else:
            r9 = 0.0
        if xi > 0.0:
            h1 = -(R0 * sqrt(xi) + R1 * xi ** BETA2)
        elif xi < 0.0:
            a = -xi
            h1 = R0 * sqrt(a) + R1 * a ** BETA2
        else:
            h1 = 0.0
        dhat = h1 - r9 + qdot
        r7 = dhat
        u = (-f_hat - c - dab1 - ab2 - dhat + z6) / INV_J
        gu = INV_J * u
        w = abs_(z5) + ETA
        if sigma != 0.0:
            a = abs_(sigma)
            q1 = NC1 * sqrt(a) - C2 * sqrt(w)
            q1 += NC3 * a ** BETA2 - C4 * w ** BETA2
        else:
            q1 = -C2 * sqrt(w)
            q1 += -C4 * w ** BETA2
        Q = -2.0 * (abs_(dhat) + d1) - abs_(C0 * z5) + q1
        s2 = ((x1ddot + c) + dab1) + ab2
        if s2 > 0.0:                     # -k sign(s2)
            r6 = -(d2 + I0 * sqrt(s2) + I1 * s2 ** BETA2)
        elif s2 < 0.0:
            a = -s2
            r6 = d2 + I0 * sqrt(a) + I1 * a ** BETA2
        else:
            r6 = 0.0
        if sigma > 0.0:                  # Q sign(sigma) + f^ + g u
            r4 = Q + f_hat + gu
        elif sigma < 0.0:
            r4 = -Q + f_hat + gu
        else:
            r4 = f_hat + gu
        r5 = -C0 * z5 + f_hat + gu
        r8 = f_hat + gu + c
        d = 0.1 * hypot(z1, z2) + 0.1 * s10
        r1 = z2
        r2 = TH1 * z2 + TH2 * sx1 + INV_J * u + d
        S1 += 2.0 * r1
        S2 += 2.0 * r2
        S3 += 2.0 * r3
        S4 += 2.0 * r4
        S5 += 2.0 * r5
        S6 += 2.0 * r6
        S7 += 2.0 * r7
        S8 += 2.0 * r8
        S9 += 2.0 * r9
        z1 = x1 + half * r1
        z2 = x2 + half * r2
        z3 = xh1 + half * r3
        z4 = xh11 + half * r4
        z5 = xh2 + half * r5
        z6 = u1 + half * r6
        z7 = hs + half * r7
        z8 = P + half * r8
        z9 = Xi + half * r9
        # stage 3 at t + h/2 (the same time functions)
        sx1 = sin(z1)                    # sin x1 of f(t, x^) and of the plant
        f_hat = TH1 * z5 + TH2 * sx1
        d1 = ATH1 * (abs_(z5) + ETA)
        d2 = ATH1 * (abs_(C0 * z5) + d1 + DDOT)
        e1 = z1 - c                      # x1 - x1d
        e1dot = x1dot + s                # x1' - x2d
        ae = abs_(e1)                    # s1 = e1' + A_1 + B_1, dab1 = (A_1 + B_1)' (eps: interp-9)
        if ae != 0.0:
            ab = A0 * ae ** PQ + A0 * ae ** MN
            s1 = e1dot + ab if e1 > 0.0 else e1dot - ab
            dab1 = (A0PQ * (ae if ae > EPS else EPS) ** PQM1 * e1dot
                    + B0MN * ae ** MNM1 * e1dot)
        else:
            s1 = e1dot
            dab1 = A0PQ_EPS * e1dot
        if s1 > 0.0:                     # A_2 + B_2 of s1
            ab2 = A1 * s1 ** PQ + A1 * s1 ** MN
        elif s1 < 0.0:
            a = -s1
            ab2 = -(A1 * a ** PQ + A1 * a ** MN)
        else:
            ab2 = 0.0
        xt1 = z3 - z1                    # A_3 + B_3 of x~1
        if xt1 > 0.0:
            ab3 = A2 * xt1 ** PQ + A2 * xt1 ** MN
        elif xt1 < 0.0:
            a = -xt1
            ab3 = -(A2 * a ** PQ + A2 * a ** MN)
        else:
            ab3 = 0.0
        r3 = -ab3 + z4                   # x^1'
        sigma = (r3 - x1dot) + ab3
        Z = z7 - (e1dot - z8)            # h - q
        xi = Z + z9
        if Z > 0.0:                      # A_4 + B_4 of Z
            r9 = A3 * Z ** PQ + A3 * Z ** MN
        elif Z < 0.0:
            a = -Z
            r9 = -(A3 * a ** PQ + A3 * a ** MN)
        else:
            r9 = 0.0
        if xi > 0.0:
            h1 = -(R0 * sqrt(xi) + R1 * xi ** BETA2)
        elif xi < 0.0:
            a = -xi
            h1 = R0 * sqrt(a) + R1 * a ** BETA2
        else:
            h1 = 0.0
        dhat = h1 - r9 + qdot
        r7 = dhat
        u = (-f_hat - c - dab1 - ab2 - dhat + z6) / INV_J
        gu = INV_J * u
        w = abs_(z5) + ETA
        if sigma != 0.0:
            a = abs_(sigma)
            q1 = NC1 * sqrt(a) - C2 * sqrt(w)
            q1 += NC3 * a ** BETA2 - C4 * w ** BETA2
        else:
            q1 = -C2 * sqrt(w)
            q1 += -C4 * w ** BETA2
        Q = -2.0 * (abs_(dhat) + d1) - abs_(C0 * z5) + q1
        s2 = ((x1ddot + c) + dab1) + ab2
        if s2 > 0.0:                     # -k sign(s2)
            r6 = -(d2 + I0 * sqrt(s2) + I1 * s2 ** BETA2)
        elif s2 < 0.0:
            a = -s2
            r6 = d2 + I0 * sqrt(a) + I1 * a ** BETA2
        else:
            r6 = 0.0
        if sigma > 0.0:                  # Q sign(sigma) + f^ + g u
            r4 = Q + f_hat + gu
        elif sigma < 0.0:
            r4 = -Q + f_hat + gu
        else:
            r4 = f_hat + gu
        r5 = -C0 * z5 + f_hat + gu
        r8 = f_hat + gu + c
        d = 0.1 * hypot(z1, z2) + 0.1 * s10
        r1 = z2
        r2 = TH1 * z2 + TH2 * sx1 + INV_J * u + d
        S1 += 2.0 * r1
        S2 += 2.0 * r2
        S3 += 2.0 * r3
        S4 += 2.0 * r4
        S5 += 2.0 * r5
        S6 += 2.0 * r6
        S7 += 2.0 * r7
        S8 += 2.0 * r8
        S9 += 2.0 * r9
        z1 = x1 + h * r1
        z2 = x2 + h * r2
        z3 = xh1 + h * r3
        z4 = xh11 + h * r4
        z5 = xh2 + h * r5
        z6 = u1 + h * r6
        z7 = hs + h * r7
        z8 = P + h * r8
        z9 = Xi + h * r9
        # stage 4 at t + h
        t4 = t + h
        c4, s4, s104 = cos(t4), sin(t4), sin(10.0 * t4)
        c, s, s10 = c4, s4, s104
        sx1 = sin(z1)                    # sin x1 of f(t, x^) and of the plant
        f_hat = TH1 * z5 + TH2 * sx1
        d1 = ATH1 * (abs_(z5) + ETA)
        d2 = ATH1 * (abs_(C0 * z5) + d1 + DDOT)
        e1 = z1 - c                      # x1 - x1d
        e1dot = x1dot + s                # x1' - x2d
        ae = abs_(e1)                    # s1 = e1' + A_1 + B_1, dab1 = (A_1 + B_1)' (eps: interp-9)
        if ae != 0.0:
            ab = A0 * ae ** PQ + A0 * ae ** MN
            s1 = e1dot + ab if e1 > 0.0 else e1dot - ab
            dab1 = (A0PQ * (ae if ae > EPS else EPS) ** PQM1 * e1dot
                    + B0MN * ae ** MNM1 * e1dot)
        else:
            s1 = e1dot
            dab1 = A0PQ_EPS * e1dot
        if s1 > 0.0:                     # A_2 + B_2 of s1
            ab2 = A1 * s1 ** PQ + A1 * s1 ** MN
        elif s1 < 0.0:
            a = -s1
            ab2 = -(A1 * a ** PQ + A1 * a ** MN)
        else:
            ab2 = 0.0
        xt1 = z3 - z1                    # A_3 + B_3 of x~1
        if xt1 > 0.0:
            ab3 = A2 * xt1 ** PQ + A2 * xt1 ** MN
        elif xt1 < 0.0:
            a = -xt1
            ab3 = -(A2 * a ** PQ + A2 * a ** MN)
        else:
            ab3 = 0.0
        r3 = -ab3 + z4                   # x^1'
        sigma = (r3 - x1dot) + ab3
        Z = z7 - (e1dot - z8)            # h - q
        xi = Z + z9
        if Z > 0.0:                      # A_4 + B_4 of Z
            r9 = A3 * Z ** PQ + A3 * Z ** MN
        elif Z < 0.0:
            a = -Z
            r9 = -(A3 * a ** PQ + A3 * a ** MN)
        else:
            r9 = 0.0
        if xi > 0.0:
            h1 = -(R0 * sqrt(xi) + R1 * xi ** BETA2)
        elif xi < 0.0:
            a = -xi
            h1 = R0 * sqrt(a) + R1 * a ** BETA2
        else:
            h1 = 0.0
        dhat = h1 - r9 + qdot
        r7 = dhat
        u = (-f_hat - c - dab1 - ab2 - dhat + z6) / INV_J
        gu = INV_J * u
        w = abs_(z5) + ETA
        if sigma != 0.0:
            a = abs_(sigma)
            q1 = NC1 * sqrt(a) - C2 * sqrt(w)
            q1 += NC3 * a ** BETA2 - C4 * w ** BETA2
        else:
            q1 = -C2 * sqrt(w)
            q1 += -C4 * w ** BETA2
        Q = -2.0 * (abs_(dhat) + d1) - abs_(C0 * z5) + q1
        s2 = ((x1ddot + c) + dab1) + ab2
        if s2 > 0.0:                     # -k sign(s2)
            r6 = -(d2 + I0 * sqrt(s2) + I1 * s2 ** BETA2)
        elif s2 < 0.0:
            a = -s2
            r6 = d2 + I0 * sqrt(a) + I1 * a ** BETA2
        else:
            r6 = 0.0
        if sigma > 0.0:                  # Q sign(sigma) + f^ + g u
            r4 = Q + f_hat + gu
        elif sigma < 0.0:
            r4 = -Q + f_hat + gu
        else:
            r4 = f_hat + gu
        r5 = -C0 * z5 + f_hat + gu
        r8 = f_hat + gu + c
        d = 0.1 * hypot(z1, z2) + 0.1 * s10
        r1 = z2
        r2 = TH1 * z2 + TH2 * sx1 + INV_J * u + d
        x1 += h6 * (S1 + r1)
        x2 += h6 * (S2 + r2)
        xh1 += h6 * (S3 + r3)
        xh11 += h6 * (S4 + r4)
        xh2 += h6 * (S5 + r5)
        u1 += h6 * (S6 + r6)
        hs += h6 * (S7 + r7)
        P += h6 * (S8 + r8)
        Xi += h6 * (S9 + r9)
    names = ["ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1", "IAE_xtilde2",
             "IAE_Z", "IAE_dtilde"]
    return {name: v * h for name, v in zip(names, (isv, ia1, ia2, ia3, ia4, ia5, ia6, ia7, ia8))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-final", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=1e-3)
    a = ap.parse_args()
    t0, c0 = time.perf_counter(), time.process_time()
    m = simulate(a.t_final, a.step)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"peer": "python-fast", "metrics": m, "wall_s": wall, "cpu_s": cpu}))


if __name__ == "__main__":
    main()
