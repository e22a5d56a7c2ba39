// Numbers as fxsmc writes them into study files and overrides (private to the library).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace fxsmc::detail {

/// Shortest text that reads back as the same double ("nan" for every NaN, "inf", "-inf"): the
/// same double always prints the same text (results.csv cells, checkpoints, overrides).
inline std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{}", v);
}

/// number_text kept a TOML float: "2" becomes "2.0" ("1e+20", "inf" and "nan" are floats).
inline std::string float_text(double v) {
  std::string s = number_text(v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

}  // namespace fxsmc::detail
