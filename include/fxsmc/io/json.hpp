/// @file
/// The JSON values behind fxsmc's outputs, for the code in this repository (apps/, python/,
/// web/wasm, the study layer, tests). Not installed: the installed headers name no JSON
/// library (nlohmann is a private dependency of the library); they offer the text forms
/// (run_json_text, schema_json_text).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/metrics/run_result.hpp"

namespace fxsmc {

/// metrics.json's indexes: every row of M's table (metrics/metric_table.hpp; kMetricTable for
/// Metrics) that has a metrics.json path, nested by '/', and "partial".
template <MetricValues M>
[[nodiscard]] nlohmann::json metrics_json(const M& m) {
  nlohmann::json j;
  for (const auto& d : MetricTableOf<M>::rows) {
    if (d.json.empty()) continue;
    const std::optional<double> v = d.get(m);
    std::string path(1, '/');
    path += d.json;
    j[nlohmann::json::json_pointer(path)] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  j["partial"] = m.partial;  // true: the run stopped early; every index covers [t0, t_final] only
  return j;
}
[[nodiscard]] nlohmann::json bounds_json(const Bounds& b);

/// metrics.json: the Table 2 keys at top level, convergence, bounds, chattering, status, run
/// settings.
[[nodiscard]] nlohmann::json run_json(const RunConfig& cfg, const RunOutput& out);

/// The value as JSON (numbers, booleans, strings, arrays; [constants] as an object).
[[nodiscard]] nlohmann::json to_json(const KeyValue& v);
/// The configuration echo: every key that applies to `c`, nested by section, with its value.
[[nodiscard]] nlohmann::json config_echo(const RunConfig& c);
/// The key table as JSON for programs (the browser page, `fxsmc config-reference --json`): every
/// key with its type, length, scope, unit, rule, help, choices, follows, required, alias_of and
/// explore interval.
[[nodiscard]] nlohmann::json schema_json();
}  // namespace fxsmc
