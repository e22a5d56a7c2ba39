// The WebAssembly module of the browser page (web/API.md): the library's schema, configuration
// reader and run path (study/run.hpp run(), io/output.hpp run_json()) behind four functions that
// take and return JSON text. Nothing here simulates, validates or names a key: the page sees
// exactly what `fxsmc simulate CONFIG --set ...` would.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <chrono>
#include <cstddef>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/sim/signals.hpp"
#include "fxsmc/study/run.hpp"

namespace {

using nlohmann::json;

json error_json(const std::vector<fxsmc::Violation>& v) {
  json errors = json::array();
  for (const fxsmc::Violation& x : v) {
    errors.push_back(
        {{"key", x.key}, {"value", x.value}, {"rule", x.rule}, {"message", x.message()}});
  }
  return {{"ok", false}, {"errors", errors}};
}

json error_json(const std::exception& e) {
  return error_json({fxsmc::Violation{.key = "(run)", .value = "", .rule = e.what(), .where = ""}});
}

/// The overrides argument: a JSON array of "key=value" strings (the CLI's --set).
std::vector<std::string> overrides_of(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  std::vector<std::string> out;
  if (!j.is_array()) {
    throw fxsmc::ConfigError(
        {fxsmc::Violation{.key = "(overrides)",
                          .value = text,
                          .rule = "must be a JSON array of \"key=value\" strings",
                          .where = ""}});
  }
  for (const json& e : j) {
    if (!e.is_string()) {
      throw fxsmc::ConfigError({fxsmc::Violation{.key = "(overrides)",
                                                 .value = e.dump(),
                                                 .rule = "must be a \"key=value\" string",
                                                 .where = ""}});
    }
    out.push_back(e.get<std::string>());
  }
  return out;
}

/// The configuration of (toml, name, overrides); `text` receives it as TOML. Multi-joint plants
/// are refused: the page draws one joint.
fxsmc::RunConfig configuration(const std::string& toml, const std::string& name,
                               const std::string& overrides, std::string& text) {
  fxsmc::RunConfig cfg = fxsmc::parse_config(toml, name, overrides_of(overrides), text);
  if (fxsmc::is_multi_joint(cfg)) {
    throw fxsmc::ConfigError({fxsmc::Violation{
        .key = "plant.model",
        .value = "\"" + std::string(fxsmc::to_string(cfg.plant_kind)) + "\"",
        .rule = "is not offered by the browser page, which draws single-joint plants (run it "
                "with fxsmc simulate)",
        .where = name}});
  }
  return cfg;
}

/// The last run's time series (trace() reads it).
std::vector<fxsmc::Signals>& last_log() {
  static std::vector<fxsmc::Signals> log;
  return log;
}

std::string schema() {
  json metrics = json::array();
  for (const fxsmc::MetricDef& d : fxsmc::kMetricTable) {
    static constexpr const char* kKinds[] = {"time", "integral", "convergence", "chattering"};
    metrics.push_back({{"name", d.name},
                       {"json", d.json},
                       {"kind", kKinds[static_cast<int>(d.kind)]},
                       {"equation", d.equation},
                       {"unit", d.unit},
                       {"label", d.label},
                       {"table2_row", d.table2_row}});
  }
  json units = json::object();
  for (const fxsmc::SignalColumn& c : fxsmc::kSignalColumns) units[std::string(c.name)] = c.unit;
  const auto methods = fxsmc::enum_choices<fxsmc::Method>();
  return json{{"version", FXSMC_VERSION},
              {"keys", fxsmc::schema_json()},
              {"metrics", metrics},
              {"signals", fxsmc::timeseries_columns()},
              {"signal_units", units},
              {"methods", std::vector<std::string_view>(methods.begin(), methods.end())}}
      .dump();
}

std::string resolve(const std::string& toml, const std::string& name,
                    const std::string& overrides) {
  try {
    std::string text;
    const fxsmc::RunConfig cfg = configuration(toml, name, overrides, text);
    std::string head = "# Saved by the fxsmc browser page (fxsmc " FXSMC_VERSION "): " + name;
    for (const std::string& o : overrides_of(overrides)) head += "\n#   --set " + o;
    return json{{"ok", true},
                {"config", fxsmc::config_echo(cfg)},
                {"toml", head + "\n" + text},
                {"defaulted", cfg.defaulted}}
        .dump();
  } catch (const fxsmc::ConfigError& e) {
    return error_json(e.violations()).dump();
  } catch (const std::exception& e) {
    return error_json(e).dump();
  }
}

/// engine: "scalar" or "simd" (the single-run SIMD engine; without SIMD in this build it runs
/// the scalar engine, and metrics.engine says so).
std::string simulate(const std::string& toml, const std::string& name, const std::string& overrides,
                     const std::string& engine) {
  try {
    std::string text;
    const fxsmc::RunConfig cfg = configuration(toml, name, overrides, text);
    const fxsmc::EngineKind ek =
        engine == "simd" ? fxsmc::EngineKind::kSimd : fxsmc::EngineKind::kScalar;
    const auto start = std::chrono::steady_clock::now();
    fxsmc::RunOutput out = fxsmc::run(cfg, nullptr, ek);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    json m = fxsmc::run_json(cfg, out);
    if (ek != fxsmc::EngineKind::kScalar) m["engine"] = fxsmc::onerun_engine_note(ek);
    json run = m["run"];
    m.erase("run");
    last_log() = std::move(out.sim.log);
    return json{
        {"ok", true}, {"metrics", m}, {"run", run}, {"n", last_log().size()}, {"elapsed_ms", ms}}
        .dump();
  } catch (const fxsmc::ConfigError& e) {
    last_log().clear();
    return error_json(e.violations()).dump();
  } catch (const std::exception& e) {
    last_log().clear();
    return error_json(e).dump();
  }
}

/// Column `signal` of the last run (a view into the module's memory, valid until the next call).
emscripten::val trace(const std::string& signal) {
  static std::vector<double> column;
  column.clear();
  for (const fxsmc::SignalColumn& c : fxsmc::kSignalColumns) {
    if (c.name != signal) continue;
    column.reserve(last_log().size());
    for (const fxsmc::Signals& s : last_log()) column.push_back(s.*c.member);
    return emscripten::val(emscripten::typed_memory_view(column.size(), column.data()));
  }
  return emscripten::val::null();
}

}  // namespace

EMSCRIPTEN_BINDINGS(fxsmc) {
  emscripten::function("schema", &schema);
  emscripten::function("resolve", &resolve);
  emscripten::function("simulate", &simulate);
  emscripten::function("trace", &trace);
}
