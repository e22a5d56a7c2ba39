# libFuzzer targets (clang only; preset "fuzz"). The library is built with
# -fsanitize=fuzzer-no-link,address,undefined (the preset's CMAKE_CXX_FLAGS); each target links
# -fsanitize=fuzzer. One line per target: fxsmc_add_fuzzer(NAME SOURCE).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FXSMC_BUILD_FUZZ needs clang++ (libFuzzer): use `cmake --preset fuzz`")
endif()

add_custom_target(fuzzers)  # every fuzz target (the fuzz build preset builds this)
function(fxsmc_add_fuzzer name src)
  add_executable(${name} ${src})
  add_dependencies(fuzzers ${name})
  target_link_libraries(${name} PRIVATE fxsmc fxsmc_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

fxsmc_add_fuzzer(fuzz_config fuzz_config.cpp)  # TOML configuration -> RunConfig (io/config.hpp)
