/// @file
/// Run configuration: TOML file (+ --set overrides) -> validated RunConfig. Every rule is checked
/// at load; all violations are reported together, each naming file, key, value and rule.
#pragma once

#include <string>
#include <vector>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/plant/reference.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

/// eq. (34); x̂11(0) and u1(0) are not given by the paper (docs/interpretation.md#8).
struct InitialConditions {
  double x1{2.0};      ///< rad
  double x2{-1.0};     ///< rad/s
  double xhat1{0.0};
  double xhat2{0.0};
  double h{0.0};
  double xhat11{0.0};  ///< defaults to xhat2 (x̂11 estimates x2: sigma = x̂11 - x1')
  double u1{0.0};
};

struct OutputSettings {
  int decimation{1};  ///< write every n-th sample to timeseries.csv (metrics use all samples)
  bool mat{false};    ///< also write timeseries.mat (same columns and samples as the CSV)
};

struct RunConfig {
  std::string source;  ///< file the configuration came from
  ControllerConfig controller{};
  ManipulatorParams plant{};
  SinusoidReference reference{};
  SimSettings sim{};
  InitialConditions initial{};
  MetricsSettings metrics{};
  OutputSettings output{};
  /// Issue 8: the robust differentiator, the x1 sensor and the actuator (all ideal by default).
  LoopExtras extras{};
};

/// Loads `path`, applies `overrides` ("key=value", value in TOML syntax), validates.
/// Throws ConfigError (every violation) on bad input; messages start with the file name.
[[nodiscard]] RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from TOML text (tests, fuzzing). `name` labels the messages.
[[nodiscard]] RunConfig parse_config(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides = {});

/// Validation of a programmatically built configuration (the same rules as the loader).
void validate(const RunConfig& cfg);

/// The initial closed-loop state of eq. (34).
[[nodiscard]] State initial_state(const RunConfig& cfg);

}  // namespace fxsmc
