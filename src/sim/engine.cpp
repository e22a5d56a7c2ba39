#include <fmt/format.h>

#include "fxsmc/sim/engine.hpp"

namespace fxsmc {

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
