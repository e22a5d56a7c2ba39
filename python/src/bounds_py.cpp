// fxsmc.bounds: the settling-time bounds of Theorem 3 (the "bounds" object of metrics.json).
#include <cmath>

#include "bindings.hpp"
#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/json.hpp"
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
  m.def(
      "exact_fixed_time_bound",
      [](const py::object& alpha, const py::object& a, const py::object& beta,
         const py::object& b) {
        constexpr const char* kWhere = "fxsmc.exact_fixed_time_bound";
        const double va = real_arg(alpha, kWhere, "alpha"), ea = real_arg(a, kWhere, "a");
        const double vb = real_arg(beta, kWhere, "beta"), eb = real_arg(b, kWhere, "b");
        // The closed form holds for y' = -alpha y^a - beta y^b with alpha, beta > 0, 0 < a < 1 < b.
        if (!(va > 0.0) || !std::isfinite(va))
          raise_argument_error(kWhere, "alpha", alpha, "must be positive and finite", false);
        if (!(vb > 0.0) || !std::isfinite(vb))
          raise_argument_error(kWhere, "beta", beta, "must be positive and finite", false);
        if (!(ea > 0.0 && ea < 1.0))
          raise_argument_error(kWhere, "a", a, "must lie in (0, 1)", false);
        if (!(eb > 1.0) || !std::isfinite(eb))
          raise_argument_error(kWhere, "b", b, "must be greater than 1 and finite", false);
        return exact_fixed_time_bound(va, ea, vb, eb);
      },
      py::arg("alpha"), py::arg("a"), py::arg("beta"), py::arg("b"),
      "sup over y(0) of the settling time (s) of y' = -alpha y^a - beta y^b, alpha, beta > 0, "
      "0 < a < 1 < b (closed form, docs/interpretation.md#12). Raises fxsmc.ConfigError naming the "
      "argument otherwise.");
}

}  // namespace fxsmc::py_bind
