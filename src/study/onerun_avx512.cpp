// The packed powers of the single-run SIMD engine for avx512 (compile flags: CMakeLists.txt).
#if defined(__x86_64__) || defined(_M_X64)
#define FXSMC_ONERUN_ARCH xsimd::avx512f
#define FXSMC_ONERUN_KERNEL packed_pow_avx512
#include "onerun_kernel.hpp"
#endif
