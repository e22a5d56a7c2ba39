// `fxsmc report DIR [--update FILE]`: report.md from a reproduce output folder, or the generated
// blocks of a hand-written document (docs/reproduction.md) rewritten in place.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/paper.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "report.hpp"

namespace fxsmc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<const char*, 3> kMethods = {"ffsmc", "ftsmc", "ofsmc"};
constexpr std::array<const char*, 3> kUpper = {"FFSMC", "FTSMC", "OFSMC"};

json load_json(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw ReportInputError(
        fmt::format("cannot read {} (is it a `fxsmc reproduce` output folder?)", path));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw ReportInputError(fmt::format("{} is not valid JSON: {}", path, e.what()));
  }
}

/// The value at a '/'-separated path, with a clear error when missing.
const json& at(const json& j, const std::string& path, const std::string& file) {
  const json* p = &j;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::string key =
        path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (!p->is_object() || !p->contains(key))
      throw ReportInputError(fmt::format("{} has no \"{}\"", file, path));
    p = &(*p)[key];
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return *p;
}

double num(const json& j, const std::string& path, const std::string& file) {
  const json& v = at(j, path, file);
  if (!v.is_number()) throw ReportInputError(fmt::format("{}: \"{}\" is not a number", file, path));
  return v.get<double>();
}

std::optional<double> opt_num(const json& j, const std::string& path, const std::string& file) {
  const json& v = at(j, path, file);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number())
    throw ReportInputError(fmt::format("{}: \"{}\" is not a number or null", file, path));
  return v.get<double>();
}

std::string str(const json& j, const std::string& path, const std::string& file) {
  const json& v = at(j, path, file);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

/// Display rounding used everywhere in the report: 5 significant digits.
std::string g5(double v) { return fmt::format("{:.5g}", v); }
std::string g5(const std::optional<double>& v) { return v ? g5(*v) : "never"; }

struct Input {  // NOLINT(bugprone-exception-escape): a false positive on the defaulted members
                // (json)
  std::string dir;
  std::string table2_file;
  json table2;
  std::array<std::string, 3> files;
  std::array<json, 3> m;  ///< per-method metrics.json
};

Input load_input(const std::string& dir) {
  Input in;
  in.dir = dir;
  in.table2_file = dir + "/table2.json";
  in.table2 = load_json(in.table2_file);
  for (std::size_t i = 0; i < 3; ++i) {
    in.files[i] = fmt::format("{}/{}/metrics.json", dir, kMethods[i]);
    in.m[i] = load_json(in.files[i]);
  }
  return in;
}

std::string verdict_rule() {
  return fmt::format(
      "verdict: *agrees* when |ours − paper| <= {:g} % of the paper's number, else *differs*, with "
      "the known reason and the numbers of this run it rests on (apps/cmd_report.cpp "
      "known_differences() states each rule; docs/reproduction.md explains each).",
      100 * kAgreeTolerance);
}

bool agrees(const std::optional<double>& ours, double paper) {
  return ours && std::abs(*ours - paper) <= kAgreeTolerance * std::abs(paper);
}

bool applies(const KnownDifference& k, const std::string& metric, std::size_t method) {
  if (metric != k.metric) return false;
  const std::string methods = k.methods;
  return methods == "*" ||
         ("," + methods + ",").find(std::string(",") + kMethods[method] + ",") != std::string::npos;
}

/// Means over the second half (t >= (t0 + t_f) / 2) of x̃2, d and d̂ in `file` (a
/// timeseries.csv whose last row is at t_f); empty when the file does not exist.
std::optional<ReportNumbers::Means> second_half_means(const std::string& file, double t_f) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const auto col = [&](const char* name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it == cols.end()) throw ReportInputError(fmt::format("{} has no column {}", file, name));
    return static_cast<std::size_t>(it - cols.begin());
  };
  const std::size_t ct = col("t"), cx = col("xtilde2"), cd = col("d"), cdh = col("dhat");
  ReportNumbers::Means sum;
  long n = 0;
  std::optional<double> t0;
  std::vector<double> v(cols.size());
  while (std::getline(in, line)) {
    std::size_t k = 0;
    const char* p = line.c_str();
    while (k < v.size() && *p != '\0') {
      char* end = nullptr;
      v[k++] = std::strtod(p, &end);
      p = *end == ',' ? end + 1 : end;
    }
    if (k < v.size()) continue;  // a short row
    if (!t0) t0 = v[ct];
    if (v[ct] < 0.5 * (*t0 + t_f)) continue;
    sum.xtilde2 += v[cx];
    sum.d += v[cd];
    sum.dhat += v[cdh];
    ++n;
  }
  if (n == 0) throw ReportInputError(fmt::format("{} has no sample in its second half", file));
  const auto dn = static_cast<double>(n);
  return ReportNumbers::Means{sum.xtilde2 / dn, sum.d / dn, sum.dhat / dn};
}

ReportNumbers numbers_of(const Input& in) {
  ReportNumbers n;
  const std::string& f = in.table2_file;
  n.t_final = num(in.table2, "t_final", f);
  for (const MetricDef* ix : table2_metrics()) {
    auto& ours = n.ours[std::string(ix->name)];
    auto& pap = n.paper[std::string(ix->name)];
    for (std::size_t i = 0; i < 3; ++i) {
      ours[i] = num(in.table2, fmt::format("{}/{}", kMethods[i], ix->json), f);
      pap[i] =
          paper::kTable2[i].*paper::kTable2Rows.at(static_cast<std::size_t>(ix->table2_row)).value;
    }
  }
  for (const MetricDef* r : section5_metrics()) {
    const auto bullet = paper::kConvergenceBullets.at(static_cast<std::size_t>(r->section5_bullet));
    auto& ours = n.ours[std::string(r->name)];
    auto& pap = n.paper[std::string(r->name)];
    for (std::size_t i = 0; i < 3; ++i) {
      ours[i] = opt_num(in.m[i], std::string(r->json), in.files[i]);
      pap[i] = paper::kConvergence[i].*bullet;
    }
  }
  const json& by = at(in.table2, "by_t_final", f);
  if (by.is_object()) {
    for (const auto& [tf, rowj] : by.items()) {
      auto& row = n.by_t_final[std::stod(tf)];
      for (const MetricDef* ix : table2_metrics()) {
        for (std::size_t i = 0; i < 3; ++i) {
          row[std::string(ix->name)][i] = num(rowj, fmt::format("{}/{}", kMethods[i], ix->json),
                                              fmt::format("{} by_t_final/{}", f, tf));
        }
      }
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    n.second_half[i] = second_half_means(fmt::format("{}/{}/timeseries.csv", in.dir, kMethods[i]),
                                         num(in.m[i], "t_final", in.files[i]));
    n.dhat_hf_share[i] = num(in.m[i], std::string(find_metric("hf_dhat")->json), in.files[i]);
  }
  n.hf_cutoff_hz = num(in.m[0], "run/hf_cutoff_hz", in.files[0]);
  return n;
}

// ---- blocks ----

std::string settings_block(const Input& in) {
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(o, "| setting | {} | {} | {} |\n|---|---|---|---|\n", kUpper[0], kUpper[1],
                 kUpper[2]);
  const auto row = [&](const char* name, auto get) {
    fmt::format_to(o, "| {} |", name);
    for (std::size_t i = 0; i < 3; ++i) fmt::format_to(o, " {} |", get(in.m[i], in.files[i]));
    fmt::format_to(o, "\n");
  };
  row("derivative reading (`simulation.derivatives`)",
      [](const json& j, const std::string& f) { return "`" + str(j, "run/derivatives", f) + "`"; });
  row("integrator",
      [](const json& j, const std::string& f) { return str(j, "run/integrator", f); });
  row("step h [s]", [](const json& j, const std::string& f) { return g5(num(j, "run/step", f)); });
  row("t_f [s]", [](const json& j, const std::string& f) { return g5(num(j, "run/t_final", f)); });
  row("controller mode",
      [](const json& j, const std::string& f) { return str(j, "run/controller_mode", f); });
  row("convergence tolerance",
      [](const json& j, const std::string& f) { return g5(num(j, "run/convergence_tol", f)); });
  row("configuration",
      [](const json& j, const std::string& f) { return "`" + str(j, "run/config", f) + "`"; });
  row("status", [](const json& j, const std::string& f) {
    std::string st = str(j, "status", f);
    if (j.contains("diverged")) st += ": " + str(j, "diverged/message", f);
    return st;
  });
  row("fxsmc version",
      [](const json& j, const std::string& f) { return str(j, "run/version", f); });
  for (std::size_t i = 0; i < 3; ++i) {
    if (in.m[i].contains("ORACLE_DIAGNOSTIC")) {
      fmt::format_to(o, "\n**ORACLE DIAGNOSTIC ({}):** {}.\n", kUpper[i],
                     str(in.m[i], "ORACLE_DIAGNOSTIC", in.files[i]));
    }
  }
  fmt::format_to(o, "\nSource: `{}` and `{}/{{ffsmc,ftsmc,ofsmc}}/metrics.json`.\n", in.table2_file,
                 in.dir);
  return s;
}

std::string table2_block(const Input& in, const ReportNumbers& n) {
  std::string s;
  auto o = std::back_inserter(s);
  const std::string& f = in.table2_file;
  fmt::format_to(
      o,
      "At t_f = {} s (`table2.json`). *paper* = the number printed in the paper's Table 2; "
      "ratio = ours / paper. {}\n\n",
      g5(num(in.table2, "t_final", f)), verdict_rule());
  fmt::format_to(o, "| index |");
  for (const char* m : kUpper) fmt::format_to(o, " {} ours | {} paper | ratio |", m, m);
  fmt::format_to(o, " verdict |\n|---|");
  for (std::size_t i = 0; i < 3; ++i) fmt::format_to(o, "---:|---:|---:|");
  fmt::format_to(o, "---|\n");
  for (const MetricDef* ix : table2_metrics()) {
    fmt::format_to(o, "| {} |", ix->label);
    const std::string name(ix->name);
    for (std::size_t i = 0; i < 3; ++i) {
      const double ours = *n.ours.at(name)[i], pap = n.paper.at(name)[i];
      fmt::format_to(o, " {} | {} | {} |", g5(ours), g5(pap), g5(ours / pap));
    }
    fmt::format_to(o, " {} |\n", verdict_cell(n, name));
  }
  const double r_ours = num(in.table2, "ofsmc/ISV_u", f) / num(in.table2, "ffsmc/ISV_u", f);
  const double r_paper = paper::kTable2[2].ISV_u_printed / paper::kTable2[0].ISV_u_printed;
  fmt::format_to(
      o,
      "\nThe paper labels its ISV row \"ISV_u × 10^6\"; its printed numbers are shown as printed "
      "(the scaling is ambiguous), so the ISV_u ratio is only meaningful between methods: "
      "OFSMC / FFSMC = {} ours, {} paper.\n",
      g5(r_ours), g5(r_paper));
  const json& by = at(in.table2, "by_t_final", f);
  if (by.is_object() && !by.empty()) {
    fmt::format_to(
        o,
        "\nThe paper does not state t_f; the same indexes of our runs integrated up to other t_f "
        "(`table2.json` \"by_t_final\"):\n\n| t_f [s] | method |");
    for (const MetricDef* ix : table2_metrics()) fmt::format_to(o, " {} |", ix->json);
    fmt::format_to(o, "\n|---:|---|");
    for (std::size_t k = 0; k < table2_metrics().size(); ++k) fmt::format_to(o, "---:|");
    fmt::format_to(o, "\n");
    for (const auto& [tf, rowj] : by.items()) {
      for (std::size_t i = 0; i < 3; ++i) {
        fmt::format_to(o, "| {} | {} |", tf, kUpper[i]);
        for (const MetricDef* ix : table2_metrics()) {
          fmt::format_to(o, " {} |",
                         g5(num(rowj, fmt::format("{}/{}", kMethods[i], ix->json),
                                fmt::format("{} by_t_final/{}", f, tf))));
        }
        fmt::format_to(o, "\n");
      }
    }
  }
  return s;
}

std::string convergence_block(const Input& in, const ReportNumbers& n) {
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(
      o,
      "First time after which |error| <= {} for the rest of the run (`metrics.json` "
      "\"convergence\"), beside the approximate times the paper's Section 5 bullets read off its "
      "figures. \"never\": still outside the tolerance at t_f. {}\n\n",
      g5(num(in.m[0], "run/convergence_tol", in.files[0])), verdict_rule());
  fmt::format_to(o, "| convergence [s] |");
  for (const char* m : kUpper) fmt::format_to(o, " {} ours | {} paper ≈ |", m, m);
  fmt::format_to(o, " verdict |\n|---|");
  for (std::size_t i = 0; i < 3; ++i) fmt::format_to(o, "---:|---:|");
  fmt::format_to(o, "---|\n");
  for (const MetricDef* r : section5_metrics()) {
    fmt::format_to(o, "| {} |", r->label);
    const std::string name(r->name);
    for (std::size_t i = 0; i < 3; ++i) {
      fmt::format_to(o, " {} | {} |", g5(n.ours.at(name)[i]), g5(n.paper.at(name)[i]));
    }
    fmt::format_to(o, " {} |\n", verdict_cell(n, name));
  }
  return s;
}

std::string bounds_block(const Input& in) {
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(
      o,
      "Theorem 3 (`metrics.json` \"bounds\"): T = T1 + T2 with the paper's formulas (Lemma 3, "
      "eq. 22 and eq. 24 as printed), and the exact suprema of the same comparison systems. FTSMC "
      "is "
      "finite-time (eq. 25-28): no fixed-time bound.\n\n");
  fmt::format_to(o, "| bound [s] | {} | {} | {} |\n|---|---:|---:|---:|\n", kUpper[0], kUpper[1],
                 kUpper[2]);
  const auto cell = [&](std::size_t i, const char* key) -> std::string {
    const json& b = at(in.m[i], "bounds", in.files[i]);
    if (b.contains("T") && b["T"].is_null()) return "— (finite-time)";
    return g5(num(b, key, in.files[i] + " bounds"));
  };
  const auto row = [&](const char* label, const char* key) {
    fmt::format_to(o, "| {} |", label);
    for (std::size_t i = 0; i < 3; ++i) fmt::format_to(o, " {} |", cell(i, key));
    fmt::format_to(o, "\n");
  };
  row("T1, phase 1 (Lemma 3, paper's formula)", "T1");
  row("T1 exact supremum", "T1_exact");
  row("T2, phase 2 (eq. 24, as printed)", "T2");
  row("T2 exact (max(s1 + e1, x̃1, Z) cascade)", "T2_exact_cascade");
  row("**T = T1 + T2 (paper's formulas)**", "T");
  row("T exact", "T_exact");
  fmt::format_to(o, "| ω1 = min(r1, c2, c3, ι1) (set by) |");
  for (std::size_t i = 0; i < 3; ++i) {
    const json& b = at(in.m[i], "bounds", in.files[i]);
    if (b["T"].is_null()) {
      fmt::format_to(o, " — |");
    } else {
      fmt::format_to(o, " {} ({}) |", g5(num(b, "omega1", in.files[i])),
                     str(b, "omega1_from", in.files[i]));
    }
  }
  fmt::format_to(o, "\n| longest measured convergence time, ours (x̃1, x̃2, e1, e2, Z) |");
  for (std::size_t i = 0; i < 3; ++i) {
    std::optional<double> worst = 0.0;
    for (const char* k : {"xhat1_to_x1", "xhat2_to_x2", "e1", "e2", "Z"}) {
      const auto v = opt_num(in.m[i], fmt::format("convergence/{}", k), in.files[i]);
      if (!v) {
        worst.reset();
        break;
      }
      worst = std::max(*worst, *v);
    }
    fmt::format_to(o, " {} |", g5(worst));
  }
  fmt::format_to(o, "\n");
  return s;
}

std::string chattering_block(const Input& in) {
  std::string s;
  auto o = std::back_inserter(s);
  const double from = num(in.m[0], "run/steady_from", in.files[0]);
  const double cut = num(in.m[0], "run/hf_cutoff_hz", in.files[0]);
  fmt::format_to(
      o,
      "Measured on t >= {} s (`metrics.steady_from`) to t_f (`metrics.json` \"chattering\"). "
      "TV/s = total variation per second, Σ|x(k+1) - x(k)| / duration; HF share = share of the "
      "mean-removed signal power above {} Hz (`metrics.hf_cutoff_hz`), 0 for a smooth signal, "
      "near 1 for switching at the sampling rate.\n\n",
      g5(from), g5(cut));
  fmt::format_to(o,
                 "| method | u: TV/s [N m/s] | u: HF share > {} Hz | d̂: TV/s [rad/s³] | d̂: HF "
                 "share > {} Hz |\n"
                 "|---|---:|---:|---:|---:|\n",
                 g5(cut), g5(cut));
  // The table's columns, by name in metrics/metric_table.hpp (read at their metrics.json paths).
  constexpr auto kCols = metrics_named({"tv_u", "hf_u", "tv_dhat", "hf_dhat"});
  const auto val = [&](std::size_t i, const MetricDef* d) {
    return num(in.m[i], std::string(d->json), in.files[i]);
  };
  for (std::size_t i = 0; i < 3; ++i) {
    fmt::format_to(o, "| {} |", kUpper[i]);
    for (const MetricDef* d : kCols) fmt::format_to(o, " {} |", g5(val(i, d)));
    fmt::format_to(o, "\n");
  }
  const MetricDef* tv_u = kCols[0];
  const MetricDef* tv_dhat = kCols[2];
  fmt::format_to(
      o, "\nTotal variation of u, OFSMC / FFSMC = {}, OFSMC / FTSMC = {}; of d̂: {} and {}.\n",
      g5(val(2, tv_u) / val(0, tv_u)), g5(val(2, tv_u) / val(1, tv_u)),
      g5(val(2, tv_dhat) / val(0, tv_dhat)), g5(val(2, tv_dhat) / val(1, tv_dhat)));
  return s;
}

struct FigInfo {
  const char* name;
  const char* caption;
};
constexpr std::array<FigInfo, 7> kFigs = {{
    {"fig3", "Fig. 3: angle x1, its estimate x̂1 and the reference x1d"},
    {"fig4", "Fig. 4: angular velocity x2, its estimate x̂2 and the reference x2d"},
    {"fig5", "Fig. 5: state estimation errors x̃1, x̃2"},
    {"fig6", "Fig. 6: tracking errors e1, e2"},
    {"fig7", "Fig. 7: disturbance-observer error Z"},
    {"fig8", "Fig. 8: estimated disturbance d̂ against the true d"},
    {"fig9", "Fig. 9: control signal u"},
}};

std::string figures_block(const Input& in, const std::string& fig_abs, const std::string& fig_rel,
                          bool link_svg) {
  std::string s;
  auto o = std::back_inserter(s);
  int shown = 0;
  for (const FigInfo& fi : kFigs) {
    const std::string png = fmt::format("{}/{}.png", fig_abs, fi.name);
    if (!fs::exists(png)) continue;
    ++shown;
    fmt::format_to(o, "**{}** (left: whole run; middle: first second; right: steady-state zoom)",
                   fi.caption);
    if (link_svg && fs::exists(fmt::format("{}/{}.svg", fig_abs, fi.name))) {
      fmt::format_to(o, " — [SVG]({}/{}.svg)", fig_rel, fi.name);
    }
    fmt::format_to(o, "\n\n![{}]({}/{}.png)\n\n", fi.caption, fig_rel, fi.name);
  }
  if (shown == 0) {
    fmt::format_to(o,
                   "The figures were not drawn (no `{}/fig3.png`: `--no-figures` was given or "
                   "matplotlib was not available). "
                   "Draw them with "
                   "`fxsmc plot {}` and regenerate this report with `fxsmc report {}`.\n",
                   fig_abs, in.dir, in.dir);
  } else if (shown < static_cast<int>(kFigs.size())) {
    fmt::format_to(o, "({} of {} figures found in `{}`.)\n", shown, kFigs.size(), fig_abs);
  }
  return s;
}

}  // namespace

namespace {

// ---- the known differences' lines, each computed from the report's numbers ----

using Group = std::vector<std::size_t>;  // methods (indexes into kMethods)

/// Rounding of the verdicts' prose: 3 significant digits.
std::string g3(double v) { return fmt::format("{:.3g}", v); }
std::string secs(const std::optional<double>& v) { return v ? g3(*v) + " s" : "never"; }

std::string names(const Group& g) {
  std::string s;
  for (const std::size_t i : g) s += (s.empty() ? "" : ", ") + std::string(kUpper[i]);
  return s;
}

/// "f(i) (FFSMC), f(j) (FTSMC)" over the methods of g.
template <class F>
std::string per_method(const Group& g, F&& f) {
  std::string s;
  for (const std::size_t i : g) {
    s += fmt::format("{}{} ({})", s.empty() ? "" : ", ", f(i), kUpper[i]);
  }
  return s;
}

Group methods_of(const KnownDifference& k) {
  Group g;
  for (std::size_t i = 0; i < 3; ++i) {
    if (applies(k, k.metric, i)) g.push_back(i);
  }
  return g;
}

/// ours / paper of a Table 2 row (always present there).
double ratio(const ReportNumbers& n, const std::string& metric, std::size_t i) {
  return *n.ours.at(metric)[i] / n.paper.at(metric)[i];
}
std::string ratios(const ReportNumbers& n, const std::string& metric, const Group& g) {
  return "ours/paper = " + per_method(g, [&](std::size_t i) { return g3(ratio(n, metric, i)); });
}

/// Methods of g whose convergence time `metric` was reached (true) or never (false).
Group reached(const ReportNumbers& n, const char* metric, const Group& g, bool yes) {
  Group r;
  for (const std::size_t i : g) {
    if (n.ours.at(metric)[i].has_value() == yes) r.push_back(i);
  }
  return r;
}
std::string times(const ReportNumbers& n, const char* metric, const Group& g) {
  return per_method(g, [&](std::size_t i) { return secs(n.ours.at(metric)[i]); });
}

/// "x̃1 converges at 0.092 s, later than FFSMC's 0.089 s": convergence time `metric` of method
/// i against method j's.
std::string against(const ReportNumbers& n, const char* metric, const char* what, std::size_t i,
                    std::size_t j) {
  const auto a = n.ours.at(metric)[i], b = n.ours.at(metric)[j];
  if (!a) return fmt::format("{} never converges ({}'s: {})", what, kUpper[j], secs(b));
  if (!b) return fmt::format("{} converges at {} ({}'s: never)", what, secs(a), kUpper[j]);
  const char* rel = *a < *b ? "sooner than" : *a > *b ? "later than" : "as soon as";
  return fmt::format("{} converges at {}, {} {}'s {}", what, secs(a), rel, kUpper[j], secs(b));
}

std::string within() { return fmt::format("within {:g} %", 100 * kAgreeTolerance); }

// Table 2, ISV_u: ours / printed under either reading of the row's "× 10^6".
std::string why_isv(const ReportNumbers& n, const std::string& metric, const Group& g) {
  Group up, down;  // methods where printed × 10^6, printed × 10^-6 is within the tolerance
  for (const std::size_t i : g) {
    if (agrees(n.ours.at(metric)[i], n.paper.at(metric)[i] * 1e6)) up.push_back(i);
    if (agrees(n.ours.at(metric)[i], n.paper.at(metric)[i] * 1e-6)) down.push_back(i);
  }
  std::string s = fmt::format(
      "ours / printed = {}; the paper labels the row \"ISV_u × 10^6\" (an ambiguous scaling)",
      per_method(g, [&](std::size_t i) { return g3(ratio(n, metric, i)); }));
  if (up.empty() && down.empty()) {
    return s +
           fmt::format(" and neither printed × 10^6 nor printed × 10^-6 is {} of ours", within());
  }
  if (!up.empty()) s += fmt::format("; printed × 10^6 is {} of ours for {}", within(), names(up));
  if (!down.empty()) {
    s += fmt::format("; printed × 10^-6 is {} of ours for {}", within(), names(down));
  }
  return s;
}

// Table 2, the transient rows of FFSMC, FTSMC (and IAE_e2 of OFSMC): one factor on all of
// them, i.e. the largest ratio at most (1 + kAgreeTolerance) x the smallest, while the x̃1 and
// e1 convergence times (the transients' length) agree with the paper's.
std::string why_uniform_factor(const ReportNumbers& n, const std::string& metric, const Group& g) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<std::pair<std::string, std::string>> rows;  // (methods "A/B", metrics), in order
  for (const KnownDifference& k : known_differences()) {
    if (k.why != &why_uniform_factor) continue;
    const Group m = methods_of(k);
    std::string who;
    for (const std::size_t i : m) {
      who += (who.empty() ? "" : "/") + std::string(kUpper[i]);
      lo = std::min(lo, ratio(n, k.metric, i));
      hi = std::max(hi, ratio(n, k.metric, i));
    }
    const auto same =
        std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.first == who; });
    if (same != rows.end()) {
      same->second += std::string(", ") + k.metric;
    } else {
      rows.emplace_back(who, k.metric);
    }
  }
  std::string covered;
  for (const auto& [who, metrics] : rows) {
    covered += fmt::format("{}{} of {}", covered.empty() ? "" : " and ", metrics, who);
  }
  const double spread = hi / lo, limit = 1.0 + kAgreeTolerance;
  std::string s = fmt::format("{} on this row and {}-{} on all the rows this line covers ({})",
                              ratios(n, metric, g), g3(lo), g3(hi), covered);
  s += spread <= limit
           ? fmt::format(
                 ": one factor (largest / smallest = {} <= {:g}), an unstated "
                 "scaling of the paper's integrals",
                 g3(spread), limit)
           : fmt::format(": not one factor (largest / smallest = {} > {:g})", g3(spread), limit);
  bool times_agree = true;
  for (const char* c : {"conv_xtilde1", "conv_e1"}) {
    for (const std::size_t i : {std::size_t{0}, std::size_t{1}}) {
      times_agree = times_agree && agrees(n.ours.at(c)[i], n.paper.at(c)[i]);
    }
  }
  return s + fmt::format("; the x̃1 and e1 convergence times of FFSMC, FTSMC {} the paper's",
                         times_agree ? "agree with" : "do not all agree with");
}

// OFSMC's Table 2 rows: its x̃1 and e1 convergence times against FFSMC's.
std::string why_ofsmc_reading(const ReportNumbers& n, const std::string& /*metric*/,
                              const Group& g) {
  std::string s =
      "our OFSMC is a reading of a method described only in words (interpretation.md#11)";
  for (const std::size_t i : g) {
    const std::string whose = g.size() == 1 ? "its" : std::string(kUpper[i]) + "'s";
    s += fmt::format("; {} {}, {} {}", whose, against(n, "conv_xtilde1", "x̃1", i, 0), whose,
                     against(n, "conv_e1", "e1", i, 0));
  }
  return s;
}

// OFSMC's x̃1 and e1 convergence times against the paper's.
std::string why_ofsmc_conv(const ReportNumbers& n, const std::string& metric, const Group& g) {
  return "our OFSMC reading (interpretation.md#11) converges " + per_method(g, [&](std::size_t i) {
           const auto a = n.ours.at(metric)[i];
           const double p = n.paper.at(metric)[i];
           if (!a) return fmt::format("never (the paper's ≈{} s)", g3(p));
           return fmt::format("at {}, {} the paper's ≈{} s", secs(a),
                              *a < p   ? "sooner than"
                              : *a > p ? "later than"
                                       : "as soon as",
                              g3(p));
         });
}

std::string why_ehat1(const ReportNumbers& /*n*/, const std::string& /*metric*/,
                      const Group& /*g*/) {
  return "ê = e + x̃: follows from the e1, x̃1 and x̃2 rows";
}
std::string why_ehat2(const ReportNumbers& /*n*/, const std::string& /*metric*/,
                      const Group& /*g*/) {
  return "ê = e + x̃: follows from the e2 and x̃2 rows";
}

// IAE_x̃2: whether x̃2 converged, and the growth of its integral per second of t_f between the
// shortest t_f of "by_t_final" and t_f.
std::string why_xtilde2_iae(const ReportNumbers& n, const std::string& metric, const Group& g) {
  const Group never = reached(n, "conv_xtilde2", g, false);
  std::string s = never.empty()
                      ? fmt::format("x̃2 converges (x̂2 → x2 at {})", times(n, "conv_xtilde2", g))
                      : fmt::format("x̃2 does not converge for {} (x̂2 → x2: never)", names(never));
  if (n.by_t_final.empty() || n.by_t_final.begin()->first >= n.t_final) return s;
  const double t0 = n.by_t_final.begin()->first;
  const auto& row = n.by_t_final.begin()->second;
  bool grows = true;
  const auto rate = [&](std::size_t i) {
    return (*n.ours.at(metric)[i] - row.at(metric)[i]) / (n.t_final - t0);
  };
  for (const std::size_t i : g) grows = grows && rate(i) > 0.0;
  return s + fmt::format(
                 "; its integral {} by {} per second of t_f from {} s to {} s "
                 "(table2.json \"by_t_final\")",
                 grows ? "grows" : "changes",
                 per_method(g, [&](std::size_t i) { return g3(rate(i)); }), g3(t0), g3(n.t_final));
}

// IAE_Z of FFSMC, FTSMC: whether Z converged, and the ratio.
std::string why_z_iae(const ReportNumbers& n, const std::string& metric, const Group& g) {
  const Group never = reached(n, "conv_Z", g, false);
  return fmt::format("Z = h − q {} in our runs (Z → 0 at {}); {}",
                     never.empty() ? "converges" : "does not converge for " + names(never),
                     times(n, "conv_Z", g), ratios(n, metric, g));
}

// IAE_Z of OFSMC: d̂ chatters when more than half of its power lies above the cutoff.
std::string why_ofsmc_z(const ReportNumbers& n, const std::string& /*metric*/, const Group& g) {
  bool chatters = true;
  for (const std::size_t i : g) chatters = chatters && n.dhat_hf_share[i] > 0.5;
  return fmt::format(
      "our OFSMC is a reading of a method described only in words (interpretation.md#11); its d̂ "
      "{}: the share of its power above {} Hz is {} (chattering: above 0.5)",
      chatters ? "chatters" : "does not chatter", g3(n.hf_cutoff_hz),
      per_method(g, [&](std::size_t i) { return fmt::format("{:.4g}", n.dhat_hf_share[i]); }));
}

/// Whether every method of g has its second-half means (a timeseries.csv).
bool have_means(const ReportNumbers& n, const Group& g) {
  return std::all_of(g.begin(), g.end(),
                     [&](std::size_t i) { return n.second_half[i].has_value(); });
}

// x̂2 → x2: where x̃2 settles (its mean over the second half of the run) against −d/2 there.
std::string why_xtilde2_conv(const ReportNumbers& n, const std::string& /*metric*/,
                             const Group& g) {
  const std::string s = "x̃2 is a stable filter of −d (eq. 14, 33)";
  if (!have_means(n, g)) return s + " (no timeseries.csv to measure where it settles)";
  bool at_half = true;
  for (const std::size_t i : g) {
    const ReportNumbers::Means& m = *n.second_half[i];
    at_half = at_half && std::abs(m.xtilde2 + 0.5 * m.d) <= kAgreeTolerance * std::abs(0.5 * m.d);
  }
  return s + fmt::format(
                 " and {} −d/2: over the second half of the run mean x̃2 = {} rad/s, −d/2 = {} ({})",
                 at_half ? "settles at" : "does not settle at",
                 per_method(g, [&](std::size_t i) { return g3(n.second_half[i]->xtilde2); }),
                 per_method(g, [&](std::size_t i) { return g3(-0.5 * n.second_half[i]->d); }),
                 at_half ? within() + " of each other" : "not " + within() + " of each other");
}

// d̂ → d: the means of d̂ and d over the second half of the run, and whether Z converged instead.
std::string why_dtilde_conv(const ReportNumbers& n, const std::string& /*metric*/, const Group& g) {
  std::string s = "d̂ estimates d + f(x) − f(x̂), not d (eq. 15 with exact derivatives)";
  if (have_means(n, g)) {
    s += fmt::format(": over the second half of the run mean d̂ = {}, mean d = {}",
                     per_method(g, [&](std::size_t i) { return g3(n.second_half[i]->dhat); }),
                     per_method(g, [&](std::size_t i) { return g3(n.second_half[i]->d); }));
  }
  const Group never = reached(n, "conv_Z", g, false);
  return s + (never.empty()
                  ? fmt::format("; Z converges instead (Z → 0 at {})", times(n, "conv_Z", g))
                  : fmt::format("; Z → 0 at {}", times(n, "conv_Z", g)));
}

// Z → 0 read against the d̂ → d bullet: whether our d̂ reached d.
std::string why_z_conv(const ReportNumbers& n, const std::string& /*metric*/, const Group& g) {
  const Group never = reached(n, "conv_dtilde", g, false);
  const Group yes = reached(n, "conv_dtilde", g, true);
  std::string s = "the paper's bullet is for d̂ → d (\"i.e. Z = 0\")";
  if (!never.empty()) s += fmt::format(", which our d̂ does not do ({}: never)", names(never));
  if (!yes.empty()) s += fmt::format(", which our d̂ does for {}", names(yes));
  return s + "; Z is the nearest quantity";
}

}  // namespace

const std::vector<KnownDifference>& known_differences() {
  // Each line summarises the explanation in docs/reproduction.md ("Row by row", "Convergence
  // times", "Why x̂2 does not converge to x2, and d̂ not to d") with the numbers it rests on.
  static const std::vector<KnownDifference> kKnown = {
      {"ISV_u", "*", &why_isv},
      {"IAE_e1", "ffsmc,ftsmc", &why_uniform_factor},
      {"IAE_e2", "*", &why_uniform_factor},
      {"IAE_xtilde1", "ffsmc,ftsmc", &why_uniform_factor},
      {"IAE_ehat1", "ffsmc,ftsmc", &why_ehat1},
      {"IAE_ehat2", "*", &why_ehat2},
      {"IAE_xtilde2", "*", &why_xtilde2_iae},
      {"IAE_Z", "ffsmc,ftsmc", &why_z_iae},
      {"IAE_e1", "ofsmc", &why_ofsmc_reading},
      {"IAE_ehat1", "ofsmc", &why_ofsmc_reading},
      {"IAE_xtilde1", "ofsmc", &why_ofsmc_reading},
      {"IAE_Z", "ofsmc", &why_ofsmc_z},
      {"conv_xtilde1", "ofsmc", &why_ofsmc_conv},
      {"conv_e1", "ofsmc", &why_ofsmc_conv},
      {"conv_xtilde2", "*", &why_xtilde2_conv},
      {"conv_dtilde", "*", &why_dtilde_conv},
      {"conv_Z", "*", &why_z_conv},
  };
  return kKnown;
}

std::string verdict_cell(const ReportNumbers& n, const std::string& metric) {
  const auto& ours = n.ours.at(metric);
  const auto& paper = n.paper.at(metric);
  std::string agree;
  // (known difference or nullptr: no known explanation, its methods), in method order
  std::vector<std::pair<const KnownDifference*, Group>> differ;
  for (std::size_t i = 0; i < 3; ++i) {
    if (agrees(ours[i], paper[i])) {
      agree += (agree.empty() ? "" : ", ") + std::string(kUpper[i]);
      continue;
    }
    const KnownDifference* why = nullptr;
    for (const KnownDifference& k : known_differences()) {
      if (applies(k, metric, i)) {
        why = &k;
        break;
      }
    }
    const auto same =
        std::find_if(differ.begin(), differ.end(), [&](const auto& d) { return d.first == why; });
    if (same != differ.end()) {
      same->second.push_back(i);
    } else {
      differ.emplace_back(why, Group{i});
    }
  }
  if (differ.empty()) return "agrees";
  const auto verb = [](const std::string& who, const char* v) {  // "FFSMC agrees", "A, B agree"
    return who + " " + v + (who.find(',') == std::string::npos ? "s" : "");
  };
  std::string s = agree.empty() ? "" : verb(agree, "agree") + "; ";
  for (std::size_t k = 0; k < differ.size(); ++k) {
    const auto& [why, group] = differ[k];
    s += fmt::format("{}{}: {}", k ? "; " : "", verb(names(group), "differ"),
                     why != nullptr ? why->why(n, metric, group) : "no known explanation");
  }
  return s;
}

ReportBlocks report_blocks(const std::string& dir, const std::string& fig_abs,
                           const std::string& fig_rel, bool link_svg) {
  const Input in = load_input(dir);
  const ReportNumbers n = numbers_of(in);
  ReportBlocks b;
  b["settings"] = settings_block(in);
  b["table2"] = table2_block(in, n);
  b["convergence"] = convergence_block(in, n);
  b["bounds"] = bounds_block(in);
  b["chattering"] = chattering_block(in);
  b["figures"] = figures_block(in, fig_abs, fig_rel, link_svg);
  return b;
}

std::string full_report(const std::string& dir, const ReportBlocks& blocks) {
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(
      o,
      "# fxsmc reproduction of the paper's Section 5\n\n"
      "Written by `fxsmc report {}` from the numbers this run computed (`table2.json`, "
      "`*/metrics.json`; shown to 5 significant digits). The paper's numbers appear only in "
      "columns labelled *paper*.\n",
      dir);
  static constexpr std::array<std::pair<const char*, const char*>, 6> kOrder = {{
      {"settings", "Run settings"},
      {"table2", "Table 2: performance indexes"},
      {"convergence", "Convergence times (Section 5 bullets)"},
      {"bounds", "Settling-time bounds"},
      {"chattering", "Chattering, measured"},
      {"figures", "Figures 3-9"},
  }};
  for (const auto& [name, title] : kOrder) {
    fmt::format_to(o, "\n## {}\n\n<!-- BEGIN GENERATED: {} -->\n{}<!-- END GENERATED: {} -->\n",
                   title, name, blocks.at(name), name);
  }
  return s;
}

std::string update_generated(const std::string& text, const ReportBlocks& blocks,
                             const std::string& file) {
  static const std::regex kBegin(R"(^\s*<!--\s*BEGIN GENERATED:\s*([A-Za-z0-9_-]+)\s*-->\s*$)");
  static const std::regex kEnd(R"(^\s*<!--\s*END GENERATED:\s*([A-Za-z0-9_-]+)\s*-->\s*$)");
  std::string out;
  std::istringstream in(text);
  std::string line;
  std::string open;  // name of the block being replaced
  int open_line = 0, n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch mt;
    const bool had_nl = !in.eof();
    if (std::regex_match(line, mt, kBegin)) {
      if (!open.empty()) {
        throw ReportInputError(
            fmt::format("{}:{}: BEGIN GENERATED: {} inside block {} opened at line {}", file, n,
                        mt[1].str(), open, open_line));
      }
      open = mt[1].str();
      open_line = n;
      const auto it = blocks.find(open);
      if (it == blocks.end()) {
        std::string known;
        for (const auto& kv : blocks) known += (known.empty() ? "" : ", ") + kv.first;
        throw ReportInputError(
            fmt::format("{}:{}: unknown generated block \"{}\" (known: {})", file, n, open, known));
      }
      out += line + "\n" + it->second;
      if (!it->second.empty() && it->second.back() != '\n') out += '\n';
      continue;
    }
    if (std::regex_match(line, mt, kEnd)) {
      if (open != mt[1].str()) {
        throw ReportInputError(fmt::format("{}:{}: END GENERATED: {} does not close {}", file, n,
                                           mt[1].str(),
                                           open.empty() ? "any open block" : "block " + open));
      }
      open.clear();
      out += line + (had_nl ? "\n" : "");
      continue;
    }
    if (open.empty()) out += line + (had_nl ? "\n" : "");
  }
  if (!open.empty()) {
    throw ReportInputError(fmt::format("{}:{}: BEGIN GENERATED: {} has no END GENERATED: {}", file,
                                       open_line, open, open));
  }
  return out;
}

std::string write_report(const std::string& dir) {
  const std::string fig = dir + "/figures";
  const std::string text = full_report(dir, report_blocks(dir, fig, "figures", true));
  std::string path = dir + "/report.md";
  atomic_write(path, text);
  return path;
}

namespace {

int update_doc(const std::string& dir, const std::string& file) {
  if (!fs::exists(file)) {
    throw ReportInputError(
        fmt::format("{} does not exist; --update rewrites the blocks between "
                    "<!-- BEGIN GENERATED: NAME --> and <!-- END GENERATED: NAME --> of an "
                    "existing file (NAME: settings, table2, convergence, bounds, chattering, "
                    "figures)",
                    file));
  }
  std::ifstream f(file, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const fs::path doc_dir =
      fs::path(file).parent_path().empty() ? fs::path(".") : fs::path(file).parent_path();
  const fs::path fig_dst = doc_dir / "figures";
  // Check everything (writable, input JSON, markers) before copying or writing anything.
  for (const fs::path& p : {fs::path(file), doc_dir}) {
    if (::access(p.c_str(), W_OK) != 0) {
      throw ReportInputError(fmt::format(
          "{} is not writable ({}); --update rewrites {} in place and copies the figures into {}",
          p.string(), std::strerror(errno), file, fig_dst.string()));
    }
  }
  if (fs::exists(fig_dst) && ::access(fig_dst.c_str(), W_OK) != 0) {
    throw ReportInputError(fmt::format("{} is not writable ({}); --update copies the figures there",
                                       fig_dst.string(), std::strerror(errno)));
  }
  (void)update_generated(
      text, report_blocks(dir, (fs::path(dir) / "figures").string(), "figures", false), file);
  int copied = 0;
  for (const FigInfo& fi : kFigs) {
    const fs::path src = fs::path(dir) / "figures" / (std::string(fi.name) + ".png");
    if (!fs::exists(src)) continue;
    fs::create_directories(fig_dst);
    fs::copy_file(src, fig_dst / src.filename(), fs::copy_options::overwrite_existing);
    ++copied;
  }
  const ReportBlocks blocks = report_blocks(dir, fig_dst.string(), "figures", false);
  const std::string updated = update_generated(text, blocks, file);
  atomic_write(file, updated);
  std::string names;
  for (const auto& kv : blocks) {
    if (text.find("BEGIN GENERATED: " + kv.first) != std::string::npos) names += " " + kv.first;
  }
  fmt::print("updated the generated blocks of {}:{} (from {}); copied {} PNG figure(s) to {}\n",
             file, names, dir, copied, fig_dst.string());
  return kExitOk;
}

}  // namespace

Command add_report(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto update = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("report",
                                     "Write DIR/report.md from a reproduce output folder, or "
                                     "regenerate the marked blocks of a document");
  sub->add_option("dir", *dir,
                  "Output folder of `fxsmc reproduce` (table2.json, ffsmc/, ftsmc/, ofsmc/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--update", *update,
                  "Rewrite only the <!-- BEGIN/END GENERATED: NAME --> blocks of this file (e.g. "
                  "docs/reproduction.md) and copy DIR/figures/*.png to its figures/ folder");
  return {sub, [dir, update] {
            try {
              if (!update->empty()) return update_doc(*dir, *update);
              fmt::print("wrote {}\n", write_report(*dir));
            } catch (const ReportInputError& e) {
              std::cerr << "fxsmc: error: " << e.what() << "; nothing was written\n";
              return kExitBadInput;
            }
            return kExitOk;
          }};
}

}  // namespace fxsmc::cli
