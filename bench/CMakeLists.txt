add_executable(bench_fxsmc bench_fxsmc.cpp)
target_link_libraries(bench_fxsmc PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_fxsmc PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE fxsmc benchmark::benchmark fxsmc_warnings)
target_compile_definitions(bench_sweep PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
