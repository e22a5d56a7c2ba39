// simulate, bounds, validate, config-reference.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/module.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"
#include "interrupt.hpp"
#include "reproduce.hpp"

namespace fxsmc::cli {
namespace {
struct ConfigArgs {
  std::string config;
  std::vector<std::string> sets;
};
void add_config_args(CLI::App* sub, ConfigArgs& a) {
  sub->add_option("config", a.config, "TOML configuration")->required();
  sub->add_option("--set", a.sets,
                  "Override a key: --set simulation.t_final=20 (TOML value syntax)");
}
/// Issue 13: say which gains ran when the configuration did not give them all (the defaults
/// follow the method: Table 1's column of that method, io/schema.cpp table1_gains).
std::string defaulted_gains_note(const RunConfig& cfg) {
  std::vector<std::string> keys;
  for (const std::string& k : cfg.defaulted) {
    if (k.rfind("gains.", 0) == 0) keys.push_back(k);
  }
  if (keys.empty()) return {};
  std::size_t all = 0;
  for (const ConfigKey& k : config_keys()) {
    all += k.name.starts_with("gains.") && k.alias_of.empty() && applies(k, cfg) ? 1 : 0;
  }
  // No gain given: the four that the methods' columns differ in; metrics.json has every one.
  const bool none_given = keys.size() >= all;
  if (none_given) keys = {"gains.a", "gains.b", "gains.iota", "gains.r"};
  std::string list;
  for (const std::string& k : keys) {
    const ConfigKey* key = find_key(k, cfg);
    if (key == nullptr || key->get == nullptr) continue;
    list += fmt::format("{}{} = {}", list.empty() ? "" : ", ", k.substr(6),
                        to_json(key->get(cfg)).dump());
  }
  return fmt::format("  gains {}from Table 1's {} column: {}{}\n",
                     none_given ? "(none given) " : "not in the configuration, ",
                     to_string(cfg.controller.method), list,
                     none_given ? ", ... (every gain in metrics.json \"run\")" : "");
}
/// The indexes simulate's summary prints, by name (metrics/metric_table.hpp), and how a joint's
/// line says when e1 settled.
constexpr auto kSummaryMetrics =
    metrics_named({"ISV_u", "IAE_e1", "IAE_e2", "IAE_xtilde1", "IAE_Z"});
constexpr const MetricDef* kE1Settles = metrics_named({"conv_e1"})[0];
/// "  ISV_u = 756.92  IAE_e1 = 0.14208 ..." (6 significant digits).
std::string summary_indexes(const Metrics& m) {
  std::string s;
  for (const MetricDef* d : kSummaryMetrics) {
    s += fmt::format("  {} = {:.6g}", d->name, d->get(m).value());
  }
  return s;
}
/// "  warning: MESSAGE" per warning of the run (metrics.json "warnings" has them in full).
std::string warning_lines(const SimStatus& st) {
  std::string s;
  for (const RunWarning& w : st.warnings) s += fmt::format("  warning: {}\n", w.message);
  return s;
}
/// plant.model = "two-link": one controller per joint; per-joint columns, metrics and folders.
int simulate_multi_joint(const RunConfig& cfg, const std::string& out) {
  const MultiRunOutput r = run_multi(cfg, &cli_stop());
  if (r.sim.status.interrupted()) throw Interrupted(cli_stop().signal());
  write_multi_run(out, cfg, r, &cli_stop());
  const std::string plant = cfg.plant_kind == PlantKind::kUrdf
                                ? fmt::format("URDF robot {}", cfg.urdf.file)
                                : std::string("two-link arm");
  fmt::print("{} per joint ({} derivatives{}), {}, {} joints, h = {:g} s: {}\n",
             to_string(cfg.controller.method), to_string(cfg.controller.derivatives),
             cfg.controller.derivatives == DerivativeSource::kOracle ? ", ORACLE DIAGNOSTIC" : "",
             plant, r.metrics.size(), cfg.sim.step, status_with_warnings(r.sim.status));
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    const Metrics& m = r.metrics[i];
    const std::optional<double> settles = kE1Settles->get(m);
    fmt::print("  joint {}: t_f = {:g} s{}  e1 settles at {}\n", i + 1, m.t_final,
               summary_indexes(m), settles ? fmt::format("{:.3f} s", *settles) : "never");
  }
  fmt::print("{}", warning_lines(r.sim.status));
  fmt::print("  wrote {0}/timeseries.csv, {0}/metrics.json, {1}{0}/joint1..{2}/\n", out,
             cfg.plant_kind == PlantKind::kUrdf ? fmt::format("{}/links.csv, ", out) : "",
             r.metrics.size());
  if (!r.sim.status.ok()) {
    std::cerr << fmt::format(
        "fxsmc: {}; the time series up to then is kept and metrics.json says \"status\": "
        "\"{}\", \"partial\": true\n",
        stop_message(cfg, r.sim.status), r.sim.status.word());
    return kExitStopped;
  }
  return kExitOk;
}
}  // namespace

Command add_simulate(CLI::App& app) {
  auto a = std::make_shared<ConfigArgs>();
  auto out = std::make_shared<std::string>();
  auto mat = std::make_shared<bool>(false);
  auto force = std::make_shared<bool>(false);
  auto engine = std::make_shared<std::string>("scalar");
  CLI::App* sub = app.add_subcommand(
      "simulate", "Run one configuration; write timeseries.csv and metrics.json");
  add_config_args(sub, *a);
  sub->add_option("--out", *out, "Output folder")->required();
  sub->add_flag("--mat", *mat, "Also write timeseries.mat (MATLAB; same as output.mat = true)");
  sub->add_flag("--force", *force,
                "Replace the files of a non-empty output folder (an earlier output included)");
  sub->add_option("--engine", *engine,
                  "scalar: the reference engine (default); simd: the single-run SIMD engine, the "
                  "laws' powers in SIMD lanes (one joint, continuous mode; docs/performance.md)")
      ->check(CLI::IsMember({"scalar", "simd"}));
  return {
      sub, [a, out, mat, force, engine] {
        RunConfig cfg = load_config(a->config, a->sets);
        if (*mat) cfg.output.mat = true;
        const EngineKind ek = *engine == "simd" ? EngineKind::kSimd : EngineKind::kScalar;
        if (ek == EngineKind::kSimd) {
          if (const std::string why = onerun_mismatch(cfg); !why.empty()) {
            throw ConfigError({Violation{"--engine", "simd", why + "; use --engine scalar", ""}});
          }
        }
        prepare_output_dir(*out, *force);  // io/output.hpp: refuse foreign folders, mark ours
        if (is_multi_joint(cfg)) return simulate_multi_joint(cfg, *out);
        const RunOutput r = run_to_folder(cfg, *out, &cli_stop(), ek);
        if (r.sim.status.interrupted()) throw Interrupted(cli_stop().signal());
        const Metrics& m = r.metrics;
        fmt::print(
            "{} ({} derivatives{}), t_f = {:g} s, h = {:g} s: {}\n",
            to_string(cfg.controller.method), to_string(cfg.controller.derivatives),
            cfg.controller.derivatives == DerivativeSource::kOracle ? ", ORACLE DIAGNOSTIC" : "",
            m.t_final, cfg.sim.step, status_with_warnings(r.sim.status));
        fmt::print(
            "{}{}\n", summary_indexes(m),
            ek == EngineKind::kScalar ? "" : fmt::format("  engine {}", onerun_engine_note(ek)));
        fmt::print("{}", warning_lines(r.sim.status));
        fmt::print("{}", defaulted_gains_note(cfg));
        if (const std::string note = model_error_note(cfg); !note.empty()) {
          fmt::print("  {}\n", note);
        }
        fmt::print("  wrote {}/timeseries.csv, {}/metrics.json{}\n", *out, *out,
                   cfg.output.mat ? fmt::format(", {}/timeseries.mat", *out) : "");
        if (!r.sim.status.ok()) {
          std::cerr << fmt::format(
              "fxsmc: {}; the time series up to then is kept{} and every metric is partial "
              "(t <= {:g} s, metrics.json \"status\": \"{}\", \"partial\": true)\n",
              stop_message(cfg, r.sim.status),
              r.sim.status.diverged() ? " (its status column marks the bad last row)" : "",
              m.t_final, r.sim.status.word());
          return kExitStopped;
        }
        return kExitOk;
      }};
}

Command add_bounds(CLI::App& app) {
  auto a = std::make_shared<ConfigArgs>();
  CLI::App* sub =
      app.add_subcommand("bounds", "Print the settling-time bounds T1, T2, T and their parts");
  add_config_args(sub, *a);
  return {sub, [a] {
            const RunConfig cfg = load_config(a->config, a->sets);
            fmt::print("{}", format_bounds(
                                 cfg, compute_bounds(cfg.controller.method, cfg.controller.gains)));
            return kExitOk;
          }};
}

Command add_validate(CLI::App& app) {
  auto a = std::make_shared<ConfigArgs>();
  CLI::App* sub =
      app.add_subcommand("validate", "Check a configuration and explain every violation");
  add_config_args(sub, *a);
  return {sub, [a] {
            const RunConfig cfg = load_config(a->config, a->sets);
            fmt::print("{}: valid ({}, {} derivatives, {}, h = {:g} s, t_f = {:g} s)\n", a->config,
                       to_string(cfg.controller.method), to_string(cfg.controller.derivatives),
                       to_string(cfg.sim.integrator), cfg.sim.step, cfg.sim.t_final);
            // Values derived from the plant's stated bounds (issue 30), with their source.
            for (const DerivedValue& d : cfg.derived) {
              fmt::print("  {} = {:.6g}, derived: {}\n", d.key, d.value, d.from);
            }
            return kExitOk;
          }};
}

Command add_config_reference(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "config-reference", "Print the reference of every configuration key (docs/config.md)");
  auto json = std::make_shared<bool>(false);
  sub->add_flag("--json", *json,
                "The key table as JSON (name, type, rule, choices, explore interval...), as the "
                "browser page reads it from the WebAssembly module");
  return {sub, [json] {
            if (*json) {
              fmt::print("{}\n", schema_json().dump(2));
            } else {
              fmt::print("{}", config_reference_markdown());
            }
            return kExitOk;
          }};
}

int run_version() {
#if defined(__clang__)
  const std::string compiler = fmt::format("clang {}", __clang_version__);
#elif defined(__GNUC__)
  const std::string compiler = fmt::format("GCC {}", __VERSION__);
#else
  const std::string compiler = "unknown";
#endif
  // The batch engine's kernels (study/batch.hpp) are compiled per instruction set and chosen at
  // run time; everything else is built for the target named here from its predefined macros.
#if defined(__AVX512F__)
  const char* isa = "AVX-512";
#elif defined(__AVX2__)
  const char* isa = "AVX2";
#elif defined(__AVX__)
  const char* isa = "AVX";
#elif defined(__SSE4_2__)
  const char* isa = "SSE4.2";
#elif defined(__SSE2__)
  const char* isa = "SSE2";
#elif defined(__ARM_NEON)
  const char* isa = "NEON";
#else
  const char* isa = "none";
#endif
  fmt::print("fxsmc {}\n", FXSMC_VERSION);
  fmt::print("  build type:       {}\n",
             std::string(FXSMC_BUILD_TYPE).empty() ? "(none)" : FXSMC_BUILD_TYPE);
  fmt::print("  MPI (sweep/tune): {}\n", FXSMC_WITH_MPI_BUILD ? "yes" : "no");
  fmt::print("  Python bindings:  {}\n",
             FXSMC_WITH_PYTHON_BUILD ? "yes (built with the CLI)" : "no");
#if defined(__x86_64__) || defined(_M_X64)
  const char* kernels = "sse2, avx2, avx512 (chosen at run time)";
#else
  const char* kernels = "none on this architecture (batches run on the scalar engine)";
#endif
  fmt::print("  SIMD batches:     kernels {}; this CPU: {}; the rest built for: {}\n", kernels,
             to_string(detected_simd_level()), isa);
  // The optional back-ends (core/module.hpp): found here, loaded only by the runs that use them.
  for (const auto& [label, name, what] :
       {std::tuple{"URDF module:", "fxsmc_urdf", "DART, for plant.model = \"urdf\""},
        std::tuple{"tune module:", "fxsmc_pagmo", "pagmo2, for fxsmc tune"}}) {
    std::string looked;
    const std::string at = detail::find_module(name, looked);
    fmt::print("  {:<18}{}\n", label,
               at.empty() ? fmt::format("not found (looked in: {})", looked)
                          : fmt::format("{} ({})", at, what));
  }
  fmt::print("  compiler:         {}\n", compiler);
  return kExitOk;
}

Command add_version(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "version", "Print the version, build type and the features compiled in (= --version)");
  return {sub, [] { return run_version(); }};
}

}  // namespace fxsmc::cli
