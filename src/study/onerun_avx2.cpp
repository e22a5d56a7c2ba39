// The packed powers of the single-run SIMD engine for avx2 (compile flags: CMakeLists.txt).
#if defined(__x86_64__) || defined(_M_X64)
#define FXSMC_ONERUN_ARCH xsimd::fma3<xsimd::avx2>
#define FXSMC_ONERUN_KERNEL packed_pow_avx2
#include "onerun_kernel.hpp"
#endif
