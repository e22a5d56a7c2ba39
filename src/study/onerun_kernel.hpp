/// @file
/// The packed powers of the single-run SIMD engine (core/packed_pow.hpp), compiled once per
/// instruction set: onerun_sse2.cpp, onerun_avx2.cpp, onerun_avx512.cpp define FXSMC_ONERUN_ARCH
/// and the kernel's name, then include this file. Only xsimd's vector code is emitted here (the
/// exp/log of core/simd.hpp's Lanes, so a faster vector exp/log there is this engine's too).
#include <cstddef>

#include "fxsmc/core/packed_pow.hpp"
#include "fxsmc/core/simd.hpp"

namespace fxsmc {

void FXSMC_ONERUN_KERNEL(const double* b, const double* e, double* out, int n) noexcept {
  using B = xsimd::batch<double, FXSMC_ONERUN_ARCH>;
  using L = Lanes<B>;
  constexpr int kW = static_cast<int>(B::size);
  static_assert(kPackedEntries % kW == 0);
  for (int i = 0; i < n; i += kW) {
    const B x = B::load_aligned(b + i);
    const B y = B::load_aligned(e + i);
    L::exp(y * L::log(x)).store_unaligned(out + i);  // |b|^e, b > 0
  }
}

}  // namespace fxsmc
