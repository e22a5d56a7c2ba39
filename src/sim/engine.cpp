#include <fmt/format.h>

#include "fxsmc/sim/engine.hpp"

namespace fxsmc {

std::string_view to_string(Integrator i) noexcept {
  return i == Integrator::kRk4 ? "rk4" : "euler";
}

std::string_view to_string(ControllerMode m) noexcept {
  return m == ControllerMode::kContinuous ? "continuous" : "sampled";
}

bool parse_integrator(std::string_view s, Integrator& out) noexcept {
  if (s == "rk4") {
    out = Integrator::kRk4;
    return true;
  }
  if (s == "euler") {
    out = Integrator::kEuler;
    return true;
  }
  return false;
}

std::string SimStatus::describe() const {
  switch (reason) {
    case Reason::kOk:
      return "ok";
    case Reason::kNonFinite:
      return fmt::format("diverged at t = {:.6g} s in {} (non-finite)", t, signal);
    case Reason::kExceeded:
      return fmt::format("diverged at t = {:.6g} s in {} (|value| > max_abs)", t, signal);
    case Reason::kGVanished:
      return fmt::format(
          "g(t, x1) = {:.6g} at t = {:.6g} s, x1 = {:.6g}: g came too close to 0 (eq. 8)", value, t,
          x1);
    case Reason::kInterrupted:
      return fmt::format("interrupted by {} at t = {:.6g} s", signal, t);
  }
  return "?";
}

}  // namespace fxsmc
