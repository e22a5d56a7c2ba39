// The deployable controller (include/fxsmc/control/sampled_controller.hpp) from Python:
// u = ctrl.update(t, x1) at the configured sample time, for the built-in manipulator model and
// the paper's reference (the same object `simulation.controller_mode = "sampled"` runs).
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "bindings.hpp"
#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/study/system.hpp"

namespace fxsmc::py_bind {
namespace {

using Ctrl = SampledController<ManipulatorModel, SinusoidReference>;

constexpr const char* kWhere = "fxsmc.Controller";

Ctrl make_controller(const Config& c, const py::object& sample_time) {
  const RunConfig& rc = c.run_config();
  std::vector<Violation> unsupported;
  const auto refuse_plant = [&] {
    unsupported.push_back({"plant.model", fmt::format("\"{}\"", to_string(rc.plant_kind)),
                           "is not supported by fxsmc.Controller (it runs plant.model = "
                           "\"manipulator\" with reference.model = \"paper\"; use the C++ "
                           "SampledController for other plants)",
                           rc.source});
  };
  // The controller's nominal model from the plant the one builder makes of the configuration
  // (study/system.hpp visit_plant): the manipulator's model is the only one this class holds.
  std::optional<ManipulatorModel> model;
  visit_plant(
      rc,
      [&](const auto& plant) {
        if constexpr (std::is_same_v<std::decay_t<decltype(plant)>, Manipulator>) {
          model = plant.model();
        } else {
          refuse_plant();
        }
      },
      refuse_plant);
  if (rc.reference_kind != ReferenceKind::kPaper) {
    unsupported.push_back({"reference.model", fmt::format("\"{}\"", to_string(rc.reference_kind)),
                           "is not supported by fxsmc.Controller (it runs reference.model = "
                           "\"paper\"; use the C++ SampledController for other references)",
                           rc.source});
  }
  if (!unsupported.empty()) throw ConfigError(std::move(unsupported));
  SampledControllerConfig s;
  s.controller = rc.controller;
  const bool given = !sample_time.is_none();
  // None: the configuration's period (simulation.sample_time; its 0 means simulation.step).
  s.sample_time = given ? real_arg(sample_time, kWhere, "sample_time")
                        : (rc.sim.sample_time > 0.0 ? rc.sim.sample_time : rc.sim.step);
  s.levant = rc.extras.levant;
  s.known_input = rc.extras.known_input;
  s.switching = rc.sim.switching;
  s.initial = ctrl_part(initial_state(rc));
  try {
    return {s, *model, rc.reference};
  } catch (const ConfigError& e) {
    // SampledController's own rules (control/sampled_controller.cpp); a sample time given here
    // is the argument, not the configuration's key.
    std::vector<Violation> vs = e.violations();
    for (Violation& v : vs) {
      if (given && v.key == "simulation.sample_time") {
        v.key = "sample_time";
        v.where = kWhere;
      } else if (v.where.empty()) {
        v.where = rc.source;
      }
    }
    throw ConfigError(std::move(vs));
  }
}

/// A finite real number argument of update().
double sample_arg(const py::handle& value, const char* name) {
  const double x = real_arg(value, "fxsmc.Controller.update", name);
  if (!std::isfinite(x)) {
    raise_argument_error("fxsmc.Controller.update", name, value, "must be a finite number", false);
  }
  return x;
}

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<Ctrl>(m, "Controller", R"doc(
Controller(config, sample_time=None)

The deployable observer-based controller of one method (FFSMC / FTSMC / OFSMC), stepped as
u = ctrl.update(t, x1) every sample_time seconds. config: a fxsmc.Config or the path of a TOML
file (plant.model = "manipulator", reference.model = "paper"). sample_time: a positive number of
seconds; None takes the configuration's (simulation.sample_time, whose 0 means simulation.step).
It sees the measured x1 only; its internal states are integrated by forward Euler at the sample
time (docs/robustness.md). Invalid parameters raise fxsmc.ConfigError with the CLI's messages.
)doc")
      .def(py::init([](const py::object& config, const py::object& sample_time) {
             return make_controller(config_arg(config, {}, kWhere), sample_time);
           }),
           py::arg("config"), py::arg("sample_time") = py::none())
      .def(
          "update",
          [](Ctrl& c, const py::object& t, const py::object& x1) {
            return c.update(sample_arg(t, "t"), sample_arg(x1, "x1"));
          },
          py::arg("t"), py::arg("x1"),
          "One sample: time t (s) and measured x1 (rad) -> control u (N m), to hold until t + Ts.")
      .def_property_readonly(
          "last",
          [](const Ctrl& c) {
            const ControlSignals& s = c.last();
            return py::dict(py::arg("u") = s.u, py::arg("dhat") = s.dhat, py::arg("s1") = s.s1,
                            py::arg("s2") = s.s2, py::arg("sigma") = s.sigma, py::arg("xi") = s.xi,
                            py::arg("Z") = s.Z, py::arg("e1") = s.e1);
          },
          "Signals of the last update (u, dhat, s1, s2, sigma, xi, Z, e1).")
      .def_property_readonly(
          "sample_time", [](const Ctrl& c) { return c.config().sample_time; }, "Ts in s.");
}

}  // namespace fxsmc::py_bind
