/// @file
/// What stands between the plant and the controller on hardware: the x1 sensor (additive noise,
/// encoder quantisation, a measurement delay of whole samples) and the actuator (saturation).
/// All off by default. Simulator side: the controller only ever receives the sensor's output.
///
/// Sensor model at each sample k (x1 true):  y_k = Q(x1_k + n_k), delivered at sample k + D
///   n_k: "gaussian" N(0, noise_std^2) or "uniform" U[-noise_bound, noise_bound] ("none": 0);
///   Q(x) = q round(x / q), q = 2 pi / counts_per_rev (counts_per_rev = 0: Q = identity);
///   D = delay_samples (before D samples exist, the first measurement is repeated).
/// The noise is drawn from std::mt19937_64 seeded with `seed` (the engine's output sequence is
/// fixed by the C++ standard); Gaussian samples by Box-Muller, written here so the sequence is the
/// same with every standard library.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <string_view>

#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/error.hpp"

namespace fxsmc {

enum class NoiseKind { kNone, kGaussian, kUniform };

FXSMC_ENUM_NAMES(NoiseKind, {NoiseKind::kNone, "none"}, {NoiseKind::kGaussian, "gaussian"},
                 {NoiseKind::kUniform, "uniform"});
[[nodiscard]] inline bool parse_noise_kind(std::string_view s, NoiseKind& out) noexcept {
  return parse_enum(s, out);
}

inline constexpr int kMaxDelaySamples = 16;

/// [measurement]
struct MeasurementParams {
  NoiseKind noise{NoiseKind::kNone};
  double noise_std{0.0};    ///< rad (gaussian)
  double noise_bound{0.0};  ///< rad (uniform)
  std::uint64_t seed{1};
  long counts_per_rev{0};  ///< encoder counts per revolution; 0 = no quantisation
  int delay_samples{0};    ///< whole samples, 0..kMaxDelaySamples
  /// True when the sensor is not the identity (then, in continuous mode, the controller sees the
  /// per-step held measurement instead of the stage values of x1).
  [[nodiscard]] bool active() const noexcept {
    return noise != NoiseKind::kNone || counts_per_rev != 0 || delay_samples != 0;
  }
};

/// [actuator]: |u| <= u_max; u_max = 0 means no saturation.
struct ActuatorParams {
  double u_max{0.0};        ///< N m
  bool anti_windup{false};  ///< tell the laws about u_max (ControllerConfig::u_limit)
  [[nodiscard]] double apply(double u) const noexcept {
    return u_max > 0.0 ? std::clamp(u, -u_max, u_max) : u;
  }
};

/// Joint i's (0-based) sensor of a multi-joint plant: the same model, its own noise stream
/// (seed + i).
[[nodiscard]] inline MeasurementParams joint_measurement(const MeasurementParams& m,
                                                         int i) noexcept {
  MeasurementParams p = m;
  p.seed = m.seed + static_cast<std::uint64_t>(i);
  return p;
}

void validate(const MeasurementParams& p, Validator& v);
void validate(const ActuatorParams& p, Validator& v);

/// The x1 sensor. sample() is noexcept and allocation-free.
class Sensor {
 public:
  explicit Sensor(const MeasurementParams& p)
      : p_(p),
        rng_(p.seed),
        quantum_(p.counts_per_rev > 0
                     ? 2.0 * std::numbers::pi / static_cast<double>(p.counts_per_rev)
                     : 0.0) {}

  /// The measurement delivered at this sample, from the true x1 at this sample.
  [[nodiscard]] double sample(double x1_true) noexcept {
    double y = x1_true + noise();
    if (quantum_ > 0.0) y = quantum_ * std::round(y / quantum_);
    if (p_.delay_samples == 0) return y;
    if (count_ == 0) buf_.fill(y);  // start-up: repeat the first measurement
    const auto d = static_cast<std::size_t>(p_.delay_samples);
    buf_[head_] = y;
    const std::size_t out = (head_ + kMaxDelaySamples + 1 - d) % (kMaxDelaySamples + 1);
    head_ = (head_ + 1) % (kMaxDelaySamples + 1);
    ++count_;
    return buf_[out];
  }
  [[nodiscard]] const MeasurementParams& params() const noexcept { return p_; }

 private:
  /// Uniform in (0, 1) from the top 53 bits of one engine output.
  double unit() noexcept { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }
  double noise() noexcept {
    switch (p_.noise) {
      case NoiseKind::kNone:
        return 0.0;
      case NoiseKind::kUniform:
        return p_.noise_bound * (2.0 * unit() - 1.0);
      case NoiseKind::kGaussian: {
        if (have_spare_) {
          have_spare_ = false;
          return p_.noise_std * spare_;
        }
        const double r = std::sqrt(-2.0 * std::log(unit()));  // Box-Muller
        const double th = 2.0 * std::numbers::pi * unit();
        spare_ = r * std::sin(th);
        have_spare_ = true;
        return p_.noise_std * r * std::cos(th);
      }
    }
    return 0.0;
  }

  MeasurementParams p_;
  std::mt19937_64 rng_;
  double quantum_;
  double spare_{0.0};
  bool have_spare_{false};
  std::array<double, kMaxDelaySamples + 1> buf_{};
  std::size_t head_{0};
  long count_{0};
};

}  // namespace fxsmc
