#include "fxsmc/sim/measurement.hpp"

#include <fmt/format.h>

namespace fxsmc {

void validate(const MeasurementParams& p, Validator& v) {
  v.require(p.noise_std >= 0.0, "measurement.noise_std", p.noise_std, "must be non-negative (rad)");
  v.require(p.noise_bound >= 0.0, "measurement.noise_bound", p.noise_bound,
            "must be non-negative (rad)");
  if (p.noise == NoiseKind::kGaussian) {
    v.require(p.noise_std > 0.0, "measurement.noise_std", p.noise_std,
              "must be positive when measurement.noise = \"gaussian\"");
  }
  if (p.noise == NoiseKind::kUniform) {
    v.require(p.noise_bound > 0.0, "measurement.noise_bound", p.noise_bound,
              "must be positive when measurement.noise = \"uniform\"");
  }
  v.require_int(p.counts_per_rev >= 0, "measurement.counts_per_rev", p.counts_per_rev,
                "must be non-negative (0 = no quantisation)");
  v.require_int(p.delay_samples >= 0 && p.delay_samples <= kMaxDelaySamples,
                "measurement.delay_samples", p.delay_samples,
                fmt::format("must be between 0 and {}", kMaxDelaySamples));
}

void validate(const ActuatorParams& p, Validator& v) {
  v.require(p.u_max >= 0.0, "actuator.u_max", p.u_max, "must be non-negative (0 = no saturation)");
  if (p.anti_windup && !(p.u_max > 0.0)) {
    v.fail("actuator.anti_windup", "true",
           "needs a positive actuator.u_max (there is no limit to wind up against)");
  }
}

}  // namespace fxsmc
