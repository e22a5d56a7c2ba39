// fxsmc command-line tool: parse -> validate -> simulate -> write (DoMain pattern: every error is
// caught here, printed as one clear line per problem, and mapped to an exit code).
//   0 ok, 1 runtime/I/O error, 2 bad input (configuration or command line), 3 diverged.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/paper.hpp"
#include "fxsmc/sim/run.hpp"
#include "reproduce.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;

int cmd_simulate(const std::string& config, const std::string& out, const std::vector<std::string>& sets) {
  const fxsmc::RunConfig cfg = fxsmc::load_config(config, sets);
  const fxsmc::RunOutput r = fxsmc::run(cfg);
  fxsmc::write_run(out, cfg, r);
  const auto& m = r.metrics;
  fmt::print("{} ({} derivatives{}), t_f = {:g} s, h = {:g} s: {}\n", to_string(cfg.controller.method),
             to_string(cfg.controller.derivatives),
             cfg.controller.derivatives == fxsmc::DerivativeSource::kOracle ? ", ORACLE DIAGNOSTIC" : "",
             m.t_final, cfg.sim.step, r.sim.status.describe());
  fmt::print("  ISV_u = {:.6g}  IAE_e1 = {:.6g}  IAE_e2 = {:.6g}  IAE_xtilde1 = {:.6g}  IAE_Z = {:.6g}\n",
             m.ISV_u, m.IAE_e1, m.IAE_e2, m.IAE_xtilde1, m.IAE_Z);
  fmt::print("  wrote {}/timeseries.csv, {}/metrics.json\n", out, out);
  if (!r.sim.status.ok()) {
    std::cerr << "fxsmc: " << r.sim.status.describe() << "; the time series up to then is kept (partial)\n";
    return kExitDiverged;
  }
  return kExitOk;
}

int cmd_bounds(const std::string& config, const std::vector<std::string>& sets) {
  const fxsmc::RunConfig cfg = fxsmc::load_config(config, sets);
  const fxsmc::Bounds b = fxsmc::compute_bounds(cfg.controller.method, cfg.controller.gains);
  fmt::print("{}", fxsmc::cli::format_bounds(cfg, b));
  return kExitOk;
}

int cmd_validate(const std::string& config, const std::vector<std::string>& sets) {
  const fxsmc::RunConfig cfg = fxsmc::load_config(config, sets);
  fmt::print("{}: valid ({} , {} derivatives, {} , h = {:g} s, t_f = {:g} s)\n", config,
             to_string(cfg.controller.method), to_string(cfg.controller.derivatives),
             to_string(cfg.sim.integrator), cfg.sim.step, cfg.sim.t_final);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC)"};
  app.require_subcommand(1);
  std::string config, out;
  std::vector<std::string> sets;

  auto* sim = app.add_subcommand("simulate", "Run one configuration; write timeseries.csv and metrics.json");
  sim->add_option("config", config, "TOML configuration")->required();
  sim->add_option("--out", out, "Output folder")->required();
  sim->add_option("--set", sets, "Override a key: --set simulation.t_final=20 (TOML value syntax)");

  fxsmc::cli::ReproduceOptions ro;
  auto* rep = app.add_subcommand("reproduce", "Re-run the paper's Section 5 (FFSMC, FTSMC, OFSMC)");
  rep->add_option("--out", ro.out, "Output folder")->required();
  rep->add_option("--tf", ro.t_final, "Final time t_f in s (the paper does not state it)");
  rep->add_option("--at", ro.extra_tf, "Also report Table 2 at these t_f (s), e.g. --at 1 2 5");
  rep->add_option("--configs", ro.config_dir, "Folder with ffsmc.toml, ftsmc.toml, ofsmc.toml");
  rep->add_option("--set", ro.sets, "Override a key in all three configurations");

  auto* bnd = app.add_subcommand("bounds", "Print the settling-time bounds T1, T2, T and their parts");
  bnd->add_option("config", config, "TOML configuration")->required();
  bnd->add_option("--set", sets, "Override a key");

  auto* val = app.add_subcommand("validate", "Check a configuration and explain every violation");
  val->add_option("config", config, "TOML configuration")->required();
  val->add_option("--set", sets, "Override a key");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  try {
    if (*sim) return cmd_simulate(config, out, sets);
    if (*rep) return fxsmc::cli::cmd_reproduce(ro);
    if (*bnd) return cmd_bounds(config, sets);
    if (*val) return cmd_validate(config, sets);
  } catch (const fxsmc::ConfigError& e) {
    for (const auto& v : e.violations()) std::cerr << "fxsmc: error: " << v.message() << "\n";
    std::cerr << fmt::format("fxsmc: {} problem{} found; nothing was run or written\n",
                             e.violations().size(), e.violations().size() == 1 ? "" : "s");
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "fxsmc: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
