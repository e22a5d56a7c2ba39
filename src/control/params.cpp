#include "fxsmc/control/params.hpp"

#include <fmt/format.h>
#include <cmath>

#include "fxsmc/core/error.hpp"

namespace fxsmc {

void validate(const Gains& g, Validator& v, const std::string& prefix) {
  const auto key = [&](const char* name, int i) {
    return fmt::format("{}.{}[{}]", prefix, name, i);
  };
  const auto positive = [&](const char* name, auto const& arr) {
    for (int i = 0; i < static_cast<int>(arr.size()); ++i) {
      v.require(std::isfinite(arr[i]) && arr[i] > 0.0, key(name, i), arr[i],
                "must be positive and finite");
    }
  };
  positive("a", g.a);
  positive("b", g.b);
  positive("iota", g.iota);
  positive("r", g.r);
  positive("c", g.c);
  for (int j = 0; j < 4; ++j) {
    v.require_int(is_odd(g.p[j]), key("p", j), g.p[j], "must be odd (Remark 7)");
    v.require_int(is_odd(g.q[j]), key("q", j), g.q[j], "must be odd (Remark 7)");
    v.require_int(is_odd(g.m[j]), key("m", j), g.m[j], "must be odd (Remark 7)");
    v.require_int(is_odd(g.n[j]), key("n", j), g.n[j], "must be odd (Remark 7)");
    v.require_int(g.p[j] > 0 && g.p[j] < g.q[j], key("p", j), g.p[j],
                  fmt::format("must satisfy 0 < p < q = {} (eq. 12)", g.q[j]));
    v.require_int(g.n[j] > 0, key("n", j), g.n[j], "must be positive (0 < n < m < 2n, eq. 12)");
    // 2n in 64 bits: n may be as large as the reader allows (1e9).
    const long long n2 = 2LL * g.n[j];
    v.require_int(g.n[j] <= 0 || (g.n[j] < g.m[j] && g.m[j] < n2), key("m", j), g.m[j],
                  fmt::format("must satisfy 0 < n < m < 2n with n = {} (eq. 12)", g.n[j]));
  }
  v.require(g.beta1 > 0.0 && g.beta1 < 1.0, prefix + ".beta1", g.beta1,
            "must satisfy 0 < beta1 < 1 (eq. 13)");
  v.require(std::isfinite(g.beta2) && g.beta2 > 1.0, prefix + ".beta2", g.beta2,
            "must satisfy beta2 > 1 (eq. 13)");
  v.require(std::isfinite(g.singularity_eps) && g.singularity_eps > 0.0 && g.singularity_eps < 1e-2,
            prefix + ".singularity_eps", g.singularity_eps,
            "must satisfy 0 < singularity_eps < 1e-2");
}

}  // namespace fxsmc
