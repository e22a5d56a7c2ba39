// The batch kernel for avx512 (compile flags: CMakeLists.txt, FXSMC_ISA_FLAGS_avx512).
#define FXSMC_BATCH_ARCH xsimd::avx512f
#define FXSMC_BATCH_KERNEL run_batch_avx512
#include "batch_kernel.hpp"
