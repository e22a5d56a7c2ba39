#include "fxsmc/study/float_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fxsmc {

FloatCheck compare_float_runs(const RunConfig& cfg, const RunOutcome& dbl, const RunOutcome& flt) {
  FloatCheck c;
  c.double_diverged = dbl.status.partial();
  c.float_diverged = flt.status.partial();
  if (c.double_diverged || c.float_diverged) {
    c.note = "double: " + dbl.status.describe() + "; float: " + flt.status.describe();
  }
  c.iae_e1_double = dbl.metrics.front().IAE_e1;
  c.iae_e1_float = flt.metrics.front().IAE_e1;
  const auto& ld = dbl.logs.front();
  const auto& lf = flt.logs.front();
  const double from = cfg.metrics.steady_from;
  for (const auto& s : ld) {
    if (s.t >= from) c.max_e1_double = std::max(c.max_e1_double, std::abs(s.e1));
  }
  for (const auto& s : lf) {
    if (s.t >= from) c.max_e1_float = std::max(c.max_e1_float, std::abs(s.e1));
  }
  const std::size_t n = std::min(ld.size(), lf.size());
  for (std::size_t k = 0; k < n; ++k) {
    c.max_u = std::max(c.max_u, std::abs(ld[k].u));
    c.max_du = std::max(c.max_du, std::abs(lf[k].u - ld[k].u));
    c.max_abs_de1 = std::max(c.max_abs_de1, std::abs(lf[k].e1 - ld[k].e1));
  }
  c.samples = static_cast<long>(n);
  c.max_du_rel = c.max_u > 0.0 ? c.max_du / c.max_u : c.max_du;
  return c;
}

FloatCheck check_float_controller(const RunConfig& cfg) {
  if (cfg.sim.mode != ControllerMode::kSampled) {
    throw std::invalid_argument(
        "check_float_controller: the float controller is the sampled one "
        "(simulation.controller_mode = \"sampled\")");
  }
  FloatCheck out;
  visit_plant(
      cfg,
      [&](const auto& plant) {
        using P = std::decay_t<decltype(plant)>;
        if constexpr (std::is_same_v<P, TwoLinkArm>) {
          throw std::invalid_argument("check_float_controller: one joint only (not \"two-link\")");
        } else {
          out = check_float_controller_with(plant, cfg);
        }
      },
      [] { throw std::invalid_argument("check_float_controller: one joint only (not \"urdf\")"); });
  return out;
}

}  // namespace fxsmc
