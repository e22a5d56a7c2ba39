// LD_PRELOAD counter of libm calls for the real, optimised binaries (bench/compare.py): pow,
// exp, log, sin, cos, sincos and hypot are counted and forwarded to libm (dlsym RTLD_NEXT); the
// totals go to stderr at exit as one line "libm_count: pow N sin N ...". Single-threaded use.
#include <dlfcn.h>

#include <cstdio>

namespace {
struct Counts {
  long pow = 0, exp = 0, log = 0, sin = 0, cos = 0, sincos = 0, hypot = 0;
  ~Counts() {
    std::fprintf(stderr,
                 "libm_count: pow %ld exp %ld log %ld sin %ld cos %ld sincos %ld hypot %ld\n", pow,
                 exp, log, sin, cos, sincos, hypot);
  }
};
Counts g_n;
template <class F>
F real_fn(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}
}  // namespace

extern "C" {
double pow(double x, double y) noexcept {
  static const auto f = real_fn<double (*)(double, double)>("pow");
  ++g_n.pow;
  return f(x, y);
}
double exp(double x) noexcept {
  static const auto f = real_fn<double (*)(double)>("exp");
  ++g_n.exp;
  return f(x);
}
double log(double x) noexcept {
  static const auto f = real_fn<double (*)(double)>("log");
  ++g_n.log;
  return f(x);
}
double sin(double x) noexcept {
  static const auto f = real_fn<double (*)(double)>("sin");
  ++g_n.sin;
  return f(x);
}
double cos(double x) noexcept {
  static const auto f = real_fn<double (*)(double)>("cos");
  ++g_n.cos;
  return f(x);
}
void sincos(double x, double* s, double* c) noexcept {
  static const auto f = real_fn<void (*)(double, double*, double*)>("sincos");
  ++g_n.sincos;
  f(x, s, c);
}
double hypot(double x, double y) noexcept {
  static const auto f = real_fn<double (*)(double, double)>("hypot");
  ++g_n.hypot;
  return f(x, y);
}
}
