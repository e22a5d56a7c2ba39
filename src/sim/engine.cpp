#include <fmt/format.h>

#include "fxsmc/sim/engine.hpp"

namespace fxsmc {

std::string_view SimStatus::word() const noexcept {
  switch (reason) {
    case Reason::kOk:
      return "ok";
    case Reason::kNonFinite:
    case Reason::kExceeded:
      return "diverged";
    case Reason::kGVanished:
      return "g-failure";
    case Reason::kInterrupted:
      return "interrupted";
  }
  return "?";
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
          "g(t, x1) = {:.6g} at t = {:.6g} s, x1 = {:.6g}: g came within g_min of 0 or changed "
          "sign "
          "(eq. 8)",
          value, t, x1);
    case Reason::kInterrupted:
      return fmt::format("interrupted by {} at t = {:.6g} s", signal, t);
  }
  return "?";
}

SimStatus check_g(double t, double x1, double g, double g_prev, double g_min) {
  SimStatus st;
  if (g_vanishes(x1, g, g_prev, g_min)) {
    st.reason = SimStatus::Reason::kGVanished;
    st.t = t;
    st.signal = std::string("g");  // not = "g": GCC 12 false -Wrestrict (PR 105329)
    st.x1 = x1;
    st.value = g;
  }
  return st;
}

}  // namespace fxsmc
