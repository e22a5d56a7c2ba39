#include "reproduce.hpp"

#include <memory>

#include "commands.hpp"
#include "data_dir.hpp"
#include "interrupt.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "fxsmc/io/output.hpp"
#include "fxsmc/study/json.hpp"
#include "fxsmc/study/reproduce.hpp"
#include "fxsmc/study/run.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace fxsmc::cli {

std::string find_paper_configs(const std::string& hint) {
  // --configs; else a checkout's configs/paper in the current folder (as fxsmc.reproduce in
  // Python: a user's edited copy is what they mean to run, and the echo stays relative); else the
  // copy installed beside the executable (data_dir.hpp).
  if (!hint.empty()) return hint;
  if (std::filesystem::exists("configs/paper/ffsmc.toml")) return "configs/paper";
  return data_file("configs/paper");
}

std::string format_bounds(const RunConfig& cfg, const Bounds& b) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "Settling-time bounds for {} ({})\n", to_string(cfg.controller.method),
                 cfg.source);
  if (!b.applicable) {
    fmt::format_to(
        out,
        "  finite-time method (eq. 25-28): Lemma 3 / eq. (7) do not apply; the settling\n"
        "  time depends on the initial conditions, so no fixed-time bound exists.\n");
    return s;
  }
  fmt::format_to(out, "  Theorem 3, phase 1 (Lemma 3, eq. 22): V' <= -rho1 V^rho2 - rho3 V^rho4\n");
  fmt::format_to(out, "    omega1 = min(r1, c2, c3, iota1) = {:g}  (set by {})\n", b.omega1,
                 b.omega1_from);
  fmt::format_to(out, "    omega2 = min(r2, c4, c5, iota2) = {:g}  (set by {})\n", b.omega2,
                 b.omega2_from);
  fmt::format_to(out,
                 "    rho1 = {:g}, rho2 = {:g}, rho3 = 4^(1-beta2) omega2 = {:g}, rho4 = {:g}\n",
                 b.rho1, b.rho2, b.rho3, b.rho4);
  fmt::format_to(out, "    T1 (paper, Lemma 3)      = {:14.6g} s\n", b.T1);
  fmt::format_to(out, "    T1 (exact sup, closed form) = {:11.6g} s\n", b.T1_exact);
  fmt::format_to(out, "  Phase 2 (eq. 23-24, Lemma 4 / eq. 7): per surface j\n");
  static constexpr std::array<const char*, 4> kNames = {"j=1 e1 (after s1=0)", "j=2 s1",
                                                        "j=3 xtilde1", "j=4 Z"};
  fmt::format_to(out, "    {:<22}{:>16}{:>16}{:>16}\n", "", "eq.(7) printed", "eq.(7) fixed",
                 "exact sup");
  for (int j = 0; j < 4; ++j) {
    fmt::format_to(out, "    {:<22}{:>16.6g}{:>16.6g}{:>16.6g}\n", kNames[j], b.T2_terms[j],
                   b.T2_terms_corrected[j], b.T2_terms_exact[j]);
  }
  fmt::format_to(out, "    T2 (paper, sum over j)   = {:14.6g} s\n", b.T2);
  fmt::format_to(out, "    T2 (exact, max(s1+e1, xtilde1, Z)) = {:g} s\n", b.T2_exact_cascade);
  fmt::format_to(out, "  T = T1 + T2 (paper)        = {:14.6g} s\n", b.T);
  fmt::format_to(out, "  T (exact parts)            = {:14.6g} s\n", b.T_exact);
  fmt::format_to(
      out, "  Dominant factor: T1 is set by omega1 = {} = {:g}; see docs/interpretation.md#12.\n",
      b.omega1_from, b.omega1);
  // ---- Which factor dominates each bound ----
  const Gains& g = cfg.controller.gains;
  const double t1a = 1.0 / (b.rho1 * (1.0 - b.rho2)), t1b = 1.0 / (b.rho3 * (b.rho4 - 1.0));
  fmt::format_to(out, "  What dominates each bound:\n");
  fmt::format_to(out,
                 "    T1 = 1/(rho1 (1-rho2)) + 1/(rho3 (rho4-1)) = {:.6g} + {:.6g} s: the {} term "
                 "({:.0f}%);\n",
                 t1a, t1b, t1a >= t1b ? "rho1" : "rho3", 100.0 * std::max(t1a, t1b) / (t1a + t1b));
  fmt::format_to(
      out,
      "      rho1 = omega1 = min(r1 = {:g}, c2 = {:g}, c3 = {:g}, iota1 = {:g}) = {} and\n"
      "      rho3 = 4^(1-beta2) omega2 = {:.4g} x min(r2 = {:g}, c4 = {:g}, c5 = {:g}, iota2 = "
      "{:g}) ({}):\n"
      "      the smallest gain inside omega1, omega2 (eq. 21) alone sets T1, scaled by\n"
      "      1/(1-rho2) = {:.3g} (beta1) and 1/(rho4-1) = {:.3g} (beta2).\n",
      g.r[0], g.c[1], g.c[2], g.iota[0], b.omega1_from, std::pow(4.0, 1.0 - g.beta2), g.r[1],
      g.c[3], g.c[4], g.iota[1], b.omega2_from, 1.0 / (1.0 - b.rho2), 1.0 / (b.rho4 - 1.0));
  for (int j = 0; j < 4; ++j) {
    const OddRatio pq = pq_ratio(g, j), mn = mn_ratio(g, j);
    const double pa = (1.0 / g.a[j]) * mn.num / static_cast<double>(mn.num - mn.den);
    const double pb = (1.0 / g.b[j]) * pq.den / static_cast<double>(pq.den - pq.num);
    const double fexp = std::max(mn.num / static_cast<double>(mn.num - mn.den),
                                 pq.den / static_cast<double>(pq.den - pq.num));
    const double fgain = std::max(1.0 / g.a[j], 1.0 / g.b[j]);
    fmt::format_to(out,
                   "    T2 term j={} (eq. 7 printed) = (1/a{}) m/(m-n) + (1/b{}) q/(q-p) = {:.4g} "
                   "+ {:.4g}: exponent factors"
                   " m/(m-n) = {}/{}, q/(q-p) = {}/{} vs gain factors 1/a = {:.3g}, 1/b = {:.3g}: "
                   "the {} dominate\n",
                   j + 1, j + 1, j + 1, pa, pb, mn.num, mn.num - mn.den, pq.den, pq.den - pq.num,
                   1.0 / g.a[j], 1.0 / g.b[j],
                   fexp >= fgain ? "exponents (p/q, m/n near 1)" : "gains a, b");
  }
  fmt::format_to(out, "    T = T1 + T2: T1 is {:.4g}% of T.\n", 100.0 * b.T1 / b.T);
  // ---- eq. (7) against a direct integration of eq. (6) ----
  fmt::format_to(out,
                 "  eq. (7) against a direct integration of eq. (6) (settling time from y(0) -> "
                 "inf, quadrature):\n");
  fmt::format_to(out, "    {:<22}{:>16}{:>16}{:>18}  {}\n", "", "eq.(7) printed", "integral (6)",
                 "printed/integral", "verdict");
  for (int j = 0; j < 4; ++j) {
    const OddRatio pq = pq_ratio(g, j), mn = mn_ratio(g, j);
    const double quad = settling_time_quadrature(g.a[j], pq.value(), g.b[j], mn.value(), HUGE_VAL);
    const double r = b.T2_terms[j] / quad;
    const char* verdict = std::abs(r - 1.0) <= 1e-3 ? "agrees"
                          : r > 1.0
                              ? "disagrees: eq. (7) over-estimates (an upper bound, not the sup)"
                              : "DISAGREES: eq. (7) is below the integral, so it is not a bound";
    fmt::format_to(out, "    {:<22}{:>16.6g}{:>16.6g}{:>18.4g}  {}\n", kNames[j], b.T2_terms[j],
                   quad, r, verdict);
  }
  fmt::format_to(out,
                 "    eq. (7) pairs 1/alpha with m/(m-n), the exponent of the beta term; "
                 "integrating (6) gives\n"
                 "    the Lemma-3 form 1/(alpha (1-p/q)) + 1/(beta (m/n-1)) (column \"eq.(7) "
                 "fixed\") as the bound,\n"
                 "    and the closed form (\"exact sup\") as the least upper bound.\n");
  const double t1q = settling_time_quadrature(b.rho1, b.rho2, b.rho3, b.rho4, HUGE_VAL);
  fmt::format_to(out,
                 "    T1: Lemma 3 = {:.6g} s, integral of V' = -rho1 V^rho2 - rho3 V^rho4 from "
                 "V(0) -> inf = {:.6g} s\n",
                 b.T1, t1q);
  return s;
}

int cmd_reproduce(const ReproduceOptions& o) {
  ReproduceSettings rs;
  rs.config_dir = find_paper_configs(o.config_dir);
  rs.t_final = o.t_final;
  rs.at = o.extra_tf;
  rs.sets = o.sets;
  std::array<RunConfig, 3> cfgs = reproduce_configs(rs);
  if (o.mat) {
    for (RunConfig& c : cfgs) c.output.mat = true;
  }
  prepare_output_dir(o.out, o.force);  // io/output.hpp: refuse foreign folders, mark ours
  const ReproduceRuns runs = run_reproduce(cfgs, &cli_stop());
  if (runs.interrupted) throw Interrupted(cli_stop().signal());
  const std::array<RunOutput, 3>& res = runs.runs;

  // Compose everything, then write (nothing half-written if composing fails).
  const nlohmann::json table2 = table2_json(rs, cfgs, res);
  // All seven files committed together (previous complete set or the new one, never a mix).
  FileSet files;
  for (std::size_t i = 0; i < 3; ++i)
    stage_run(files, o.out + "/" + kPaperMethods[i], cfgs[i], res[i]);
  files.add(o.out + "/table2.json", table2.dump(2) + "\n");
  files.commit(&cli_stop());
  fmt::print("{}", reproduce_text(rs, cfgs, res));
  int rc = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!res[i].sim.status.ok()) {
      fmt::print(stderr, "fxsmc: {}: {}\n", kPaperMethods[i], res[i].sim.status.describe());
      rc = 3;
    }
  }
  fmt::print(
      "Wrote {}/table2.json and {}/{{ffsmc,ftsmc,ofsmc}}/ (timeseries.csv, metrics.json{})\n",
      o.out, o.out, o.mat ? ", timeseries.mat" : "");

  // ---- Figures (matplotlib) and report.md; a missing matplotlib leaves the data and says how ----
  if (o.figures) {
    PlotOptions po;
    po.dirs = {o.out};
    const PlotResult pr = run_plot(po);
    if (pr.rc != kExitOk) {
      fmt::print(
          stderr, "fxsmc: figures not drawn: {}\n",
          pr.message.empty() ? "the plot script rejected its input (see above)" : pr.message);
      fmt::print(
          stderr,
          "fxsmc: the data and report.md are complete without them (exit status unchanged)\n");
    }
  }
  fmt::print("Wrote {}\n", write_report(o.out));
  return rc;
}

Command add_reproduce(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* sub =
      app.add_subcommand("reproduce", "Re-run the paper's Section 5 (FFSMC, FTSMC, OFSMC)");
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--tf", o->t_final, "Final time t_f in s (the paper does not state it)");
  sub->add_option("--at", o->extra_tf, "Also report Table 2 at these t_f (s), e.g. --at 1 2 5");
  sub->add_option("--configs", o->config_dir,
                  "Folder with ffsmc.toml, ftsmc.toml, ofsmc.toml (default: ./configs/paper if it "
                  "exists, else the paper's, installed with fxsmc in share/fxsmc/configs/paper)");
  sub->add_option("--set", o->sets, "Override a key in all three configurations");
  sub->add_flag("!--no-mat", o->mat, "Do not write */timeseries.mat");
  sub->add_flag("!--no-figures", o->figures, "Do not draw figures/ (report.md is still written)");
  sub->add_flag("--force", o->force,
                "Replace the files of a non-empty output folder (an earlier output included)");
  return {sub, [o] { return cmd_reproduce(*o); }};
}

}  // namespace fxsmc::cli
