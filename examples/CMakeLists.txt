add_executable(reproduce_sec5 reproduce_sec5.cpp)
target_link_libraries(reproduce_sec5 PRIVATE fxsmc fxsmc_warnings)
target_compile_definitions(reproduce_sec5 PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
