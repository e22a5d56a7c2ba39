/// @file
/// The packed power policy of the single-run SIMD engine (issue 31 item 5, core/power_group.hpp):
/// the (base, exponent) entries of one group of requests go into the lanes of SIMD registers,
/// and one vector log, one multiply and one vector exp give every |base|^e of the group (the
/// issue-14 algebra of core/simd.hpp, applied across the independent bases of ONE right-hand side
/// instead of across runs). The zero / sqrt / k = 2 special cases are the requests' own
/// (fill/finish), as in surfaces.hpp's batch path.
///
/// The vector math is compiled per instruction set in its own translation unit (src/study/
/// onerun_<isa>.cpp) behind one out-of-line function, so nothing else is compiled for a wider
/// instruction set (scripts/check_isa.py); the loop around it is baseline code. The kernel is a
/// template argument: a direct call, selected once per run (study/onerun.hpp), no dispatch in the
/// loop. No xsimd here: the header is installed with the others.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <utility>

#include "fxsmc/core/power_group.hpp"

namespace fxsmc {

/// The most entries of one group (5 requests of at most 2 entries), rounded up so that every
/// kernel reads whole registers of up to 8 doubles.
inline constexpr int kPackedEntries = 16;

/// out[i] = exp(e[i] log b[i]) for i < n (b[i] > 0, or inf/NaN as pow has them); b and e are
/// aligned to 64 bytes and filled up to the next multiple of 8 (b = 1, e = 0 past n). One per
/// instruction set.
void packed_pow_sse2(const double* b, const double* e, double* out, int n) noexcept;
void packed_pow_avx2(const double* b, const double* e, double* out, int n) noexcept;
void packed_pow_avx512(const double* b, const double* e, double* out, int n) noexcept;

/// The kernels as types (the template argument of PackedPowers).
struct PackedSse2 {
  static constexpr const char* kName = "sse2";
  static void pow(const double* b, const double* e, double* out, int n) noexcept {
    packed_pow_sse2(b, e, out, n);
  }
};
struct PackedAvx2 {
  static constexpr const char* kName = "avx2";
  static void pow(const double* b, const double* e, double* out, int n) noexcept {
    packed_pow_avx2(b, e, out, n);
  }
};
struct PackedAvx512 {
  static constexpr const char* kName = "avx512";
  static void pow(const double* b, const double* e, double* out, int n) noexcept {
    packed_pow_avx512(b, e, out, n);
  }
};

/// The power policy of one run (double) with kernel K: a group's entries in lanes.
template <class K>
struct PackedPowers {
  static constexpr const char* kName = K::kName;
  template <class... R>
  [[nodiscard]] static auto group(const R&... r) noexcept {
    return group_in(std::index_sequence_for<R...>{}, r...);
  }

 private:
  template <std::size_t... I, class... R>
  [[nodiscard]] static auto group_in(std::index_sequence<I...> /*idx*/, const R&... r) noexcept {
    static_assert(sizeof...(R) * kMaxRequestEntries <= kPackedEntries);
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init): the entries read are written first
    alignas(64) std::array<double, kPackedEntries> b, e;
    alignas(64) std::array<double, kPackedEntries> p{};  // {}: GCC cannot see finish reads only
                                                         // what the kernel wrote
    std::array<int, sizeof...(R)> at{};
    int n = 0;
    ((at[I] = n, n += r.fill(b.data() + n, e.data() + n)), ...);
    if (n > 0) {
      // The rest of the last register (of up to 8 lanes): 1^0, no NaN, nothing read back.
      for (int i = n; i < ((n + 7) & ~7); ++i) {
        b[static_cast<std::size_t>(i)] = 1.0;
        e[static_cast<std::size_t>(i)] = 0.0;
      }
      K::pow(b.data(), e.data(), p.data(), n);
    }
    return std::tuple<typename R::Result...>{r.finish(p.data() + at[I])...};
  }
};

}  // namespace fxsmc
