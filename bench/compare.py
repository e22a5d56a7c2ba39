#!/usr/bin/python3
"""`make bench`: fxsmc against the peers a user would write instead, in one run.

1. Agreement first: every timed run of every peer must reproduce fxsmc's Table 2 metrics
   (ISV_u, IAE_*) within the stated tolerance, or no time is reported for it (exit 1).
2. Interleaved repetitions (fxsmc, Python (fastest), Python loop (numpy state), Octave,
   solve_ivp, fxsmc, ...): median wall and CPU time per simulation, ratios peer/fxsmc.
3. Google Benchmark (build/bin/bench_fxsmc): ns of one controller+observer evaluation, one RHS,
   one RK4 step, libm per-call costs; the transcendental floor = counted calls x cost.
4. Cost as work grows: fxsmc time vs t_f and vs 1/h; sweep throughput vs threads.
5. The sweep rate: the whole `fxsmc sweep configs/sweeps/paper_ic.toml --threads 2` command
   (results.csv written) with `--engine scalar` and `--engine simd`; runs/s = runs / wall.
6. The goals of the speed issue, each measured as the whole command a user runs: the paper_ic
   sweep with the widest SIMD level and capped at AVX2, the sampled sweep
   (configs/sweeps/paper_ic_sampled.toml), `fxsmc tune configs/tune/paper_ffsmc.toml --threads 2`,
   and one run in process against the fastest Python loop. With --floor-bin (and
   --floor-bin-avx2) a floor instrument (a standalone C++ program of the same runs, built by the
   user: `FX tput 3 b32ownF` prints {"threads": 2, "traj_per_s_med": ...}; the AVX2 build's widest
   version is b4ownF) is run in the same minute as the sweep and the ratio is reported.

Writes OUT/results.json (OUT defaults to results/bench, git-ignored) and prints a summary.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"
# Agreement tolerances (relative, per metric). The loops do the same operations as fxsmc on the
# same libm, so they agree to round-off (observed ~1e-14); 1e-9 leaves room for the few-ulp
# differences of the optimised controller growing through 10^4 steps. solve_ivp integrates each
# sample interval with adaptive RK45 (rtol 1e-6) instead of RK4: it agrees to its tolerance only.
TOL = {"python-fast": 1e-9, "python-loop": 1e-9, "octave-loop": 1e-9, "python-solve_ivp": 1e-3}
# Row labels of the printed table (results.json keeps the keys above).
LABEL = {"python-fast": "python (fastest)", "python-loop": "python-loop (numpy state)"}
SWEEP_SPEC = "configs/sweeps/paper_ic.toml"
SAMPLED_SPEC = "configs/sweeps/paper_ic_sampled.toml"
TUNE_SPEC = "configs/tune/paper_ffsmc.toml"


def run_json(cmd, timeout=3600):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("{")][-1]
    out = json.loads(line)
    out["process_wall_s"] = wall
    return out


def check(name, got, ref):
    # ref: fxsmc_timed's "metrics", the integral indexes of include/fxsmc/metrics/metric_table.hpp
    worst = max(abs(got[k] - ref[k]) / abs(ref[k]) for k in ref)
    ok = worst <= TOL[name]
    if not ok:
        bad = {k: (got[k], ref[k]) for k in ref if abs(got[k] - ref[k]) / abs(ref[k]) > TOL[name]}
        print(f"bench: {name} DISAGREES with fxsmc (worst rel {worst:.3g} > {TOL[name]:g}): {bad}")
    return ok, worst


def fx_cmd(build, cfg, sets=(), reps=1):
    cmd = [f"{build}/bin/fxsmc_timed", cfg, "--reps", str(reps)]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def machine():
    info = {"date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "platform": platform.platform()}
    try:
        ls = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for key in ["Model name", "CPU(s)", "Thread(s) per core", "CPU max MHz", "L2 cache", "L3 cache"]:
            m = re.search(rf"^{re.escape(key)}:\s*(.+)$", ls, re.M)
            if m:
                info[key] = m.group(1).strip()
    except OSError:
        pass
    info["loadavg"] = os.getloadavg()
    return info


def gbench(build, min_time):
    p = subprocess.run([f"{build}/bin/bench_fxsmc", f"--benchmark_min_time={min_time}",
                        "--benchmark_filter=ControllerEval|Rhs|Rk4Step|Simulate10s|SweepThroughput|Libm_|Libmvec_",
                        "--benchmark_format=json"], cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"bench: bench_fxsmc failed:\n{p.stderr[-2000:]}")
    res = {}
    for b in json.loads(p.stdout)["benchmarks"]:
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
        e = {"real_ns": b["real_time"] * scale, "cpu_ns": b["cpu_time"] * scale}
        if "items_per_second" in b:
            e["items_per_second"] = b["items_per_second"]
        res[b["name"]] = e
    return res


def counts(build):
    """libm calls in one RK4 step of the paper loop, counted by the interposing test binary."""
    p = subprocess.run([f"{build}/bin/test_transcendental_count",
                        "--gtest_filter=TranscendentalCount.Rk4StepOfThePaperLoop"],
                       cwd=ROOT, capture_output=True, text=True)
    m = re.search(r"one RK4 step: (.*)", p.stdout)
    if p.returncode != 0 or not m:
        sys.exit(f"bench: test_transcendental_count failed:\n{p.stdout[-2000:]}")
    return {k: int(v) for k, v in re.findall(r"(\w+) (\d+)", m.group(1))}


def counts_real(build, cfg):
    """libm calls per simulated step of the real fxsmc_timed binary (LD_PRELOAD counter): one
    1 s simulation (1000 steps: RK4 whose first stage is the logged evaluation, + the held derivatives), no metrics."""
    env = dict(os.environ, LD_PRELOAD=f"{build}/lib/libm_count.so")
    p = subprocess.run([f"{build}/bin/fxsmc_timed", cfg, "--throughput", "--threads", "1", "--runs", "1",
                        "--set", "simulation.t_final=1.0"], cwd=ROOT, capture_output=True, text=True, env=env)
    m = re.search(r"libm_count: (.*)", p.stderr)
    if p.returncode != 0 or not m:
        sys.exit(f"bench: libm_count failed:\n{p.stderr[-2000:]}")
    total = {k: int(v) for k, v in re.findall(r"(\w+) (\d+)", m.group(1))}
    steps = 1000
    return {k: v / steps for k, v in total.items()}


def floor_ns(cnt, gb, per_call=None):
    cost = per_call or {
        "pow": gb["BM_Libm_pow"]["cpu_ns"] / 1024, "sin": gb["BM_Libm_sin"]["cpu_ns"] / 1024,
        "cos": gb["BM_Libm_cos"]["cpu_ns"] / 1024, "hypot": gb["BM_Libm_hypot"]["cpu_ns"] / 1024,
        "sincos": gb["BM_Libm_sincos"]["cpu_ns"] / 1024,
        "exp": gb["BM_Libm_exp"]["cpu_ns"] / 1024, "log": gb["BM_Libm_log"]["cpu_ns"] / 1024}
    return sum(cnt.get(k, 0) * cost[k] for k in cost), cost


def med(xs):
    return statistics.median(xs)


def label(name):
    return LABEL.get(name, name)


def sweep_spec(runs, tmp, rel=SWEEP_SPEC):
    """The spec rel, or (runs given and not its own count) a copy in tmp with `runs` samples and
    its base made absolute (the base path is relative to the spec's folder)."""
    src = os.path.join(ROOT, rel)
    with open(src) as f:
        text = f.read()
    full = int(re.search(r"^runs\s*=\s*(\d+)", text, re.M).group(1))
    if runs is None or runs == full:
        return src, full
    base = re.search(r'^base\s*=\s*"([^"]+)"', text, re.M).group(1)
    text = re.sub(r'^base\s*=\s*"[^"]+"',
                  lambda _: f'base = "{os.path.normpath(os.path.join(os.path.dirname(src), base))}"',
                  text, count=1, flags=re.M)
    text = re.sub(r"^runs\s*=\s*\d+", f"runs = {runs}", text, count=1, flags=re.M)
    path = os.path.join(tmp, f"{os.path.splitext(os.path.basename(rel))[0]}_{runs}.toml")
    with open(path, "w") as f:
        f.write(text)
    return path, runs


def time_sweep(build, spec, runs, engine, tmp, threads, cap=None):
    """Wall time of the whole `fxsmc sweep SPEC [--engine ENGINE] [--simd-cap CAP]` command:
    start-up, the runs and results.csv written. {"available": False} when the binary rejects
    --engine (it names it)."""
    out = os.path.join(tmp, f"sweep_{engine or 'scalar'}")
    cmd = [f"{build}/bin/fxsmc", "sweep", spec, "--out", out, "--force", "--threads", str(threads)]
    if engine:
        cmd += ["--engine", engine]
    if cap:
        cmd += ["--simd-cap", cap]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        if engine and "engine" in p.stderr:
            return {"available": False, "stderr": p.stderr.strip()[-500:]}
        sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    with open(os.path.join(out, "results.csv")) as f:
        rows = sum(1 for _ in f) - 1  # the header line
    if rows != runs:
        sys.exit(f"bench: {' '.join(cmd)} wrote {rows} rows to results.csv, not {runs}")
    return {"available": True, "wall_s": wall, "cmd": " ".join(cmd[1:]).replace(tmp, "TMP")}


def sweeps(build, runs, reps, threads=2):
    """Interleaved scalar/simd sweeps, `reps` of each: median wall and runs/s per engine. A build
    without --engine has one engine, scalar: it is timed without the flag and says so."""
    tmp = tempfile.mkdtemp(prefix="fxsmc_bench_sweep_")
    try:
        spec, n = sweep_spec(runs, tmp)
        got = {"scalar": [], "simd": []}
        flag, no_flag = True, None
        for _ in range(reps):
            for engine, done in got.items():
                if done and not done[-1]["available"]:
                    continue
                if flag:
                    o = time_sweep(build, spec, n, engine, tmp, threads)
                else:  # the build has no --engine flag: its one engine is scalar
                    o = no_flag if engine == "simd" else time_sweep(build, spec, n, None, tmp, threads)
                if engine == "scalar" and not o["available"]:
                    flag, no_flag = False, o
                    o = time_sweep(build, spec, n, None, tmp, threads)
                done.append(o)
                if o["available"]:
                    print(f"sweep {engine:6s}: {n} runs, {threads} threads, wall {o['wall_s']:.2f} s = "
                          f"{n / o['wall_s']:.0f} runs/s", flush=True)
                else:
                    print(f"sweep {engine:6s}: not in this build", flush=True)
        res = {"spec": SWEEP_SPEC, "runs": n, "full_spec": spec == os.path.join(ROOT, SWEEP_SPEC),
               "threads": threads, "reps": reps, "engine_flag": flag}
        for engine, done in got.items():
            if not done[-1]["available"]:
                res[engine] = {"available": False, "stderr": done[-1]["stderr"]}
                continue
            walls = [o["wall_s"] for o in done]
            res[engine] = {"available": True, "median_wall_s": med(walls), "runs_per_s": n / med(walls),
                           "wall_s": walls, "cmd": done[-1]["cmd"]}
        return res
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def floor_rate(binary, version, threads=2):
    """The floor instrument's rate of `version` (b32ownF: AVX-512, 4 registers of 8 lanes;
    b4ownF: AVX2) on `threads` threads (median of its 3 repetitions)."""
    p = subprocess.run([binary, "tput", "3", version], capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        sys.exit(f"bench: {binary} tput 3 {version} failed ({p.returncode}):\n{p.stderr[-1000:]}")
    for line in p.stdout.splitlines():
        line = line.strip()
        if line.startswith("{") and '"tput"' in line:
            o = json.loads(line)
            if o.get("threads") == threads:
                return o["traj_per_s_med"]
    sys.exit(f"bench: {binary} printed no {threads}-thread rate:\n{p.stdout[-1000:]}")


def goals_of_speed(build, a):
    """The speed issue's whole-command figures (docstring item 6), each with its goal."""
    tmp = tempfile.mkdtemp(prefix="fxsmc_bench_goals_")
    out = {}
    try:
        spec, n = sweep_spec(a.sweep_runs, tmp)
        for cap, fl, ver in [(None, a.floor_bin, "b32ownF"), ("avx2", a.floor_bin_avx2, "b4ownF")]:
            key = "paper_ic_" + (cap or "widest")
            # the instrument and the sweep in the same minute: instrument, sweep, instrument
            rates = [floor_rate(fl, ver)] if fl else []
            o = time_sweep(build, spec, n, "simd", tmp, 2, cap)
            if fl:
                rates.append(floor_rate(fl, ver))
            e = {"runs": n, "wall_s": o["wall_s"], "runs_per_s": n / o["wall_s"], "cmd": o["cmd"],
                 "full_spec": spec == os.path.join(ROOT, SWEEP_SPEC)}
            if rates:
                e["floor_runs_per_s"] = rates
                e["floor_version"] = ver
                e["ratio_to_floor"] = e["runs_per_s"] / statistics.mean(rates)
                e["goal"] = ">= 0.9 of the floor instrument"
                e["met"] = e["ratio_to_floor"] >= 0.9
            out[key] = e
            print(f"goal sweep {key}: {e['runs_per_s']:.0f} runs/s"
                  + (f", floor {statistics.mean(rates):.0f} -> {e['ratio_to_floor']:.2f}" if rates else ""),
                  flush=True)
        if os.path.exists(os.path.join(ROOT, SAMPLED_SPEC)):
            sspec, sn = sweep_spec(a.sampled_runs, tmp, SAMPLED_SPEC)
            res = {}
            for engine in ["scalar", "simd"]:
                o = time_sweep(build, sspec, sn, engine, tmp, 2)
                res[engine] = {"wall_s": o["wall_s"], "runs_per_s": sn / o["wall_s"], "cmd": o["cmd"]}
            res.update({"runs": sn, "goal": ">= 1000 runs/s (simd)", "met": res["simd"]["runs_per_s"] >= 1000,
                        "full_spec": sspec == os.path.join(ROOT, SAMPLED_SPEC)})
            out["paper_ic_sampled"] = res
            print(f"goal sampled sweep: simd {res['simd']['runs_per_s']:.0f} runs/s, scalar "
                  f"{res['scalar']['runs_per_s']:.0f} runs/s", flush=True)
        else:
            out["paper_ic_sampled"] = {"available": False, "why": f"{SAMPLED_SPEC} is missing"}
        # one run in process with the single-run SIMD engine (fxsmc_timed --engine simd)
        cfg = os.path.join(ROOT, "configs/paper/ffsmc.toml")
        o = run_json(fx_cmd(build, cfg, [f"simulation.t_final={a.t_final}"], reps=5) + ["--engine", "simd"])
        out["one_run_simd"] = {"cpu_s": med(o["sim_cpu_s"]), "wall_s": med(o["sim_s"]),
                               "engine": o.get("engine", "simd")}
        print(f"goal one run, simd engine: {out['one_run_simd']['cpu_s'] * 1e3:.2f} ms CPU", flush=True)
        if not a.skip_tune:
            tdir = os.path.join(tmp, "tune")
            cmd = [f"{build}/bin/fxsmc", "tune", os.path.join(ROOT, TUNE_SPEC), "--out", tdir, "--force",
                   "--threads", "2", "--no-plot"]
            t0 = time.perf_counter()
            p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            if p.returncode != 0:
                sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
            out["tune"] = {"spec": TUNE_SPEC, "wall_s": wall, "goal": "<= 10 s", "met": wall <= 10.0,
                           "cmd": " ".join(cmd[1:]).replace(tmp, "TMP")}
            print(f"goal tune: {wall:.1f} s", flush=True)
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def hardware_limit(build, cfg, min_time):
    """Google Benchmark and the libm call counts: one RK4 step against its transcendental floor."""
    gb = gbench(build, min_time)
    cnt = counts(build)
    fl, cost = floor_ns(cnt, gb)
    # The literal transcription (before issue 6), by reading the code: per RHS 18 pow, sin(x1) in
    # f(t, x̂) and in the plant, cos t and sin t of the reference, hypot and sin(10 t) of d.
    lit = {"pow": 4 * 18, "sin": 4 * 4, "cos": 4 * 1, "hypot": 4 * 1}
    fl_lit, _ = floor_ns(lit, gb, cost)
    step = gb["BM_Rk4Step"]["cpu_ns"]
    real = counts_real(build, cfg)
    fl_sim, _ = floor_ns(real, gb, cost)
    sim_step = gb["BM_Simulate10s"]["cpu_ns"] / 10000.0
    limit = {"counts_per_rk4_step": cnt, "per_call_ns": cost, "floor_ns": fl,
             "literal_counts_per_rk4_step": lit, "literal_floor_ns": fl_lit,
             "rk4_step_ns": step, "ratio_to_floor": step / fl, "ratio_to_literal_floor": step / fl_lit,
             "controller_eval_ns": gb["BM_ControllerEval"]["cpu_ns"], "rhs_ns": gb["BM_Rhs"]["cpu_ns"],
             "real_binary_counts_per_simulated_step": real, "simulated_step_floor_ns": fl_sim,
             "simulated_step_ns": sim_step, "simulated_step_ratio_to_floor": sim_step / fl_sim}
    return gb, limit


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "bench"))
    ap.add_argument("--reps", type=int, default=3, help="interleaved repetitions")
    ap.add_argument("--t-final", type=float, default=10.0, help="t_f of fxsmc and the Python loops")
    ap.add_argument("--octave-t-final", type=float, default=10.0,
                    help="t_f of the Octave run (cost per simulated second is scaled to --t-final)")
    ap.add_argument("--ivp-t-final", type=float, default=0.2,
                    help="t_f of the solve_ivp run (slow: adaptive RK45 per sample interval)")
    ap.add_argument("--min-time", default="0.2", help="Google Benchmark min time per benchmark (s)")
    ap.add_argument("--skip-octave", action="store_true")
    ap.add_argument("--skip-scaling", action="store_true")
    ap.add_argument("--skip-gbench", action="store_true",
                    help="no Google Benchmark and no libm call counts (the hardware-limit section)")
    ap.add_argument("--sweep-runs", type=int, default=None,
                    help=f"runs of the timed sweep (default: {SWEEP_SPEC}'s own, 10000); fewer = a quick "
                         "look, through a temporary copy of the spec")
    ap.add_argument("--sweep-reps", type=int, default=1, help="interleaved scalar/simd sweep repetitions")
    ap.add_argument("--sampled-runs", type=int, default=None,
                    help=f"runs of the timed sampled sweep (default: {SAMPLED_SPEC}'s own, 10000)")
    ap.add_argument("--floor-bin", default=None,
                    help="a floor instrument binary (`FX tput 3 b32ownF`), run beside the paper_ic sweep")
    ap.add_argument("--floor-bin-avx2", default=None,
                    help="the same instrument built for x86-64-v3, beside the sweep with --simd-cap avx2")
    ap.add_argument("--skip-tune", action="store_true", help="no timed `fxsmc tune` (about 10-25 s)")
    ap.add_argument("--skip-goals", action="store_true", help="no section 6 (the speed issue's goals)")
    a = ap.parse_args()
    if a.sweep_runs is not None and a.sweep_runs < 1:
        ap.error(f"--sweep-runs = {a.sweep_runs}: must be at least 1")
    if a.sampled_runs is not None and a.sampled_runs < 1:
        ap.error(f"--sampled-runs = {a.sampled_runs}: must be at least 1")
    for fb in [a.floor_bin, a.floor_bin_avx2]:
        if fb is not None and not os.access(fb, os.X_OK):
            ap.error(f"--floor-bin {fb}: not an executable file")
    if a.sweep_reps < 1:
        ap.error(f"--sweep-reps = {a.sweep_reps}: must be at least 1")
    os.makedirs(a.out, exist_ok=True)
    cfg = os.path.join(ROOT, "configs/paper/ffsmc.toml")
    tf = a.t_final

    peers = {"python-fast": (lambda t: [PY, "bench/peers/ffsmc_fast.py", "--t-final", str(t)], tf),
             "python-loop": (lambda t: [PY, "bench/peers/ffsmc_loop.py", "--t-final", str(t)], tf),
             "python-solve_ivp": (lambda t: [PY, "bench/peers/ffsmc_solve_ivp.py", "--t-final", str(t),
                                             "--rtol", "1e-6", "--atol", "1e-9"], a.ivp_t_final)}
    octave = ("skipped (--skip-octave)" if a.skip_octave else
              "not installed (no octave-cli on PATH)" if shutil.which("octave-cli") is None else "ran")
    if octave == "ran":
        peers["octave-loop"] = (lambda t: ["octave-cli", "--no-gui", "--quiet", "--norc",
                                           "bench/peers/ffsmc_loop.m", str(t), "0.001"], a.octave_t_final)
    # fxsmc reference metrics at every t_f a peer uses
    ref = {}
    for t in sorted({tf} | {p[1] for p in peers.values()}):
        ref[t] = run_json(fx_cmd(a.build, cfg, [f"simulation.t_final={t}"]))["metrics"]

    rec = {"fxsmc": {"wall": [], "cpu": [], "process_wall": []}}
    rec.update({n: {"wall": [], "cpu": [], "process_wall": [], "worst_rel": [], "t_final": p[1]}
                for n, p in peers.items()})
    agree = True
    for r in range(a.reps):
        fx = run_json(fx_cmd(a.build, cfg, [f"simulation.t_final={tf}"], reps=5))
        if fx["metrics"] != ref[tf]:  # fxsmc is deterministic: every run must give the same metrics
            print(f"bench: fxsmc run {r} differs from its reference run: {fx['metrics']} vs {ref[tf]}")
            agree = False
        rec["fxsmc"]["wall"].append(med(fx["sim_s"]))
        rec["fxsmc"]["cpu"].append(med(fx["sim_cpu_s"]))
        rec["fxsmc"]["metrics_s"] = fx["metrics_s"]
        t0 = time.perf_counter()
        subprocess.run([f"{a.build}/bin/fxsmc", "simulate", cfg, "--out", os.path.join(a.out, "simulate"),
                        "--force"], cwd=ROOT, capture_output=True, check=True)
        rec["fxsmc"]["process_wall"].append(time.perf_counter() - t0)
        for name, (cmd, t) in peers.items():
            if name == "python-solve_ivp" and r > 0:
                continue  # one run: it is ~100x slower per simulated second than the loop
            out = run_json(cmd(t))
            ok, worst = check(name, out["metrics"], ref[t])
            agree &= ok
            rec[name]["worst_rel"].append(worst)
            rec[name]["wall"].append(out["wall_s"])
            rec[name]["cpu"].append(out["cpu_s"])
            rec[name]["process_wall"].append(out["process_wall_s"])
            print(f"rep {r}: {label(name):25s} t_f={t:g} s wall {out['wall_s']:.3f} s cpu {out['cpu_s']:.3f} s "
                  f"(agrees to {worst:.1e})", flush=True)
        print(f"rep {r}: {'fxsmc':25s} t_f={tf:g} s wall {rec['fxsmc']['wall'][-1] * 1e3:.2f} ms "
              f"cpu {rec['fxsmc']['cpu'][-1] * 1e3:.2f} ms", flush=True)
    if not agree:
        sys.exit("bench: a peer disagrees with fxsmc; no times reported")

    fx_wall, fx_cpu = med(rec["fxsmc"]["wall"]), med(rec["fxsmc"]["cpu"])
    summary = {"fxsmc": {"t_final": tf, "median_wall_s": fx_wall, "median_cpu_s": fx_cpu,
                         "metrics_s": rec["fxsmc"]["metrics_s"],
                         "cli_simulate_process_wall_s": med(rec["fxsmc"]["process_wall"])}}
    for name in peers:
        d = rec[name]
        scale = tf / d["t_final"]  # per simulated second, scaled to t_f (cost is linear in t_f)
        summary[name] = {"t_final": d["t_final"], "tolerance": TOL[name], "worst_rel": max(d["worst_rel"]),
                         "median_wall_s": med(d["wall"]), "median_cpu_s": med(d["cpu"]),
                         "scaled_to_t_final": scale != 1.0,
                         "ratio_wall": med(d["wall"]) * scale / fx_wall,
                         "ratio_cpu": med(d["cpu"]) * scale / fx_cpu,
                         "process_wall_s": med(d["process_wall"]), "runs": len(d["wall"])}

    gb, limit = ({}, {}) if a.skip_gbench else hardware_limit(a.build, cfg, a.min_time)

    scaling = {}
    if not a.skip_scaling:
        for t in [2.5, 5.0, 10.0, 20.0]:
            o = run_json(fx_cmd(a.build, cfg, [f"simulation.t_final={t}"], reps=3))
            scaling.setdefault("t_final", []).append({"t_final": t, "steps": o["steps"],
                                                      "cpu_s": med(o["sim_cpu_s"]), "wall_s": med(o["sim_s"])})
        for h in [2e-3, 1e-3, 5e-4, 2.5e-4]:
            o = run_json(fx_cmd(a.build, cfg, [f"simulation.step={h}"], reps=3))
            scaling.setdefault("step", []).append({"step": h, "steps": o["steps"],
                                                   "cpu_s": med(o["sim_cpu_s"]), "wall_s": med(o["sim_s"])})
        for th in [1, 2]:
            o = run_json([f"{a.build}/bin/fxsmc_timed", cfg, "--throughput", "--threads", str(th),
                          "--runs", "200"])
            scaling.setdefault("threads", []).append(o)
    for k, v in gb.items():
        if k.startswith("BM_SweepThroughput"):
            scaling.setdefault("gbench_threads", {})[k] = v.get("items_per_second")

    sw = sweeps(a.build, a.sweep_runs, a.sweep_reps)
    simd_rate = sw["simd"]["runs_per_s"] if sw["simd"]["available"] and sw["full_spec"] else None
    headline = {"sweep": sw, "one_run_cpu_ms": fx_cpu * 1e3, "one_run_wall_ms": fx_wall * 1e3,
                "one_run_t_final": tf, "ratio_basis": "cpu",
                "python_fastest_over_fxsmc": summary["python-fast"]["ratio_cpu"],
                "python_loop_numpy_over_fxsmc": summary["python-loop"]["ratio_cpu"],
                "octave": octave, "octave_over_fxsmc": summary.get("octave-loop", {}).get("ratio_cpu")}

    speed = {} if a.skip_goals else goals_of_speed(a.build, a)
    if "one_run_simd" in speed:
        speed["one_run_simd"]["python_fastest_over_it"] = (summary["python-fast"]["median_cpu_s"]
                                                           / speed["one_run_simd"]["cpu_s"])
    goals = {"python_loop_ratio_ge_100": summary["python-loop"]["ratio_cpu"],
             "python_fastest_ratio_ge_100": summary["python-fast"]["ratio_cpu"],
             "octave_ratio_ge_1000": summary.get("octave-loop", {}).get("ratio_cpu"),
             "rk4_step_within_2x_floor": limit.get("ratio_to_floor"),
             "sweep_runs_per_s_on_2_threads_ge_2500": simd_rate,
             "runs_per_s_on_2_threads_ge_1000": next((o["runs_per_s"] for o in scaling.get("threads", [])
                                                      if o["threads"] == 2), None),
             "runs_per_cpu_s_per_core": next((o["runs_per_cpu_s"] for o in scaling.get("threads", [])
                                              if o["threads"] == 2), None),
             "speed_issue": speed}
    res = {"machine": machine(), "summary": summary, "limit": limit, "scaling": scaling, "goals": goals,
           "headline": headline, "gbench": gb, "raw": rec}
    path = os.path.join(a.out, "results.json")
    with open(path + ".tmp", "w") as f:
        json.dump(res, f, indent=2)
    os.replace(path + ".tmp", path)

    print(f"\nmachine: {res['machine'].get('Model name')} ({res['machine'].get('CPU(s)')} CPUs), "
          f"load {res['machine']['loadavg'][0]:.1f}, {res['machine']['date_utc']}")
    print(f"{'program':25s} {'t_f':>5s} {'median wall':>12s} {'median cpu':>11s} {'x fxsmc (cpu)':>14s} "
          f"{'x fxsmc (wall)':>15s} {'agrees to':>10s}")
    print(f"{'fxsmc':25s} {tf:5g} {fx_wall * 1e3:10.2f}ms {fx_cpu * 1e3:9.2f}ms {1:14.0f} {1:15.0f} {'(ref)':>10s}")
    for name in peers:
        s = summary[name]
        star = "*" if s["scaled_to_t_final"] else " "
        print(f"{label(name):25s} {s['t_final']:5g} {s['median_wall_s']:11.3f}s {s['median_cpu_s']:10.3f}s "
              f"{s['ratio_cpu']:13.0f}{star} {s['ratio_wall']:14.0f}{star} {s['worst_rel']:10.1e}")
    print("  * per simulated second, scaled to t_f = %g s" % tf)
    if octave != "ran":
        print(f"octave-loop: {octave}")
    print(f"fxsmc metrics after the run (compute_metrics, incl. chattering FFT): "
          f"{med(summary['fxsmc']['metrics_s']) * 1e3:.1f} ms; `fxsmc simulate` process incl. CSV: "
          f"{summary['fxsmc']['cli_simulate_process_wall_s'] * 1e3:.0f} ms")
    if limit:
        step, cnt, cost = limit["rk4_step_ns"], limit["counts_per_rk4_step"], limit["per_call_ns"]
        fl, fl_lit, real = limit["floor_ns"], limit["literal_floor_ns"], limit["real_binary_counts_per_simulated_step"]
        fl_sim, sim_step = limit["simulated_step_floor_ns"], limit["simulated_step_ns"]
        print(f"controller+observer eval {limit['controller_eval_ns']:.0f} ns, RHS {limit['rhs_ns']:.0f} ns, "
              f"RK4 step {step:.0f} ns")
        print(f"libm calls per RK4 step {cnt}; per call (ns) "
              + ", ".join(f"{k} {v:.1f}" for k, v in cost.items()))
        print(f"transcendental floor {fl:.0f} ns/step -> RK4 step is {step / fl:.2f}x the floor "
              f"(literal code path: {fl_lit:.0f} ns floor)")
        print("real binary, per simulated step (RK4, k1 = the logged evaluation): "
              + ", ".join(f"{k} {v:g}" for k, v in real.items() if v)
              + f"; floor {fl_sim:.0f} ns, measured {sim_step:.0f} ns ({sim_step / fl_sim:.2f}x)")
        for k in ["BM_Libmvec_pow4", "BM_Libmvec_pow8"]:
            if k in gb:
                print(f"{k}: {gb[k]['cpu_ns'] / 1024:.2f} ns per element (scalar pow {cost['pow']:.2f} ns)")
    else:
        print("Google Benchmark and libm counts: skipped (--skip-gbench)")
    for o in scaling.get("threads", []):
        print(f"throughput: {o['threads']} thread(s): {o['runs_per_s']:.0f} runs/s of {tf:g} s (wall), "
              f"{o['runs_per_cpu_s']:.0f} runs per CPU-second")
    for row in scaling.get("t_final", []):
        print(f"t_f = {row['t_final']:5g} s: {row['steps']:6d} steps, cpu {row['cpu_s'] * 1e3:7.2f} ms")
    for row in scaling.get("step", []):
        print(f"h = {row['step']:.2e} s: {row['steps']:6d} steps, cpu {row['cpu_s'] * 1e3:7.2f} ms")

    print(f"\nsummary ({res['machine'].get('Model name')}, {res['machine'].get('CPU(s)')} CPUs, "
          f"{res['machine']['date_utc']}):")
    quick = "" if sw["full_spec"] else f" (--sweep-runs {sw['runs']}: a copy of the spec; not the goal's figure)"
    print(f"  sweep {sw['spec']}: {sw['runs']} runs, {sw['threads']} threads, the whole command "
          f"(results.csv written), median of {sw['reps']}{quick}")
    for engine in ["scalar", "simd"]:
        e = sw[engine]
        if e["available"]:
            note = "" if sw["engine_flag"] else " (no --engine flag in this build: its one engine)"
            print(f"    {engine:6s} engine: {e['runs_per_s']:7.0f} runs/s ({e['median_wall_s']:.2f} s wall){note}")
        else:
            print(f"    {engine} engine: not in this build")
    print(f"  one {tf:g} s FFSMC run (fxsmc_timed, in process): {fx_cpu * 1e3:.2f} ms CPU "
          f"({fx_wall * 1e3:.2f} ms wall), median of {a.reps}")
    print(f"  python (fastest) / fxsmc one run:          {summary['python-fast']['ratio_cpu']:6.0f}x (CPU)")
    print(f"  python-loop (numpy state) / fxsmc one run: {summary['python-loop']['ratio_cpu']:6.0f}x (CPU)")
    if "octave-loop" in summary:
        star = " (scaled from its t_f, see *)" if summary["octave-loop"]["scaled_to_t_final"] else ""
        print(f"  octave / fxsmc one run:                    {summary['octave-loop']['ratio_cpu']:6.0f}x (CPU){star}")
    else:
        print(f"  octave / fxsmc one run: {octave}")
    if speed:
        print("  the speed goals (whole commands, 2 threads):")
        for key in ["paper_ic_widest", "paper_ic_avx2"]:
            e = speed[key]
            fl = (f", floor instrument {statistics.mean(e['floor_runs_per_s']):.0f} runs/s -> "
                  f"{e['ratio_to_floor']:.2f} of it (goal >= 0.9: {'met' if e['met'] else 'missed'})"
                  if "ratio_to_floor" in e else " (no --floor-bin: no floor ratio)")
            print(f"    sweep {key:16s}: {e['runs_per_s']:7.0f} runs/s{fl}")
        sp = speed["paper_ic_sampled"]
        if sp.get("available", True):
            print(f"    sampled sweep     : {sp['simd']['runs_per_s']:7.0f} runs/s simd, "
                  f"{sp['scalar']['runs_per_s']:.0f} scalar (goal >= 1000: {'met' if sp['met'] else 'missed'})")
        else:
            print(f"    sampled sweep     : {sp['why']}")
        if "tune" in speed:
            tu = speed["tune"]
            print(f"    tune              : {tu['wall_s']:7.1f} s (goal <= 10 s: {'met' if tu['met'] else 'missed'})")
        py = summary["python-fast"]["median_cpu_s"]
        r = summary["python-fast"]["ratio_cpu"]
        print(f"    one run, scalar   : {r:7.1f}x the fastest Python loop")
        if "one_run_simd" in speed:
            rs = py / speed["one_run_simd"]["cpu_s"]
            print(f"    one run, simd     : {rs:7.1f}x the fastest Python loop "
                  f"({speed['one_run_simd']['cpu_s'] * 1e3:.2f} ms CPU; goal >= 100: "
                  f"{'met' if rs >= 100 else 'missed'})")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
