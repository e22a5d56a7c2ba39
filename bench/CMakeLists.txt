add_executable(bench_fxsmc bench_fxsmc.cpp)
target_link_libraries(bench_fxsmc PRIVATE fxsmc benchmark::benchmark fxsmc_warnings mvec)
target_compile_definitions(bench_fxsmc PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_realloop bench_realloop.cpp)
target_link_libraries(bench_realloop PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_realloop PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")


# fxsmc's side of `make bench` (bench/compare.py): in-process timing, agreement metrics, throughput.
add_executable(fxsmc_timed fxsmc_timed.cpp)
target_link_libraries(fxsmc_timed PRIVATE fxsmc CLI11::CLI11 fxsmc_warnings)

# LD_PRELOAD libm call counter for the optimised binaries (bench/compare.py, docs/performance.md).
add_library(libm_count MODULE libm_count.cpp)
target_link_libraries(libm_count PRIVATE fxsmc_warnings ${CMAKE_DL_LIBS})
set_target_properties(libm_count PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_executable(bench_plants bench_plants.cpp)
target_link_libraries(bench_plants PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_plants PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")


add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_sweep PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
