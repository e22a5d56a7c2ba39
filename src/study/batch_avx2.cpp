// The batch kernel for avx2 (compile flags: CMakeLists.txt, FXSMC_ISA_FLAGS_avx2).
#define FXSMC_BATCH_ARCH xsimd::fma3<xsimd::avx2>
#define FXSMC_BATCH_KERNEL run_batch_avx2
#include "batch_kernel.hpp"
