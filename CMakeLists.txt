cmake_minimum_required(VERSION 3.25)
project(fxsmc VERSION 0.1.0 LANGUAGES CXX)

option(FXSMC_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_WERROR "Treat warnings as errors" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)  # expression plants (Debian libmuparser-dev)

add_library(fxsmc_warnings INTERFACE)
target_compile_options(fxsmc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast -Wdouble-promotion -Wnon-virtual-dtor
  $<$<BOOL:${FXSMC_WERROR}>:-Werror>)

file(GLOB FXSMC_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(fxsmc ${FXSMC_SOURCES})
add_library(fxsmc::fxsmc ALIAS fxsmc)
target_compile_features(fxsmc PUBLIC cxx_std_20)
target_include_directories(fxsmc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(fxsmc PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE tomlplusplus::tomlplusplus PkgConfig::MUPARSER fxsmc_warnings)
target_compile_definitions(fxsmc PRIVATE FXSMC_VERSION="${PROJECT_VERSION}")

file(GLOB FXSMC_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(fxsmc_cli ${FXSMC_CLI_SOURCES})
set_target_properties(fxsmc_cli PROPERTIES OUTPUT_NAME fxsmc)
target_link_libraries(fxsmc_cli PRIVATE fxsmc CLI11::CLI11 fxsmc_warnings)
target_compile_definitions(fxsmc_cli PRIVATE FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(FXSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FXSMC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(FXSMC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
