#include "fxsmc/control/derivatives.hpp"

namespace fxsmc {

std::string_view to_string(DerivativeSource s) noexcept {
  switch (s) {
    case DerivativeSource::kBackwardDifference:
      return "backward-difference";
    case DerivativeSource::kObserver:
      return "observer";
    case DerivativeSource::kOracle:
      return "oracle";
    case DerivativeSource::kLevant:
      return "levant";
  }
  return "?";
}

bool parse_derivative_source(std::string_view s, DerivativeSource& out) noexcept {
  if (s == "backward-difference") {
    out = DerivativeSource::kBackwardDifference;
    return true;
  }
  if (s == "observer") {
    out = DerivativeSource::kObserver;
    return true;
  }
  if (s == "oracle") {
    out = DerivativeSource::kOracle;
    return true;
  }
  if (s == "levant") {
    out = DerivativeSource::kLevant;
    return true;
  }
  return false;
}

}  // namespace fxsmc
