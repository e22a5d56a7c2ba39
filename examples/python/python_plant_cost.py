"""Wall-clock cost of a Python-callable plant vs the built-in manipulator (docs/python.md).
    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_plant_cost.py
"""
import math, time, statistics, fxsmc
T1, T2, ETA, DD, C1 = -2.0, -10.0, 1.0, 1.1, 1e-4
f = lambda t, x1, x2: T1 * x2 + T2 * math.sin(x1)
g = lambda t, x1: 1.0
d = lambda t, x1, x2: 0.1 * math.sqrt(x1*x1 + x2*x2) + 0.1 * math.sin(10 * t)
d1 = lambda t, x1, xh2: abs(T1) * (abs(xh2) + ETA)
d2 = lambda t, x1, xh2: abs(T1) * (abs(C1 * xh2) + d1(t, x1, xh2) + DD)
p = fxsmc.Plant(f, g, d, d1, d2, ETA)
c = fxsmc.paper_config("ffsmc", ["metrics.steady_from=10"])
ts = {"built-in": [], "python": []}
for _ in range(15):
    for label, kw in (("built-in", {}), ("python", {"plant": p})):
        t0 = time.perf_counter(); fxsmc.simulate(c, **kw); ts[label].append(time.perf_counter() - t0)
for k, v in ts.items():
    print(f"{k:9} min {min(v):.3f} s  median {statistics.median(v):.3f} s  ({min(v)/1e4*1e6:.1f} / {statistics.median(v)/1e4*1e6:.1f} us/step)")
