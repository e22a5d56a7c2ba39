#include "progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace fxsmc::cli {

std::string hms(double s) {
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{}:{:02}", t / 60, t % 60);
}

void print_progress(long done, long total, const std::string& text) {
  constexpr int kCells = 30;
  const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int fill = static_cast<int>(frac * kCells);
  fmt::print(stderr, "\r  [{}{}] {}   ", std::string(fill, '#'), std::string(kCells - fill, '.'),
             text);
  if (done == total) fmt::print(stderr, "\n");
}

}  // namespace fxsmc::cli
