add_executable(bench_fxsmc bench_fxsmc.cpp)
target_link_libraries(bench_fxsmc PRIVATE fxsmc benchmark::benchmark fxsmc_warnings mvec)
target_compile_definitions(bench_fxsmc PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_realloop bench_realloop.cpp)
target_link_libraries(bench_realloop PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_realloop PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# muParser's bulk mode against one Eval() per lane (docs/performance.md, expression plants in lanes).
add_executable(bench_muparser_bulk bench_muparser_bulk.cpp)
target_link_libraries(bench_muparser_bulk PRIVATE benchmark::benchmark PkgConfig::MUPARSER fxsmc_warnings)


# fxsmc's side of `make bench` (bench/compare.py): in-process timing, agreement metrics, throughput.
add_executable(fxsmc_timed fxsmc_timed.cpp)
target_link_libraries(fxsmc_timed PRIVATE fxsmc fxsmc_json CLI11::CLI11 fxsmc_warnings)

# LD_PRELOAD libm call counter for the optimised binaries (bench/compare.py, docs/performance.md).
add_library(libm_count MODULE libm_count.cpp)
target_link_libraries(libm_count PRIVATE fxsmc_warnings ${CMAKE_DL_LIBS})
set_target_properties(libm_count PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_executable(bench_plants bench_plants.cpp)
target_link_libraries(bench_plants PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_plants PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")


# A 10 s 6-DOF URDF run split into DART's dynamics and the controllers (docs/performance.md).
add_executable(bench_robots bench_robots.cpp)
target_link_libraries(bench_robots PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_robots PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_sweep PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Vector math for the SIMD engine (issue 14, docs/vector-math.md): xsimd, SLEEF, libmvec, glibc
# exp/log/sin/cos/hypot/sqrt, throughput, latency and (--accuracy) ulp error and bitwise agreement.
# Standalone (no fxsmc). One source compiled up to four ways: the program with -mavx2 -mfma, a part
# for baseline x86-64 (xsimd SSE2 without FMA contraction), when the compiler takes -mavx512f an
# AVX-512F part that the program runs only where __builtin_cpu_supports("avx512f"), and a Highway
# part when libhwy-dev is installed.
# Debian's xsimd 8.1 CMake package links an `xtl` target that no package provides (-lxtl fails):
# xsimd is header-only, so take its include folder.
find_path(FXSMC_XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
pkg_check_modules(SLEEF QUIET IMPORTED_TARGET sleef)
if(FXSMC_XSIMD_INCLUDE_DIR AND SLEEF_FOUND)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mavx512f FXSMC_CXX_HAS_AVX512F)
  add_library(bench_vecmath_sse2 OBJECT bench_vecmath.cpp)
  target_compile_definitions(bench_vecmath_sse2 PRIVATE FXSMC_VM_PART=1)
  add_executable(bench_vecmath bench_vecmath.cpp $<TARGET_OBJECTS:bench_vecmath_sse2>)
  target_compile_options(bench_vecmath PRIVATE -mavx2 -mfma)
  if(FXSMC_CXX_HAS_AVX512F)
    add_library(bench_vecmath_avx512 OBJECT bench_vecmath.cpp)
    target_compile_definitions(bench_vecmath_avx512 PRIVATE FXSMC_VM_PART=2)
    target_compile_options(bench_vecmath_avx512 PRIVATE -mavx2 -mfma -mavx512f)
    target_sources(bench_vecmath PRIVATE $<TARGET_OBJECTS:bench_vecmath_avx512>)
    target_compile_definitions(bench_vecmath PRIVATE FXSMC_VM_HAVE_AVX512=1)
    set(FXSMC_VM_PARTS bench_vecmath_sse2 bench_vecmath_avx512)
  else()
    set(FXSMC_VM_PARTS bench_vecmath_sse2)
  endif()
  # Highway (optional, libhwy-dev): its static AVX2 target wants BMI2, F16C, PCLMUL and AES too.
  pkg_check_modules(HWY QUIET IMPORTED_TARGET libhwy)
  if(HWY_FOUND)
    add_library(bench_vecmath_hwy OBJECT bench_vecmath.cpp)
    target_compile_definitions(bench_vecmath_hwy PRIVATE FXSMC_VM_PART=3)
    target_compile_options(bench_vecmath_hwy PRIVATE -mavx2 -mfma -mbmi -mbmi2 -mf16c -mpclmul -maes)
    target_link_libraries(bench_vecmath_hwy PRIVATE PkgConfig::HWY)
    target_sources(bench_vecmath PRIVATE $<TARGET_OBJECTS:bench_vecmath_hwy>)
    target_compile_definitions(bench_vecmath PRIVATE FXSMC_VM_HAVE_HWY=1)
    target_link_libraries(bench_vecmath PRIVATE PkgConfig::HWY)
    list(APPEND FXSMC_VM_PARTS bench_vecmath_hwy)
  endif()
  foreach(t bench_vecmath ${FXSMC_VM_PARTS})
    target_compile_features(${t} PRIVATE cxx_std_20)
    target_include_directories(${t} SYSTEM PRIVATE ${FXSMC_XSIMD_INCLUDE_DIR})
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/include)  # core/vecmath.hpp
    target_link_libraries(${t} PRIVATE PkgConfig::SLEEF fxsmc_warnings)
  endforeach()
  target_link_libraries(bench_vecmath PRIVATE benchmark::benchmark mvec)
else()
  message(WARNING "bench_vecmath is not built: it needs libxsimd-dev and libsleef-dev (make deps)")
endif()
