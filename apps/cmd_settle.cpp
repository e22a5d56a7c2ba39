// settle: settling time against the initial error, per method, beside the bounds; CSV + figure.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "data_dir.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/settle.hpp"
#include "fxsmc/study/sweep.hpp"
#include "interrupt.hpp"
#include "plot.hpp"

namespace fxsmc::cli {
namespace {

struct SettleArgs {
  std::string spec, out;
  int threads{0};
  std::string engine{"simd"};
  std::string simd_cap;
  bool plot{true};
  bool force{false};
  bool allow_invalid{false};
};

std::string opt_s(const std::optional<double>& v) {
  return v ? fmt::format("{:.3f}", *v) : "never";
}

int cmd_settle(const SettleArgs& a) {
  namespace fs = std::filesystem;
  reject_folder_as_input(a.spec, "settle spec");
  const SettleSpec spec = load_settle_spec(a.spec);
  const int threads = a.threads > 0
                          ? a.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const EngineKind engine = engine_from_args(a.engine, a.simd_cap);  // before anything is written
  prepare_output_dir(a.out, a.force);  // io/output.hpp: refuse foreign folders, mark ours
  const std::vector<SettleRow> rows = run_settle(spec, threads, &cli_stop(), engine);
  if (cli_stop().requested()) throw Interrupted(cli_stop().signal());
  const std::string csv = (fs::path(a.out) / "settle.csv").string();
  FileSet files;
  files.add(csv, settle_csv(rows));
  files.commit(&cli_stop());
  fmt::print(
      "Settling time (s) after which |error| <= tol for good (tol = metrics.convergence_tol); "
      "\"never\" = not within t_end\n");
  fmt::print("{:<6} {:>10} {:>9}", "method", "|e1(0)|", "|x(0)|");
  for (const std::string_view n : kSettleSignals) fmt::print(" {:>8}", n);
  fmt::print(" {:>8}  {}\n", "all", "status");
  // A joint of a multi-joint plant (two-link) is labelled METHOD.JOINT.
  const auto label = [](const SettleRow& r) {
    return r.joint > 0 ? fmt::format("{}.{}", r.method, r.joint) : r.method;
  };
  for (const SettleRow& r : rows) {
    fmt::print("{:<6} {:>10.4g} {:>9.4g}", label(r), r.e1_0, r.x0_norm);
    for (const auto& t : r.T) fmt::print(" {:>8}", r.status == "ok" ? opt_s(t) : "-");
    fmt::print(" {:>8}  {}\n", r.status == "ok" ? opt_s(r.T_all) : "-", r.status);
  }
  std::vector<std::string> done;
  for (const SettleRow& r : rows) {
    const std::string m = label(r);
    if (std::find(done.begin(), done.end(), m) != done.end()) continue;
    done.push_back(m);
    if (r.bounds.applicable) {
      fmt::print("  bounds {}: T (paper, T1 + T2) = {:.6g} s, T (exact parts) = {:.6g} s\n", m,
                 r.bounds.T, r.bounds.T_exact);
    } else {
      fmt::print("  bounds {}: none (finite-time method)\n", m);
    }
  }
  fmt::print("wrote {} ({})\n", csv, engine_note(engine));
  long invalid = 0;
  std::vector<std::pair<std::string, std::string>> first;
  for (const SettleRow& r : rows) {
    const std::string& st = r.status;
    if (st.rfind("invalid", 0) != 0) continue;
    if (r.joint > 1) continue;  // one configuration: its joints share the reason
    ++invalid;
    if (first.size() < kInvalidListed) {
      first.emplace_back(fmt::format("{} at |e1(0)| = {:g}", label(r), r.e1_0),
                         st.rfind("invalid: ", 0) == 0 ? st.substr(9) : st);
    }
  }
  long runs = 0;
  for (const SettleRow& r : rows) runs += r.joint > 1 ? 0 : 1;
  const int rc = report_invalid_runs("settle study", invalid, runs, first, csv, a.allow_invalid);
  if (!a.plot) return rc;
  const std::string script = data_file("scripts/plot_settle.py");
  const std::string stem = (fs::path(a.out) / "settle").string();
  const ScriptResult r = run_script(script, {csv, stem});
  if (!r.started || r.status != 0) {
    fmt::print(stderr,
               "fxsmc: error: the figure could not be drawn ({} {} {} {}: {}); {} is complete\n",
               r.python, script, csv, stem,
               r.started ? fmt::format("exit status {}", r.status) : r.error, csv);
    return kExitError;
  }
  fmt::print("wrote {}.png, {}.svg\n", stem, stem);
  return rc;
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
  add_engine_options(*sub, a->engine, a->simd_cap);
  sub->add_flag("!--no-plot", a->plot, "Write the CSV only");
  sub->add_flag("--force", a->force,
                "Replace the files of a non-empty output folder (an earlier output included)");
  sub->add_flag("--allow-invalid", a->allow_invalid,
                "Exit 0 even if some runs are invalid (they are still listed on stderr)");
  return {sub, [a] { return cmd_settle(*a); }};
}

}  // namespace fxsmc::cli
