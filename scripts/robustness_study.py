#!/usr/bin/python3
"""Robustness study of issue 8 (docs/robustness.md): the three methods under each derivative
source at measurement-noise levels, versus the sample time (sampled mode) and under actuator
saturation. Drives build/bin/fxsmc simulate with --set overrides and reads metrics.json.

  /usr/bin/python3 scripts/robustness_study.py [--fx build/bin/fxsmc] [--quick]

Writes docs/robustness_data.json, the tables between the TABLES markers of docs/robustness.md and
docs/figures/robustness.png. Every number in those tables comes from this script.

Issue 16 (docs/discretisation.md): the "discretisation" part runs every method x derivative source
(with "known-input") x simulation.switching (explicit, implicit) over sample times 0.1-10 ms and
noise 0-1e-3 rad in sampled mode, with the continuous noise-free backward-difference run as the
yardstick, and reports the issue's goals; `--only-discretisation` re-runs that part alone and keeps
the other tables from docs/robustness_data.json.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ["ffsmc", "ftsmc", "ofsmc"]
SOURCES = ["backward-difference", "observer", "levant"]
NOISE = [0.0, 1e-6, 1e-5, 1e-4, 1e-3]
SAMPLE_TIMES = [1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2]
UMAX = [0.0, 20.0, 10.0, 5.0]
# Issue 16: sampled mode, explicit vs implicit switching, with the known-input source.
DISC_SOURCES = ["backward-difference", "observer", "levant", "known-input"]
DISC_TS = [1e-4, 1e-3, 5e-3, 1e-2]
DISC_NOISE = [0.0, 1e-4, 1e-3]
SWITCHING = ["explicit", "implicit"]
SEED = 1
SENSORS = [("encoder 4096 counts/rev", ["measurement.counts_per_rev=4096"]),
           ("encoder 65536 counts/rev", ["measurement.counts_per_rev=65536"]),
           ("1-sample delay", ["measurement.delay_samples=1"])]
LEVANT_L = 1e4     # levant.lipschitz (x1 differentiator)
LEVANT_LQ = 100.0  # levant.lipschitz_q (q' differentiator)


def run(fx, method, sets, tmp, cfg=None):
    out = os.path.join(tmp, "run")
    cfg = cfg or os.path.join(ROOT, "configs", "paper", method + ".toml")
    args = [fx, "simulate", cfg, "--out", out, "--force", "--set", "output.decimation=1000",
            "--set", f"levant.lipschitz={LEVANT_L}", "--set", f"levant.lipschitz_q={LEVANT_LQ}"]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode not in (0, 3):
        sys.exit(f"fxsmc failed ({p.returncode}): {' '.join(args)}\n{p.stderr}")
    m = json.load(open(os.path.join(out, "metrics.json")))
    row = {"status": m["status"], "ISV_u": m["ISV_u"], "IAE_e1": m["IAE_e1"], "IAE_e2": m["IAE_e2"],
           "tv_u": m["chattering"]["u"]["tv_per_s"], "hf_u": m["chattering"]["u"]["hf_share"]}
    if m["status"] != "ok":
        row["diverged_at"] = m["diverged"]["t"]
    row["derivatives"] = m["run"]["simulation"]["derivatives"]
    row["switching"] = m["run"]["simulation"]["switching"]
    return row


def defaults_runs(fx, tmp, data):
    """Issue 16's first goal as a user meets it: a configuration that names only the method (every
    other key at fxsmc's default: the paper's plant, Table 1's gains) in sampled mode at each sample
    time and noise level. The derivative source and switching are whatever fxsmc picks (recorded)."""
    data["defaults"] = []
    for m in METHODS:
        cfg = os.path.join(tmp, f"only_{m}.toml")
        with open(cfg, "w") as f:
            f.write(f'method = "{m}"\n')
        for ts in DISC_TS:
            for std in DISC_NOISE:
                sets = ['simulation.controller_mode="sampled"', "simulation.step=0.0001",
                        f"simulation.sample_time={ts}", "metrics.steady_from=1.0001"] + noise_sets(std)
                r = run(fx, m, sets, tmp, cfg)
                data["defaults"].append({"method": m, "sample_time": ts, "noise_std": std, **r})
                print("defaults", m, ts, std, r, flush=True)


def saturation_runs(fx, m, tmp, data):
    """u_max x (paper's laws | anti-windup) for the reproduction reading and levant with noise."""
    for umax in UMAX:
        for aw in ((False, True) if umax > 0 else (False,)):
            for src, std in (("backward-difference", 0.0), ("levant", 1e-4)):
                sets = [f'simulation.derivatives="{src}"', f"actuator.u_max={umax}"]
                if aw:
                    sets.append("actuator.anti_windup=true")
                r = run(fx, m, sets + noise_sets(std), tmp)
                data["saturation"].append({"method": m, "source": src, "noise_std": std, "u_max": umax,
                                           "anti_windup": aw, **r})
                print("saturation", m, src, umax, aw, r, flush=True)


def discretisation_runs(fx, tmp, data, quick=False):
    """Issue 16: method x source x switching x sample time x noise (sampled), and the yardstick."""
    data["discretisation"] = []
    data["yardstick"] = []
    for m in METHODS:
        r = run(fx, m, ["metrics.steady_from=1.0001"], tmp)  # continuous, backward-difference, no noise
        data["yardstick"].append({"method": m, **r})
        print("yardstick", m, r, flush=True)
        for src in DISC_SOURCES:
            for sw in SWITCHING:
                for ts in (DISC_TS[1::2] if quick else DISC_TS):
                    for std in (DISC_NOISE[::2] if quick else DISC_NOISE):
                        sets = [f'simulation.derivatives="{src}"', 'simulation.controller_mode="sampled"',
                                "simulation.step=0.0001", f"simulation.sample_time={ts}",
                                f'simulation.switching="{sw}"', "metrics.steady_from=1.0001"] + noise_sets(std)
                        if src == "known-input":
                            sets.append(f"known_input.noise={std}")
                        r = run(fx, m, sets, tmp)
                        data["discretisation"].append({"method": m, "source": src, "switching": sw,
                                                       "sample_time": ts, "noise_std": std, **r})
                        print("discretisation", m, src, sw, ts, std, r, flush=True)


def noise_sets(std):
    return [] if std == 0 else ['measurement.noise="gaussian"', f"measurement.noise_std={std}",
                                f"measurement.seed={SEED}"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fx", default=os.path.join(ROOT, "build", "bin", "fxsmc"))
    ap.add_argument("--quick", action="store_true", help="fewer points (smoke test)")
    ap.add_argument("--only-saturation", action="store_true",
                    help="re-run the saturation table only; the other tables come from docs/robustness_data.json")
    ap.add_argument("--only-discretisation", action="store_true",
                    help="re-run the issue-16 part only; the other tables come from docs/robustness_data.json")
    ap.add_argument("--only-defaults", action="store_true",
                    help="re-run the default-settings runs only; the other tables come from docs/robustness_data.json")
    ap.add_argument("--from-json", action="store_true",
                    help="no runs: rebuild the tables and the figure from docs/robustness_data.json")
    a = ap.parse_args()
    docs = os.path.join(ROOT, "docs")
    if a.from_json:
        data = json.load(open(os.path.join(docs, "robustness_data.json")))
        write_tables(data, os.path.join(docs, "robustness.md"))
        plot(data, os.path.join(docs, "figures", "robustness.png"))
        return
    if a.only_defaults:
        data = json.load(open(os.path.join(docs, "robustness_data.json")))
        with tempfile.TemporaryDirectory() as tmp:
            defaults_runs(a.fx, tmp, data)
        json.dump(data, open(os.path.join(docs, "robustness_data.json"), "w"), indent=1)
        write_tables(data, os.path.join(docs, "robustness.md"))
        plot(data, os.path.join(docs, "figures", "robustness.png"))
        return
    if a.only_discretisation:
        data = json.load(open(os.path.join(docs, "robustness_data.json")))
        with tempfile.TemporaryDirectory() as tmp:
            discretisation_runs(a.fx, tmp, data, a.quick)
        json.dump(data, open(os.path.join(docs, "robustness_data.json"), "w"), indent=1)
        write_tables(data, os.path.join(docs, "robustness.md"))
        plot(data, os.path.join(docs, "figures", "robustness.png"))
        return
    if a.only_saturation:
        data = json.load(open(os.path.join(docs, "robustness_data.json")))
        data["saturation"] = []
        with tempfile.TemporaryDirectory() as tmp:
            for m in METHODS:
                saturation_runs(a.fx, m, tmp, data)
        json.dump(data, open(os.path.join(docs, "robustness_data.json"), "w"), indent=1)
        write_tables(data, os.path.join(docs, "robustness.md"))
        plot(data, os.path.join(docs, "figures", "robustness.png"))
        return
    noise = NOISE[::2] if a.quick else NOISE
    tss = SAMPLE_TIMES[::2] if a.quick else SAMPLE_TIMES
    data = {"settings": {"t_final": 10.0, "step": 1e-3, "seed": SEED, "levant_lipschitz": LEVANT_L, "levant_lipschitz_q": LEVANT_LQ,
                         "levant_order": 2, "noise": "gaussian std on x1 (rad)"},
            "noise": [], "sampling": [], "saturation": [], "sensor": []}
    with tempfile.TemporaryDirectory() as tmp:
        for m in METHODS:
            for src in SOURCES:
                for std in noise:
                    r = run(a.fx, m, [f'simulation.derivatives="{src}"'] + noise_sets(std), tmp)
                    data["noise"].append({"method": m, "source": src, "noise_std": std, **r})
                    print("noise", m, src, std, r, flush=True)
                for ts in tss:
                    r = run(a.fx, m, [f'simulation.derivatives="{src}"', 'simulation.controller_mode="sampled"',
                                      "simulation.step=0.0001", f"simulation.sample_time={ts}",
                                      'simulation.switching="explicit"',  # issue 8's table
                                      # 90000 = 2^4 3^2 5^4 samples in the chattering FFT (90001 is slow)
                                      "metrics.steady_from=1.0001"], tmp)
                    data["sampling"].append({"method": m, "source": src, "sample_time": ts, **r})
                    print("sampling", m, src, ts, r, flush=True)
                for name, sets in SENSORS:
                    r = run(a.fx, m, [f'simulation.derivatives="{src}"'] + sets, tmp)
                    data["sensor"].append({"method": m, "source": src, "sensor": name, **r})
                    print("sensor", m, src, name, r, flush=True)
            saturation_runs(a.fx, m, tmp, data)
        discretisation_runs(a.fx, tmp, data, a.quick)
        defaults_runs(a.fx, tmp, data)
    json.dump(data, open(os.path.join(docs, "robustness_data.json"), "w"), indent=1)
    write_tables(data, os.path.join(docs, "robustness.md"))
    plot(data, os.path.join(docs, "figures", "robustness.png"))


def fmt(r, key):
    if r["status"] != "ok":
        return f"div. {r['diverged_at']:.2f} s"
    return f"{r[key]:.4g}"


def write_tables(data, path):
    L = []
    L.append("Generated by `scripts/robustness_study.py` (t_f = 10 s, paper gains and plant; Gaussian noise "
             f"on x1, seed {SEED}; levant order 2, L = {LEVANT_L:g}, L_q = {LEVANT_LQ:g}). `div. T s`: the run diverged at T "
             "(the metrics are then partial and not shown).\n")
    L.append("### Measurement noise (continuous mode, h = 1 ms)\n")
    for key, name in (("ISV_u", "ISV_u"), ("IAE_e1", "IAE_e1"), ("tv_u", "chattering of u: total variation per s"),
                      ("hf_u", "chattering of u: share of power above 50 Hz")):
        L.append(f"**{name}**\n")
        stds = sorted({r["noise_std"] for r in data["noise"]})
        L.append("| method | source | " + " | ".join(f"{s:g}" for s in stds) + " |")
        L.append("|---|---|" + "---|" * len(stds))
        for m in METHODS:
            for src in SOURCES:
                rows = {r["noise_std"]: r for r in data["noise"] if r["method"] == m and r["source"] == src}
                L.append(f"| {m} | {src} | " + " | ".join(fmt(rows[s], key) for s in stds) + " |")
        L.append("")
    L.append("### Sample time (sampled mode, plant RK4 at 0.1 ms, u held, no noise, `switching = \"explicit\"`)\n")
    for key, name in (("ISV_u", "ISV_u"), ("IAE_e1", "IAE_e1"), ("tv_u", "chattering of u: total variation per s")):
        L.append(f"**{name}**\n")
        tss = sorted({r["sample_time"] for r in data["sampling"]})
        L.append("| method | source | " + " | ".join(f"{t * 1e3:g} ms" for t in tss) + " |")
        L.append("|---|---|" + "---|" * len(tss))
        for m in METHODS:
            for src in SOURCES:
                rows = {r["sample_time"]: r for r in data["sampling"] if r["method"] == m and r["source"] == src}
                L.append(f"| {m} | {src} | " + " | ".join(fmt(rows[t], key) for t in tss) + " |")
        L.append("")
    L.append("### Encoder quantisation and measurement delay (continuous mode, h = 1 ms, no noise)\n")
    L.append("| method | source | sensor | ISV_u | IAE_e1 | IAE_e2 | tv_u |")
    L.append("|---|---|---|---|---|---|---|")
    for r in data.get("sensor", []):
        L.append(f"| {r['method']} | {r['source']} | {r['sensor']} | {fmt(r, 'ISV_u')} | {fmt(r, 'IAE_e1')} | "
                 f"{fmt(r, 'IAE_e2')} | {fmt(r, 'tv_u')} |")
    L.append("")
    L.append("### Actuator saturation (continuous mode; u_max = 0: none)\n")
    L.append("`anti-windup`: `actuator.anti_windup = true` (observers fed sat(u), conditional u1 "
             "integration; not in the paper). \n")
    L.append("| method | source, noise | u_max | anti-windup | ISV_u | IAE_e1 | IAE_e2 | tv_u |")
    L.append("|---|---|---|---|---|---|---|---|")
    for r in data["saturation"]:
        aw = "yes" if r.get("anti_windup") else "no"
        L.append(f"| {r['method']} | {r['source']}, {r['noise_std']:g} | {r['u_max']:g} | {aw} | {fmt(r, 'ISV_u')} | "
                 f"{fmt(r, 'IAE_e1')} | {fmt(r, 'IAE_e2')} | {fmt(r, 'tv_u')} |")
    L.append("")
    if data.get("discretisation"):
        L += discretisation_tables(data)
    text = open(path).read()
    b, e = "<!-- BEGIN TABLES (scripts/robustness_study.py) -->", "<!-- END TABLES -->"
    i, j = text.index(b) + len(b), text.index(e)
    open(path, "w").write(text[:i] + "\n" + "\n".join(L) + "\n" + text[j:])


def discretisation_tables(data):
    """Issue 16: the explicit/implicit tables and the goals, read from the runs."""
    D = data["discretisation"]
    tss = sorted({r["sample_time"] for r in D})
    stds = sorted({r["noise_std"] for r in D})
    cols = [(t, n) for t in tss for n in stds]
    key = lambda r: (r["method"], r["source"], r["switching"], r["sample_time"], r["noise_std"])
    idx = {key(r): r for r in D}
    yard = {r["method"]: r for r in data["yardstick"]}
    L = ["### Discretisation: explicit vs implicit switching (issue 16; sampled mode, plant RK4 at 0.1 ms)\n",
         "`simulation.switching` and the `known-input` source: docs/discretisation.md. Columns: sample time / "
         "noise std (rad); `known_input.noise` = the noise std, `known_input.lipschitz` = 2. Yardstick: the "
         "continuous (h = 1 ms), noise-free backward-difference run of each method: "
         + ", ".join(f"{m} IAE_e1 {yard[m]['IAE_e1']:.4g}, TV {yard[m]['tv_u']:.4g} /s" for m in METHODS) + ".\n"]
    for k, name in (("ISV_u", "ISV_u"), ("IAE_e1", "IAE_e1"), ("tv_u", "chattering of u: total variation per s"),
                    ("hf_u", "chattering of u: share of power above 50 Hz")):
        L.append(f"**{name}**\n")
        L.append("| method | source | switching | " + " | ".join(f"{t * 1e3:g} ms / {n:g}" for t, n in cols) + " |")
        L.append("|---|---|---|" + "---|" * len(cols))
        for m in METHODS:
            for src in DISC_SOURCES:
                for sw in SWITCHING:
                    L.append(f"| {m} | {src} | {sw} | "
                             + " | ".join(fmt(idx[(m, src, sw, t, n)], k) for t, n in cols) + " |")
        L.append("")
    if data.get("defaults"):
        L.append("**Default sampled settings**: a configuration naming only the method, in sampled mode "
                 "(fxsmc's defaults for every other key; source and switching as fxsmc chose them). "
                 "IAE_e1, and u's TV per s in brackets.\n")
        L.append("| method | source, switching | " + " | ".join(f"{t * 1e3:g} ms / {n:g}" for t, n in cols) + " |")
        L.append("|---|---|" + "---|" * len(cols))
        didx = {(r["method"], r["sample_time"], r["noise_std"]): r for r in data["defaults"]}
        for m in METHODS:
            rows = [didx.get((m, t, n)) for t, n in cols]
            used = sorted({f'{r["derivatives"]}, {r["switching"]}' for r in rows if r})
            L.append(f"| {m} | {' / '.join(used)} | " + " | ".join(
                (fmt(r, "IAE_e1") + ("" if r["status"] != "ok" else f" ({r['tv_u']:.3g})")) if r else "-"
                for r in rows) + " |")
        L.append("")
    L.append("**The goals of issue 16, read from the runs above**\n")
    ok = lambda r: r["status"] == "ok"
    dflt = [r for r in data.get("defaults", []) if r["sample_time"] <= 1e-2 and r["noise_std"] <= 1e-4]
    used = sorted({f'{r["derivatives"]}, {r["switching"]}' for r in dflt})
    div = [f'{r["method"]} {r["sample_time"] * 1e3:g} ms / {r["noise_std"]:g}' for r in dflt if not ok(r)]
    L.append("- No diverging run with the default sampled settings (a configuration naming only the method, "
             f"sampled: fxsmc chose {' / '.join(used) or '?'}) up to 10 ms and 1e-4 rad, {len(dflt)} runs: "
             + ("**missed**, diverged: " + "; ".join(div) if div else "met") + ".")
    bdiv = [f"{m} {t * 1e3:g} ms / {n:g}" for (m, src, sw, t, n), r in idx.items()
            if src == "backward-difference" and sw == "implicit" and t <= 1e-2 and n <= 1e-4 and not ok(r)]
    L.append("- The same with backward-difference (the default before issue 16's study; the paper's "
             "configurations still name it), implicit: " + ("diverged: " + "; ".join(bdiv) if bdiv else "none diverged") + ".")
    best = {}
    for (m, src, sw, t, n), r in idx.items():
        if src == "known-input" and ok(r) and t <= 1e-2 and n <= 1e-4:
            best.setdefault(m, []).append(r)
    kdiv = [f"{m} {sw} {t * 1e3:g} ms / {n:g}" for (m, src, sw, t, n), r in idx.items()
            if src == "known-input" and t <= 1e-2 and n <= 1e-4 and not ok(r)]
    L.append("- No diverging run with `known-input` up to 10 ms and 1e-4 rad (either switching): "
             + ("**missed**: " + "; ".join(kdiv) if kdiv else "met") + ".")
    for m in ("ffsmc", "ftsmc"):
        y = yard[m]
        parts = []
        for src in DISC_SOURCES:
            for sw in SWITCHING:
                r = idx.get((m, src, sw, 5e-3, 1e-4))
                if r is None:
                    continue
                if not ok(r):
                    parts.append(f"{src} {sw}: diverged")
                    continue
                ri, rt = r["IAE_e1"] / y["IAE_e1"], r["tv_u"] / y["tv_u"]
                verdict = "met" if ri <= 1.2 and rt <= 10 else "missed"
                parts.append(f"{src} {sw}: IAE_e1 {ri:.2f}x, TV {rt:.3g}x ({verdict})")
        L.append(f"- {m} at 5 ms / 1e-4 rad, IAE_e1 within 1.2x and TV within 10x of the yardstick: "
                 + "; ".join(parts) + ".")
    parts = []
    for src in DISC_SOURCES:
        e, i = idx.get(("ofsmc", src, "explicit", 1e-3, 0.0)), idx.get(("ofsmc", src, "implicit", 1e-3, 0.0))
        if e is None or i is None:
            continue
        if not (ok(e) and ok(i)):
            parts.append(f"{src}: diverged")
            continue
        rt, ri = e["tv_u"] / i["tv_u"], i["IAE_e1"] / e["IAE_e1"]
        verdict = "met" if rt >= 100 and ri <= 1.5 else "missed"
        parts.append(f"{src}: TV {rt:.3g}x lower, IAE_e1 {ri:.3f}x ({verdict})")
    L.append("- OFSMC implicit vs explicit at 1 ms (no noise), TV at least 100x lower and IAE_e1 within 1.5x: "
             + "; ".join(parts) + ".")
    parts = []
    for src in ("observer", "known-input"):
        for n in stds:
            f_ = idx.get(("ffsmc", src, "explicit", 1e-3, n))
            o_ = idx.get(("ofsmc", src, "implicit", 1e-3, n))
            if f_ and o_ and ok(f_) and ok(o_):
                parts.append(f"{src}, noise {n:g}: OFSMC implicit {o_['tv_u']:.4g} /s vs FFSMC {f_['tv_u']:.4g} /s")
    L.append("- The reviewer's comparison (u's TV at 1 ms, FFSMC explicit vs OFSMC implicit): " + "; ".join(parts)
             + ". Without noise the gap closes (the sampled sign()'s chattering was numerical); with noise FFSMC "
             "keeps its advantage.")
    L.append("- The disturbance check (IAE_e1 at least 10 % higher with d-hat forced to 0) is not run: there is no "
             "key that forces d-hat to 0 (docs/discretisation.md, section 7).")
    L.append("")
    return L


def plot(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.4))
    sty = {"backward-difference": "o-", "observer": "s--", "levant": "^-"}
    for src in SOURCES:
        rows = [r for r in data["noise"] if r["method"] == "ffsmc" and r["source"] == src and r["status"] == "ok"]
        x = [max(r["noise_std"], 1e-7) for r in rows]
        ax[0].loglog(x, [r["ISV_u"] for r in rows], sty[src], label=src)
        ax[1].loglog(x, [r["tv_u"] for r in rows], sty[src], label=src)
        rows = [r for r in data["sampling"] if r["method"] == "ffsmc" and r["source"] == src and r["status"] == "ok"]
        ax[2].loglog([r["sample_time"] * 1e3 for r in rows], [r["ISV_u"] for r in rows], sty[src], label=src)
    ax[0].set(xlabel="noise std on x1 (rad; 1e-7 = none)", ylabel="ISV_u", title="FFSMC: ISV_u vs noise")
    ax[1].set(xlabel="noise std on x1 (rad; 1e-7 = none)", ylabel="TV(u) per s", title="FFSMC: chattering vs noise")
    ax[2].set(xlabel="sample time (ms)", ylabel="ISV_u", title="FFSMC: ISV_u vs Ts (sampled; levant diverges >= 5 ms)")
    for a_ in ax:
        a_.grid(True, which="both", alpha=0.3)
        a_.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=70)


if __name__ == "__main__":
    main()
