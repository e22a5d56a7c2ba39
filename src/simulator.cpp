#include "fxsmc/sim/simulator.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>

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

SimStatus check_sample(const Signals& s, const double* state, int n, double max_abs) {
  static constexpr std::array<const char*, 9> kStateNames = {
      "x1", "x2", "xhat1", "xhat11", "xhat2", "u1", "h", "int_p", "int_A4B4"};
  const std::array<std::pair<const char*, double>, 6> outs = {
      {{"u", s.u}, {"dhat", s.dhat}, {"s1", s.s1}, {"s2", s.s2}, {"sigma", s.sigma}, {"xi", s.xi}}};
  SimStatus st;
  const auto bad = [&](const char* name, double v) {
    if (!std::isfinite(v)) {
      st = {SimStatus::Reason::kNonFinite, s.t, name};
      return true;
    }
    if (std::abs(v) > max_abs) {
      st = {SimStatus::Reason::kExceeded, s.t, name};
      return true;
    }
    return false;
  };
  for (int i = 0; i < n; ++i) {
    if (bad(kStateNames[static_cast<std::size_t>(i)], state[i])) return st;
  }
  for (const auto& [name, v] : outs) {
    if (bad(name, v)) return st;
  }
  return st;
}

}  // namespace fxsmc
