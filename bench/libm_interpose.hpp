// Interposes pow, exp, log, sin, cos, sincos and hypot: each call is counted in g_libm and
// forwarded to libm (dlsym(RTLD_NEXT)). Include in exactly one translation unit of a binary or
// preloaded module: bench/libm_count.cpp (LD_PRELOAD, bench/compare.py) and
// tests/test_transcendental_count.cpp. Single-threaded use.
#pragma once

#include <dlfcn.h>

namespace fxsmc_libm {

struct Counts {
  long pow = 0, exp = 0, log = 0, sin = 0, cos = 0, sincos = 0, hypot = 0;
  [[nodiscard]] long others() const { return exp + log + sin + cos + sincos + hypot; }
};
inline Counts g_libm;

template <class F>
F real_fn(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace fxsmc_libm

extern "C" {
double pow(double x, double y) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double, double)>("pow");
  ++fxsmc_libm::g_libm.pow;
  return f(x, y);
}
double exp(double x) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double)>("exp");
  ++fxsmc_libm::g_libm.exp;
  return f(x);
}
double log(double x) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double)>("log");
  ++fxsmc_libm::g_libm.log;
  return f(x);
}
double sin(double x) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double)>("sin");
  ++fxsmc_libm::g_libm.sin;
  return f(x);
}
double cos(double x) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double)>("cos");
  ++fxsmc_libm::g_libm.cos;
  return f(x);
}
void sincos(double x, double* s, double* c) noexcept {
  static const auto f = fxsmc_libm::real_fn<void (*)(double, double*, double*)>("sincos");
  ++fxsmc_libm::g_libm.sincos;
  f(x, s, c);
}
double hypot(double x, double y) noexcept {
  static const auto f = fxsmc_libm::real_fn<double (*)(double, double)>("hypot");
  ++fxsmc_libm::g_libm.hypot;
  return f(x, y);
}
}
