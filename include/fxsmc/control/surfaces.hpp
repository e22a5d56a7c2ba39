/// @file
/// The surface terms of eq. (12) / (25):  A_j(rho) = a_j rho^(p_j/q_j),  B_j(rho) = b_j rho^(m_j/n_j)
/// (odd roots, i.e. sig^(p/q), Remark 5), and their time derivatives used in eq. (13) / (26):
///   d/dt A_j(rho) = a_j (p_j/q_j) |rho|^(p_j/q_j - 1) rho',   d/dt B_j likewise.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "fxsmc/control/params.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

class Surfaces {
 public:
  Surfaces() = default;
  /// fixed_time = false drops every B_j (FTSMC, eq. 25).
  Surfaces(const Gains& g, bool fixed_time) : fixed_time_(fixed_time), eps_(g.singularity_eps) {
    for (int j = 0; j < 4; ++j) {
      a_[j] = g.a[j];
      b_[j] = fixed_time ? g.b[j] : 0.0;
      pq_[j] = pq_ratio(g, j).value();
      mn_[j] = mn_ratio(g, j).value();
    }
  }
  /// A_j(rho) = a_j sig^(p_j/q_j)(rho), eq. (12)
  [[nodiscard]] double A(int j, double rho) const noexcept { return a_[j] * sig(rho, pq_[j]); }
  /// B_j(rho) = b_j sig^(m_j/n_j)(rho), eq. (12); 0 without fixed-time terms (eq. 25)
  [[nodiscard]] double B(int j, double rho) const noexcept {
    return fixed_time_ ? b_[j] * sig(rho, mn_[j]) : 0.0;
  }
  [[nodiscard]] double AB(int j, double rho) const noexcept { return A(j, rho) + B(j, rho); }
  /// d/dt A_j = a_j (p/q) |rho|^(p/q-1) rho'. p/q < 1 makes the power singular at rho = 0;
  /// |rho| is clamped below by singularity_eps. NOTE(interp-9).
  [[nodiscard]] double dA(int j, double rho, double rho_dot) const noexcept {
    const double r = std::max(std::abs(rho), eps_);
    return a_[j] * pq_[j] * std::pow(r, pq_[j] - 1.0) * rho_dot;
  }
  /// d/dt B_j = b_j (m/n) |rho|^(m/n-1) rho' (m/n > 1: no singularity).
  [[nodiscard]] double dB(int j, double rho, double rho_dot) const noexcept {
    return fixed_time_ ? b_[j] * mn_[j] * abs_pow(rho, mn_[j] - 1.0) * rho_dot : 0.0;
  }
  [[nodiscard]] bool fixed_time() const noexcept { return fixed_time_; }

 private:
  bool fixed_time_{true};
  double eps_{1e-9};
  std::array<double, 4> a_{};
  std::array<double, 4> b_{};
  std::array<double, 4> pq_{};
  std::array<double, 4> mn_{};
};

}  // namespace fxsmc
