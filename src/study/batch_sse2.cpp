// The batch kernel for sse2 (compile flags: CMakeLists.txt, FXSMC_ISA_FLAGS_sse2).
#define FXSMC_BATCH_ARCH xsimd::sse2
#define FXSMC_BATCH_KERNEL run_batch_sse2
#include "batch_kernel.hpp"
