// The deployable controller (include/fxsmc/control/sampled_controller.hpp) from Python:
// u = ctrl.update(t, x1) at the configured sample time, for the built-in manipulator model and
// the paper's reference (the same object `simulation.controller_mode = "sampled"` runs).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/closed_loop.hpp"

namespace fxsmc::py_bind {
namespace {

using Ctrl = SampledController<ManipulatorModel, SinusoidReference>;

Ctrl make_controller(const Config& c, double sample_time) {
  const RunConfig& rc = c.run_config();
  if (rc.plant_kind != PlantKind::kManipulator || rc.reference_kind != ReferenceKind::kPaper) {
    throw std::invalid_argument(
        "fxsmc.Controller supports plant.model = \"manipulator\" with reference.model = \"paper\"; "
        "use the C++ SampledController for other plants");
  }
  SampledControllerConfig s;
  s.controller = rc.controller;
  s.sample_time = sample_time > 0.0 ? sample_time
                                    : (rc.sim.sample_time > 0.0 ? rc.sim.sample_time : rc.sim.step);
  s.levant = rc.extras.levant;
  s.initial = ctrl_part(initial_state(rc));
  return {s, ManipulatorModel(rc.plant, rc.controller.gains.c[0]), rc.reference};
}

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<Ctrl>(m, "Controller", R"doc(
Controller(config, sample_time=0.0)

The deployable observer-based controller of one method (FFSMC / FTSMC / OFSMC), stepped as
u = ctrl.update(t, x1) every sample_time seconds (0: simulation.sample_time, else simulation.step).
It sees the measured x1 only; its internal states are integrated by forward Euler at the sample
time (docs/robustness.md). Invalid parameters raise fxsmc.ConfigError with the CLI's messages.
)doc")
      .def(py::init([](const Config& c, double ts) { return make_controller(c, ts); }),
           py::arg("config"), py::arg("sample_time") = 0.0)
      .def("update", &Ctrl::update, py::arg("t"), py::arg("x1"),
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
