/// @file
/// The float controller against the double one (issue 32, `fxsmc export --scalar float`): the
/// run of a sampled configuration twice through the one builder (with_system) and the engine,
/// once with the double SampledController in the loop and once with the float one (the exported
/// firmware's: BasicSampledController<BasicManipulatorModel<float>, Ref, float>; other plants'
/// models through RoundedModel, sim/sampled.hpp), each in its own closed loop; the plant, the
/// sensor's noise stream, the log and the metrics stay double in both. Both are closed-loop
/// trajectories (the float rounding is fed back and the sampled sign() switching amplifies it),
/// so next to the input difference the tracking error of each loop is reported.
#pragma once

#include <string>

#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/run_result.hpp"
#include "fxsmc/study/system.hpp"

namespace fxsmc {

/// The float loop against the double loop of one configuration.
struct FloatCheck {
  double max_du_rel{0.0};     ///< max_k |u_float - u_double| / max_k |u_double|
  double max_du{0.0};         ///< max_k |u_float - u_double| (applied u), N m
  double max_u{0.0};          ///< max_k |u_double|, N m
  double iae_e1_double{0.0};  ///< IAE_e1 of eq. (29), the double loop (its run's metric)
  double iae_e1_float{0.0};   ///< the same, the float loop
  double max_e1_double{0.0};  ///< max |e1| for t >= metrics.steady_from, the double loop, rad
  double max_e1_float{0.0};   ///< the same, the float loop
  double max_abs_de1{0.0};    ///< max_k |e1_float - e1_double| over the run, rad
  long samples{0};            ///< the samples compared (both loops' good samples)
  bool double_diverged{false};
  bool float_diverged{false};  ///< the float loop stopped early (status of its run)
  std::string note;            ///< how each run ended when one stopped early, else ""
};

/// The comparison of the two outcomes (each run with its samples logged).
[[nodiscard]] FloatCheck compare_float_runs(const RunConfig& cfg, const RunOutcome& dbl,
                                            const RunOutcome& flt);

/// The run of cfg around `plant` with the controller in CV (double or float): with_system<..., CV>
/// driven into the logging sinks.
template <class CV, Plant P>
[[nodiscard]] RunOutcome run_controller_in(const P& plant, const RunConfig& cfg) {
  RunOutcome o;
  with_system<NativePowers, CV>(plant, cfg, [&](auto& sys, const auto& x0) {
    drive_into(sys, x0, cfg, RunRequest{true, false}, nullptr, o);
  });
  return o;
}

/// check_float_controller with `plant` in place of the configuration's (any single-joint Plant:
/// a C++ or Python plant's model is evaluated in double and rounded to float, RoundedModel).
template <Plant P>
[[nodiscard]] FloatCheck check_float_controller_with(const P& plant, const RunConfig& cfg) {
  return compare_float_runs(cfg, run_controller_in<double>(plant, cfg),
                            run_controller_in<float>(plant, cfg));
}

/// The double and the float controller each in the closed loop of cfg (sampled mode, one joint:
/// plant.model = "manipulator" or "expression"); throws std::invalid_argument otherwise.
[[nodiscard]] FloatCheck check_float_controller(const RunConfig& cfg);

}  // namespace fxsmc
