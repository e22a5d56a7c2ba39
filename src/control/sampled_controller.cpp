#include "fxsmc/control/sampled_controller.hpp"

#include <fmt/format.h>

namespace fxsmc {

void validate(const SampledControllerConfig& c, Validator& v) {
  validate(c.controller.gains, v, "gains");
  v.require(c.sample_time > 0.0 && std::isfinite(c.sample_time), "simulation.sample_time",
            c.sample_time, "must be a positive number of seconds");
  if (c.controller.derivatives == DerivativeSource::kOracle) {
    v.fail("simulation.derivatives", "\"oracle\"",
           "is not allowed for the sampled controller (the oracle reads the true x2 and d)");
  }
  if (c.controller.derivatives == DerivativeSource::kLevant) {
    validate_controller_levant(c.levant, v);
  }
  if (c.controller.derivatives == DerivativeSource::kKnownInput) {
    validate(c.known_input, c.sample_time, v);
  }
  for (int i = 0; i < kNCtrl; ++i) {
    v.require(std::isfinite(c.initial[i]), fmt::format("initial controller state [{}]", i),
              c.initial[i], "must be finite");
  }
}

void check(const SampledControllerConfig& c) {
  Validator v;
  validate(c, v);
  v.throw_if_any();
}

}  // namespace fxsmc
