#include "fxsmc/control/params.hpp"

#include <fmt/format.h>
#include <cmath>

#include "fxsmc/core/error.hpp"

namespace fxsmc {

std::string gain_rule_text(GainRule r, long long arg) {
  switch (r) {
    case GainRule::kPositive:
      return "must be positive and finite";
    case GainRule::kOdd:
      return "must be odd (Remark 7)";
    case GainRule::kPBelowQ:
      return fmt::format("must satisfy 0 < p < q = {} (eq. 12)", arg);
    case GainRule::kNPositive:
      return "must be positive (0 < n < m < 2n, eq. 12)";
    case GainRule::kMBetween:
      return fmt::format("must satisfy 0 < n < m < 2n with n = {} (eq. 12)", arg);
    case GainRule::kBeta1:
      return "must satisfy 0 < beta1 < 1 (eq. 13)";
    case GainRule::kBeta2:
      return "must satisfy beta2 > 1 (eq. 13)";
    case GainRule::kEps:
      return "must satisfy 0 < singularity_eps < 1e-2";
  }
  return "";
}

void validate(const Gains& g, Validator& v, const std::string& prefix) {
  check_gains(g, [&](bool ok, GainField f, double value, GainRule rule, long long arg) {
    if (ok) return;
    const std::string key = f.index < 0 ? fmt::format("{}.{}", prefix, f.name)
                                        : fmt::format("{}.{}[{}]", prefix, f.name, f.index);
    const bool integer = rule == GainRule::kOdd || rule == GainRule::kPBelowQ ||
                         rule == GainRule::kNPositive || rule == GainRule::kMBetween;
    if (integer) {
      v.require_int(false, key, static_cast<long long>(value), gain_rule_text(rule, arg));
    } else {
      v.require(false, key, value, gain_rule_text(rule, arg));
    }
  });
}

}  // namespace fxsmc
