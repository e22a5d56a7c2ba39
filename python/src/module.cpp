// The compiled part of the fxsmc Python package (imported as fxsmc._fxsmc).
#include "bindings.hpp"

PYBIND11_MODULE(_fxsmc, m) {
  m.doc() =
      "fxsmc: fixed-time sliding-mode observer-based control (compiled core). "
      "Use the `fxsmc` package, which re-exports everything here.";
  m.attr("__version__") = FXSMC_VERSION;
  fxsmc::py_bind::bind_config(m);
  fxsmc::py_bind::bind_simulate(m);
  fxsmc::py_bind::bind_bounds(m);
  fxsmc::py_bind::bind_controller(m);
  fxsmc::py_bind::bind_tune(m);
}
