#include "fxsmc/study/reproduce.hpp"

#include <fmt/format.h>

#include <iterator>
#include <optional>

#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/paper.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/json.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {

std::string paper_config_path(const ReproduceSettings& s, std::size_t i) {
  return fmt::format("{}/{}.toml", s.config_dir, kPaperMethods.at(i));
}

std::vector<std::string> reproduce_overrides(const ReproduceSettings& s) {
  std::vector<std::string> o = s.sets;
  o.push_back(fmt::format("simulation.t_final={}", s.t_final));
  return o;
}

std::array<RunConfig, 3> reproduce_configs(const ReproduceSettings& s) {
  const std::vector<std::string> o = reproduce_overrides(s);
  std::array<RunConfig, 3> cfgs;
  for (std::size_t i = 0; i < cfgs.size(); ++i) cfgs[i] = load_config(paper_config_path(s, i), o);
  return cfgs;
}

ReproduceRuns run_reproduce(const std::array<RunConfig, 3>& cfgs, const StopSource* stop) {
  ReproduceRuns r;
  for (std::size_t i = 0; i < cfgs.size(); ++i) {
    r.runs[i] = run(cfgs[i], stop);
    if (r.runs[i].sim.status.interrupted()) {
      r.interrupted = true;
      break;
    }
  }
  return r;
}

nlohmann::json table2_json(const ReproduceSettings& s, const std::array<RunConfig, 3>& cfgs,
                           const std::array<RunOutput, 3>& runs) {
  nlohmann::json table2;
  for (std::size_t i = 0; i < 3; ++i) table2[kPaperMethods[i]] = metrics_json(runs[i].metrics);
  table2["t_final"] = s.t_final;
  table2["derivatives"] = std::string(to_string(cfgs[0].controller.derivatives));
  nlohmann::json by_tf = nlohmann::json::object();
  for (double tf : s.at) {
    if (tf <= 0.0 || tf > s.t_final) continue;
    nlohmann::json row;
    for (std::size_t i = 0; i < 3; ++i) {
      row[kPaperMethods[i]] = metrics_json(metrics_up_to(runs[i].sim, tf, cfgs[i].metrics));
    }
    by_tf[fmt::format("{:g}", tf)] = row;
  }
  table2["by_t_final"] = by_tf;
  nlohmann::json paper_j;  // the paper's printed numbers, labelled as the paper's
  for (const auto& c : paper::kTable2) {
    nlohmann::json col;
    for (const paper::Table2Row& r : paper::kTable2Rows) col[std::string(r.key)] = c.*r.value;
    paper_j[std::string(c.method)] = col;
  }
  table2["paper_as_printed"] = paper_j;
  return table2;
}

std::string reproduce_text(const ReproduceSettings& s, const std::array<RunConfig, 3>& cfgs,
                           const std::array<RunOutput, 3>& runs) {
  std::string txt;
  auto out = std::back_inserter(txt);
  const auto opt_s = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.3f}", *v) : std::string("never");
  };
  // ---- Table 2 (eq. 29-30) ----
  fmt::format_to(out, "Table 2 at t_f = {:g} s, h = {:g} s, {} integrator, derivatives = {}\n",
                 s.t_final, cfgs[0].sim.step, to_string(cfgs[0].sim.integrator),
                 to_string(cfgs[0].controller.derivatives));
  fmt::format_to(out,
                 "  (paper = the value printed in the paper's Table 2; ratio = ours / paper)\n");
  fmt::format_to(out, "{:<14}", "index");
  for (const char* m : kPaperMethods)
    fmt::format_to(out, "| {:>11} {:>11} {:>8} ", fmt::format("{} ours", m), "paper", "ratio");
  fmt::format_to(out, "\n");
  for (const MetricDef* d : table2_metrics()) {
    fmt::format_to(out, "{:<14}", d->name);
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = d->get(runs[i].metrics).value_or(0.0);
      const double b =
          paper::kTable2[i].*paper::kTable2Rows.at(static_cast<std::size_t>(d->table2_row)).value;
      fmt::format_to(out, "| {:>11.5g} {:>11.5g} {:>8} ", a, b, fmt::format("{:.3g}", a / b));
    }
    fmt::format_to(out, "\n");
  }
  fmt::format_to(
      out,
      "  ISV_u: the paper's row is labelled \"ISV_u x 10^6\"; its printed number is shown as "
      "is.\n");
  fmt::format_to(out, "  ISV_u ratio OFSMC / FFSMC: ours {:.4g}, paper {:.4g}\n\n",
                 runs[2].metrics.ISV_u / runs[0].metrics.ISV_u,
                 paper::kTable2[2].ISV_u_printed / paper::kTable2[0].ISV_u_printed);

  // ---- Convergence times (section-5 bullets) ----
  fmt::format_to(out,
                 "Convergence times (s): first time after which |error| <= {:g} for good; paper = "
                 "Section 5 bullets\n",
                 cfgs[0].metrics.convergence_tol);
  fmt::format_to(out, "{:<14}", "signal");
  for (const char* m : kPaperMethods)
    fmt::format_to(out, "| {:>11} {:>8} ", fmt::format("{} ours", m), "paper");
  fmt::format_to(out, "\n");
  for (const MetricDef* d : section5_metrics()) {
    fmt::format_to(out, "{:<14}", d->text);
    for (std::size_t i = 0; i < 3; ++i) {
      const double p = paper::kConvergence[i].*
                       paper::kConvergenceBullets.at(static_cast<std::size_t>(d->section5_bullet));
      fmt::format_to(out, "| {:>11} {:>8.2f} ", opt_s(d->get(runs[i].metrics)), p);
    }
    fmt::format_to(out, "\n");
  }
  fmt::format_to(out,
                 "  \"never\": still outside the tolerance at t_f (see docs/reproduction.md).\n\n");

  // ---- Chattering ----
  fmt::format_to(
      out, "Chattering (t >= {:g} s): total variation per second / share of power above {:g} Hz\n",
      cfgs[0].metrics.steady_from, cfgs[0].metrics.hf_cutoff_hz);
  for (std::size_t i = 0; i < 3; ++i) {
    const Metrics& m = runs[i].metrics;
    fmt::format_to(out, "  {}: u {:.4g} /s, {:.3g}   dhat {:.4g} /s, {:.3g}\n", kPaperMethods[i],
                   m.chatter_u.tv_per_s, m.chatter_u.hf_share, m.chatter_dhat.tv_per_s,
                   m.chatter_dhat.hf_share);
  }
  fmt::format_to(out, "\nBounds (paper's formulas / exact): ");
  for (std::size_t i = 0; i < 3; ++i) {
    const Bounds& b = runs[i].bounds;
    if (b.applicable) {
      fmt::format_to(out, "{}: T = {:.6g} s / {:.6g} s; ", kPaperMethods[i], b.T, b.T_exact);
    } else {
      fmt::format_to(out, "{}: none (finite-time); ", kPaperMethods[i]);
    }
  }
  fmt::format_to(out, "\n");
  return txt;
}

std::string table2_json_text(const ReproduceSettings& s, const std::array<RunConfig, 3>& cfgs,
                             const std::array<RunOutput, 3>& runs) {
  return table2_json(s, cfgs, runs).dump(2);
}

}  // namespace fxsmc
