// settle: settling time against the initial error, per method, beside the bounds; CSV + figure.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/settle.hpp"

namespace fxsmc::cli {
namespace {

struct SettleArgs {
  std::string spec, out;
  int threads{0};
  bool plot{true};
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string opt_s(const std::optional<double>& v) {
  return v ? fmt::format("{:.3f}", *v) : "never";
}

int cmd_settle(const SettleArgs& a) {
  namespace fs = std::filesystem;
  const SettleSpec spec = load_settle_spec(a.spec);
  const int threads = a.threads > 0
                          ? a.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<SettleRow> rows = run_settle(spec, threads);
  fs::create_directories(a.out);
  const std::string csv = (fs::path(a.out) / "settle.csv").string();
  atomic_write(csv, settle_csv(rows));
  fmt::print(
      "Settling time (s) after which |error| <= tol for good (tol = metrics.convergence_tol); "
      "\"never\" = not within t_end\n");
  fmt::print("{:<6} {:>10} {:>9}", "method", "|e1(0)|", "|x(0)|");
  for (const char* n : kSettleSignals) fmt::print(" {:>8}", n);
  fmt::print(" {:>8}  {}\n", "all", "status");
  for (const SettleRow& r : rows) {
    fmt::print("{:<6} {:>10.4g} {:>9.4g}", r.method, r.e1_0, r.x0_norm);
    for (const auto& t : r.T) fmt::print(" {:>8}", r.status == "ok" ? opt_s(t) : "-");
    fmt::print(" {:>8}  {}\n", r.status == "ok" ? opt_s(r.T_all) : "-", r.status);
  }
  std::string last_method;
  for (const SettleRow& r : rows) {
    if (r.method == last_method) continue;
    last_method = r.method;
    if (r.bounds.applicable) {
      fmt::print("  bounds {}: T (paper, T1 + T2) = {:.6g} s, T (exact parts) = {:.6g} s\n",
                 r.method, r.bounds.T, r.bounds.T_exact);
    } else {
      fmt::print("  bounds {}: none (finite-time method)\n", r.method);
    }
  }
  fmt::print("wrote {}\n", csv);
  if (!a.plot) return kExitOk;
  const std::string script = fs::exists("scripts/plot_settle.py")
                                 ? std::string("scripts/plot_settle.py")
                                 : std::string(FXSMC_SOURCE_DIR) + "/scripts/plot_settle.py";
  const std::string stem = (fs::path(a.out) / "settle").string();
  const std::string cmd = fmt::format("/usr/bin/python3 {} {} {}", shell_quote(script),
                                      shell_quote(csv), shell_quote(stem));
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "fxsmc: error: the figure could not be drawn ({}); {} is complete\n", cmd,
               csv);
    return kExitError;
  }
  fmt::print("wrote {}.png, {}.svg\n", stem, stem);
  return kExitOk;
}

}  // namespace

Command add_settle(CLI::App& app) {
  auto a = std::make_shared<SettleArgs>();
  CLI::App* sub = app.add_subcommand(
      "settle",
      "Settling time of each error against |e1(0)| per method, beside the bounds (CSV + figure)");
  sub->add_option("spec", a->spec, "Settle spec (TOML), e.g. configs/sweeps/settle.toml")
      ->required();
  sub->add_option("--out", a->out, "Output folder (settle.csv, settle.png, settle.svg)")
      ->required();
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("!--no-plot", a->plot, "Write the CSV only");
  return {sub, [a] { return cmd_settle(*a); }};
}

}  // namespace fxsmc::cli
