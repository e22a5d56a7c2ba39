#!/usr/bin/python3
"""Independent re-implementation of the FFSMC / FTSMC closed loop for an expression plant
(docs/plants.md), written from the paper's equations (12)-(15), (25)-(28) and the documented
readings (backward-difference derivatives held over the RK4 stages, docs/interpretation.md#7),
not from fxsmc's C++ code. Expressions are evaluated by Python (not muParser).

Usage: ffsmc_reference.py CONFIG.toml [--t-final T] [--json]
Prints the Table 2 metrics (IAE eq. 29, ISV eq. 30, trapezoidal) as JSON.
"""
import argparse
import json
import math
import sys
import tomllib

TABLE1 = dict(a=[7, 7, 30, 10], b=[7, 7, 30, 10], p=[101] * 4, q=[103] * 4, m=[105] * 4, n=[103] * 4,
              iota=[0.1, 0.1], r=[0.1, 0.1], c=[1e-4] * 5, beta1=0.5, beta2=1.1, singularity_eps=1e-9)
# Table 1 has a column per method: a config without [gains] runs its method's column.
TABLE1_BY_METHOD = dict(ffsmc=TABLE1, ftsmc=dict(TABLE1, a=[14, 14, 30, 10], b=[14, 14, 30, 10]))

FUNCS = {k: getattr(math, k) for k in ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                                        "asinh", "acosh", "atanh", "exp", "sqrt", "log2", "log10")}
FUNCS.update(abs=abs, ln=math.log, log=math.log, sign=lambda v: (v > 0) - (v < 0), min=min, max=max,
             _pi=math.pi, _e=math.e)


def compile_expr(text, names, constants):
    """muParser syntax -> Python: '^' is power. Evaluated with math functions only."""
    code = compile(str(text).replace("^", "**"), "<expr>", "eval")
    env = dict(FUNCS)
    env.update(constants)
    env["__builtins__"] = {}

    def f(*vals):
        loc = dict(zip(names, vals))
        return float(eval(code, env, loc))
    return f


def sign(a):  # eq. (1)
    return 1.0 if a > 0 else (-1.0 if a < 0 else 0.0)


def sig(a, b):  # Definition 1
    return 0.0 if a == 0 else sign(a) * abs(a) ** b


def abs_pow(a, b):
    return 0.0 if a == 0 else abs(a) ** b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("config")
    ap.add_argument("--t-final", type=float)
    args = ap.parse_args()
    cfg = tomllib.load(open(args.config, "rb"))
    method = cfg.get("method", "ffsmc")
    if method not in ("ffsmc", "ftsmc"):
        sys.exit("only ffsmc / ftsmc are re-implemented here")
    ft = method == "ffsmc"  # fixed-time terms B_j and beta2 (eq. 12-15) vs eq. (25)-(28)
    G = dict(TABLE1_BY_METHOD[method])
    G.update(cfg.get("gains", {}))
    sim = cfg.get("simulation", {})
    if sim.get("derivatives", "backward-difference") != "backward-difference":
        sys.exit("only the backward-difference reading is re-implemented here")
    t0 = float(sim.get("t0", 0.0))
    tf = float(args.t_final if args.t_final is not None else sim.get("t_final", 10.0))
    h = float(sim.get("step", 1e-3))
    consts = {k: float(v) for k, v in cfg.get("constants", {}).items()}
    P = cfg["plant"]
    assert P["model"] == "expression"
    f = compile_expr(P["f"], ("t", "x1", "x2"), consts)
    g = compile_expr(P["g"], ("t", "x1"), consts)
    d = compile_expr(P["d"], ("t", "x1", "x2"), consts)
    delta1 = compile_expr(P["delta1"], ("t", "x1", "xhat2"), consts)
    delta2 = compile_expr(P["delta2"], ("t", "x1", "xhat2"), consts)
    eta = float(P.get("eta", 1.0))
    R = cfg.get("reference", {"model": "paper"})
    if R.get("model", "paper") == "expression":
        x1d = compile_expr(R["x1d"], ("t",), consts)
        x2d = compile_expr(R["x2d"], ("t",), consts)
        x2d_dot = compile_expr(R["x2d_dot"], ("t",), consts)
    else:
        A, w, ph = R.get("amplitude", 1.0), R.get("omega", 1.0), R.get("phase", 0.0)
        x1d = lambda t: A * math.cos(w * t + ph)
        x2d = lambda t: -A * w * math.sin(w * t + ph)
        x2d_dot = lambda t: -A * w * w * math.cos(w * t + ph)
    I = dict(x1=2.0, x2=-1.0, xhat1=0.0, xhat2=0.0, h=0.0, u1=0.0)
    I.update(cfg.get("initial", {}))
    I.setdefault("xhat11", I["xhat2"])

    a, b = G["a"], [bb if ft else 0.0 for bb in G["b"]]
    pq = [G["p"][j] / G["q"][j] for j in range(4)]
    mn = [G["m"][j] / G["n"][j] for j in range(4)]
    c, r, iota, b1, b2, eps = G["c"], G["r"], G["iota"], G["beta1"], G["beta2"], G["singularity_eps"]

    def AB(j, rho):  # A_j + B_j, eq. (12)
        return a[j] * sig(rho, pq[j]) + b[j] * sig(rho, mn[j])

    def dAB(j, rho, rdot):  # time derivative of A_j + B_j (|rho| floored by eps in A_j)
        ra = max(abs(rho), eps)
        return a[j] * pq[j] * ra ** (pq[j] - 1) * rdot + b[j] * mn[j] * abs_pow(rho, mn[j] - 1) * rdot

    def law(t, X, est):
        """Controller + observers (eq. 12-15); X = [x1, x2, xh1, xh11, xh2, u1, h, Pint, Xint].
        Only x1 = X[0] and the controller's own states are read."""
        x1 = X[0]
        xh1, xh11, xh2, u1, hh, Pint, Xint = X[2:]
        r1, r2, r2dot = x1d(t), x2d(t), x2d_dot(t)
        fh, gg = f(t, x1, xh2), g(t, x1)
        d1, d2 = delta1(t, x1, xh2), delta2(t, x1, xh2)
        x1dot_est, x1ddot_est, qdot_est = est
        e1 = x1 - r1
        e1d = x1dot_est - r2
        s1 = e1d + AB(0, e1)
        dab1 = dAB(0, e1, e1d)
        ab2 = AB(1, s1)
        xt1 = xh1 - x1
        ab3 = AB(2, xt1)
        xh1dot = -ab3 + xh11                     # eq. (14)
        sigma = (xh1dot - x1dot_est) + ab3       # eq. (12)
        q = e1d - Pint                           # q = e1' - int p
        Z = hh - q                               # Z = h - q
        xi = Z + Xint                            # xi = Z + int (A4 + B4)
        ab4 = AB(3, Z)
        k = r[0] * abs_pow(xi, b1) + (r[1] * abs_pow(xi, b2) if ft else 0.0)
        h1 = -k * sign(xi)                       # eq. (15)
        dhat = h1 - ab4 + qdot_est               # eq. (15)
        u = (-fh + r2dot - dab1 - ab2 - dhat + u1) / gg   # eq. (13)
        gu = gg * u
        xh2dot = -c[0] * xh2 + fh + gu           # eq. (14)
        s2 = (x1ddot_est - r2dot + dab1) + ab2   # eq. (12): s2 = s1' + A2 + B2
        w_ = abs(xh2) + eta
        Q1 = -c[1] * abs_pow(sigma, b1) - c[2] * w_ ** b1
        if ft:
            Q1 += -c[3] * abs_pow(sigma, b2) - c[4] * w_ ** b2
        Q = -2.0 * (abs(dhat) + d1) - abs(c[0] * xh2) + Q1   # eq. (14)
        ku = d2 + iota[0] * abs_pow(s2, b1) + (iota[1] * abs_pow(s2, b2) if ft else 0.0)
        rate = [xh1dot, Q * sign(sigma) + fh + gu, xh2dot, -ku * sign(s2), dhat, fh + gu - r2dot, ab4]
        return u, dhat, Z, rate

    def rhs(t, X, est):
        u, _, _, rate = law(t, X, est)
        x1, x2 = X[0], X[1]
        return [x2, f(t, x1, x2) + g(t, x1) * u + d(t, x1, x2)] + rate   # eq. (8)

    X = [I["x1"], I["x2"], I["xhat1"], I["xhat11"], I["xhat2"], I["u1"], I["h"], 0.0, 0.0]
    n = round((tf - t0) / h)
    ys, qprev = [], 0.0
    rows = []
    for k in range(n + 1):
        t = t0 + k * h
        # Backward differences of sampled x1 and of q, once per step, held (zero until enough samples).
        ys.insert(0, X[0])
        del ys[3:]
        x1dot = (ys[0] - ys[1]) / h if len(ys) >= 2 else 0.0
        x1ddot = (ys[0] - 2 * ys[1] + ys[2]) / h ** 2 if len(ys) >= 3 else 0.0
        qk = (x1dot - x2d(t)) - X[7]
        qdot = (qk - qprev) / h if k >= 2 else 0.0
        qprev = qk
        est = (x1dot, x1ddot, qdot)
        u, dhat, Z, _ = law(t, X, est)
        r1, r2 = x1d(t), x2d(t)
        rows.append((u, X[0] - r1, X[1] - r2, X[2] - r1, X[4] - r2, X[2] - X[0], X[4] - X[1], Z))
        if k == n:
            break
        F = lambda tt, XX: rhs(tt, XX, est)
        k1 = F(t, X)
        k2 = F(t + h / 2, [x + h / 2 * v for x, v in zip(X, k1)])
        k3 = F(t + h / 2, [x + h / 2 * v for x, v in zip(X, k2)])
        k4 = F(t + h, [x + h * v for x, v in zip(X, k3)])
        X = [x + h / 6 * (p1 + 2 * p2 + 2 * p3 + p4) for x, p1, p2, p3, p4 in zip(X, k1, k2, k3, k4)]

    def trap(vals):
        return h * (sum(vals) - 0.5 * (vals[0] + vals[-1]))
    cols = list(zip(*rows))
    out = {"ISV_u": trap([v * v for v in cols[0]])}
    for name, i in (("IAE_e1", 1), ("IAE_e2", 2), ("IAE_ehat1", 3), ("IAE_ehat2", 4), ("IAE_xtilde1", 5),
                    ("IAE_xtilde2", 6), ("IAE_Z", 7)):
        out[name] = trap([abs(v) for v in cols[i]])
    out["t_final"] = t0 + n * h
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
