// fxsmc.bounds: the settling-time bounds of Theorem 3 (the "bounds" object of metrics.json).
#include "bindings.hpp"
#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/output.hpp"

namespace fxsmc::py_bind {

void bind_bounds(py::module_& m) {
  m.def(
      "_bounds",
      [](const Config& c) {
        const RunConfig& r = c.run_config();
        return to_py(bounds_json(compute_bounds(r.controller.method, r.controller.gains)));
      },
      py::arg("config"));
  m.def("exact_fixed_time_bound", &exact_fixed_time_bound, py::arg("alpha"), py::arg("a"),
        py::arg("beta"), py::arg("b"),
        "sup over y(0) of the settling time (s) of y' = -alpha y^a - beta y^b, 0 < a < 1 < b "
        "(closed form, docs/interpretation.md#12).");
}

}  // namespace fxsmc::py_bind
