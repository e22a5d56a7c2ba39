// The deployable controller (include/fxsmc/control/sampled_controller.hpp) from Python:
// u = ctrl.update(t, x1) at the configured sample time, for every single-joint plant and reference
// the CLI takes (plant.model = "manipulator" / "expression", reference.model = "paper" /
// "expression"). The controller is the one `simulation.controller_mode = "sampled"` runs, taken
// from the system the one builder makes (study/system.hpp visit_plant + with_system); the
// binding only type-erases the few SampledController instantiations in a std::variant (one
// std::visit per update, no allocation, no virtual call in the controller).
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/plant/expression.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/system.hpp"

namespace fxsmc::py_bind {
namespace {

/// Every controller with_system builds for a single-joint plant in sampled mode.
using AnyCtrl = std::variant<SampledController<ManipulatorModel, SinusoidReference>,
                             SampledController<ManipulatorModel, ExpressionReference>,
                             SampledController<ExpressionModel, SinusoidReference>,
                             SampledController<ExpressionModel, ExpressionReference>>;

/// fxsmc.Controller: one of AnyCtrl, and the plant / reference models it was built for.
struct PyController {
  AnyCtrl ctrl;
  std::string plant_model, reference_model;
};

template <class T>
struct IsSampledSystem : std::false_type {};
template <class P, class R>
struct IsSampledSystem<SampledSystem<P, R>> : std::true_type {};

constexpr const char* kWhere = "fxsmc.Controller";

/// A ConfigError of SampledController's own rules (control/sampled_controller.cpp), relabelled:
/// a sample time given here is the argument, not the configuration's key.
[[noreturn]] void rethrow_relabelled(const ConfigError& e, const RunConfig& rc, bool given) {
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

PyController make_controller(const Config& c, const py::object& sample_time) {
  const RunConfig& rc = c.run_config();
  const auto refuse_plant = [&] {
    throw ConfigError({{"plant.model", fmt::format("\"{}\"", to_string(rc.plant_kind)),
                        "is not supported by fxsmc.Controller (it runs the single-joint plants "
                        "plant.model = \"manipulator\" and \"expression\"; a multi-joint "
                        "controller is not bound to Python yet: use the C++ "
                        "MultiSampledSystem / SampledController per joint)",
                        rc.source}});
  };
  // The sampled system of the configuration, built by the one builder as `fxsmc simulate` with
  // simulation.controller_mode = "sampled" builds it (its sample time: simulation.sample_time,
  // whose 0 means simulation.step); the controller is copied out of it.
  RunConfig sampled = rc;
  sampled.sim.mode = ControllerMode::kSampled;
  std::optional<AnyCtrl> ctrl;
  try {
    visit_plant(
        sampled,
        [&](const auto& plant) {
          using P = std::decay_t<decltype(plant)>;
          if constexpr (Plant<P>) {
            with_system(plant, sampled, [&](auto& sys, const auto& /*x0*/) {
              if constexpr (IsSampledSystem<std::decay_t<decltype(sys)>>::value) {
                ctrl.emplace(sys.controller());
              }
            });
          } else {
            refuse_plant();
          }
        },
        refuse_plant);
  } catch (const ConfigError& e) {
    rethrow_relabelled(e, rc, false);
  }
  if (!ctrl) throw std::logic_error("fxsmc.Controller: no sampled controller was built");
  if (!sample_time.is_none()) {
    // Another period than the configuration's: the same controller's configuration, model and
    // reference with Ts replaced.
    const double ts = real_arg(sample_time, kWhere, "sample_time");
    try {
      std::visit(
          [&](const auto& built) {
            using C = std::decay_t<decltype(built)>;
            SampledControllerConfig s = built.config();
            s.sample_time = ts;
            ctrl.emplace(std::in_place_type<C>, s, built.model(), built.reference());
          },
          AnyCtrl(*ctrl));
    } catch (const ConfigError& e) {
      rethrow_relabelled(e, rc, true);
    }
  }
  return {std::move(*ctrl), std::string(to_string(rc.plant_kind)),
          std::string(to_string(rc.reference_kind))};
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
  py::class_<PyController>(m, "Controller", R"doc(
Controller(config, sample_time=None)

The deployable observer-based controller of one method (FFSMC / FTSMC / OFSMC), stepped as
u = ctrl.update(t, x1) every sample_time seconds. config: a fxsmc.Config or the path of a TOML
file with a single-joint plant (plant.model = "manipulator" or "expression") and any reference
(reference.model = "paper" or "expression"); a multi-joint plant ("two-link", "urdf") is refused.
It is the controller `fxsmc simulate` runs with simulation.controller_mode = "sampled", built
the same way: fed that run's measured x1 at its sample times, it returns its u_cmd column to the
bit. sample_time: a positive number of seconds; None takes the configuration's
(simulation.sample_time, whose 0 means simulation.step). It sees the measured x1 only; its
internal states are integrated by forward Euler at the sample time (docs/robustness.md).
Invalid parameters raise fxsmc.ConfigError with the CLI's messages.
)doc")
      .def(py::init([](const py::object& config, const py::object& sample_time) {
             return make_controller(config_arg(config, {}, kWhere), sample_time);
           }),
           py::arg("config"), py::arg("sample_time") = py::none())
      .def(
          "update",
          [](PyController& c, const py::object& t, const py::object& x1) {
            const double tv = sample_arg(t, "t");
            const double x1v = sample_arg(x1, "x1");
            return std::visit([&](auto& ctrl) { return ctrl.update(tv, x1v); }, c.ctrl);
          },
          py::arg("t"), py::arg("x1"),
          "One sample: time t (s) and measured x1 -> control u, to hold until t + Ts.")
      .def_property_readonly(
          "last",
          [](const PyController& c) {
            const ControlSignals& s =
                std::visit([](const auto& ctrl) -> const ControlSignals& { return ctrl.last(); },
                           c.ctrl);
            return py::dict(py::arg("u") = s.u, py::arg("dhat") = s.dhat, py::arg("s1") = s.s1,
                            py::arg("s2") = s.s2, py::arg("sigma") = s.sigma, py::arg("xi") = s.xi,
                            py::arg("Z") = s.Z, py::arg("e1") = s.e1);
          },
          "Signals of the last update (u, dhat, s1, s2, sigma, xi, Z, e1).")
      .def_property_readonly(
          "sample_time",
          [](const PyController& c) {
            return std::visit([](const auto& ctrl) { return ctrl.sample_time(); }, c.ctrl);
          },
          "Ts in s.")
      .def_property_readonly(
          "plant_model", [](const PyController& c) { return c.plant_model; },
          "plant.model of the configuration (\"manipulator\" or \"expression\").")
      .def_property_readonly(
          "reference_model", [](const PyController& c) { return c.reference_model; },
          "reference.model of the configuration (\"paper\" or \"expression\").");
}

}  // namespace fxsmc::py_bind
