// LD_PRELOAD counter of libm calls for the real, optimised binaries (bench/compare.py): the calls
// of bench/libm_interpose.hpp are counted and forwarded to libm; the totals go to stderr at exit
// as one line "libm_count: pow N sin N ...". Single-threaded use.
#include <cstdio>

#include "libm_interpose.hpp"

namespace {
struct Report {
  Report() = default;
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;
  Report(Report&&) = delete;
  Report& operator=(Report&&) = delete;
  ~Report() {
    const fxsmc_libm::Counts& n = fxsmc_libm::g_libm;
    std::fprintf(stderr,
                 "libm_count: pow %ld exp %ld log %ld sin %ld cos %ld sincos %ld hypot %ld\n",
                 n.pow, n.exp, n.log, n.sin, n.cos, n.sincos, n.hypot);
  }
};
const Report g_report;
}  // namespace
