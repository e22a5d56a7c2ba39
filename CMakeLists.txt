cmake_minimum_required(VERSION 3.25)
project(fxsmc VERSION 0.1.0 LANGUAGES CXX)

option(FXSMC_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(FXSMC_WERROR "Treat warnings as errors" OFF)
option(FXSMC_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; preset fuzz)" OFF)

# Python bindings (python/): on by default when pybind11 and Python's headers are found
# (`make deps` installs them). The target interpreter is Debian's /usr/bin/python3 unless
# -DPython_EXECUTABLE=... says otherwise.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the fxsmc module is built for")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(pybind11_FOUND AND Python_FOUND)
  set(FXSMC_PYTHON_DEFAULT ON)
else()
  set(FXSMC_PYTHON_DEFAULT OFF)
endif()
option(FXSMC_BUILD_PYTHON "Build the Python package (pybind11)" ${FXSMC_PYTHON_DEFAULT})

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
# Batches of runs in SIMD lanes (issue 14): xsimd's headers (Debian libxsimd-dev). Its CMake
# package is not used: Debian's links an xtl target that is not installed.
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)  # expression plants (Debian libmuparser-dev)

find_package(Threads REQUIRED)
# `fxsmc tune` (issue 15): pagmo2's optimisers (Debian libpagmo-dev).
find_package(Pagmo 2.18 REQUIRED)
# plant.model = "urdf" (issue 17): DART's articulated-body dynamics and its URDF reader (Debian
# libdart-dev, libdart-utils-urdf-dev); tinyxml2 (a DART dependency) checks the file first.
find_package(DART 6.12 REQUIRED COMPONENTS utils-urdf CONFIG)

# Optional MPI for `fxsmc sweep` under mpirun (OpenMPI from Debian): ON when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(FXSMC_WITH_MPI "Shard fxsmc sweep across MPI ranks" ${MPI_CXX_FOUND})

add_library(fxsmc_warnings INTERFACE)
target_compile_options(fxsmc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast -Wdouble-promotion -Wnon-virtual-dtor
  $<$<BOOL:${FXSMC_WERROR}>:-Werror>)

file(GLOB_RECURSE FXSMC_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# src/**/*_module.cpp are the optional back-ends, built as modules below, not into the library.
list(FILTER FXSMC_SOURCES EXCLUDE REGEX "_module\\.cpp$")
# src/study/export_abi/ is the exported folder's C interface (fxsmc export), not library code.
list(FILTER FXSMC_SOURCES EXCLUDE REGEX "/export_abi/")
# fxsmc export carries the library's own controller files (study/export.hpp): their text is
# embedded at build time. The list is the include closure of sampled_controller.hpp,
# manipulator.hpp and reference.hpp (tests/test_export.cpp builds the folder: a missing file
# fails there).
set(FXSMC_EXPORT_FILES
    LICENSE
    src/study/export_abi/fxsmc_ctrl.h src/study/export_abi/fxsmc_ctrl.cpp
    include/fxsmc/control/controller.hpp include/fxsmc/control/derivatives.hpp
    include/fxsmc/control/known_input.hpp include/fxsmc/control/levant.hpp
    include/fxsmc/control/params.hpp include/fxsmc/control/sampled_controller.hpp
    include/fxsmc/control/surfaces.hpp include/fxsmc/control/switching.hpp
    include/fxsmc/core/enum_names.hpp include/fxsmc/core/error.hpp
    include/fxsmc/core/implicit.hpp include/fxsmc/core/lanes.hpp include/fxsmc/core/math.hpp
    include/fxsmc/core/power_group.hpp
    include/fxsmc/observer/disturbance_observer.hpp include/fxsmc/observer/state_observer.hpp
    include/fxsmc/plant/concepts.hpp include/fxsmc/plant/manipulator.hpp
    include/fxsmc/plant/reference.hpp)
list(TRANSFORM FXSMC_EXPORT_FILES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE FXSMC_EXPORT_DEPS)
set(FXSMC_EMBED_CPP ${PROJECT_BINARY_DIR}/generated/embedded_sources.cpp)
string(REPLACE ";" "|" FXSMC_EXPORT_FILES_ARG "${FXSMC_EXPORT_FILES}")
add_custom_command(
  OUTPUT ${FXSMC_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DFILES=${FXSMC_EXPORT_FILES_ARG}"
          -DOUT=${FXSMC_EMBED_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${FXSMC_EXPORT_DEPS} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the exported controller's sources" VERBATIM)
list(APPEND FXSMC_SOURCES ${FXSMC_EMBED_CPP})
add_library(fxsmc ${FXSMC_SOURCES})
add_library(fxsmc::fxsmc ALIAS fxsmc)
# The batch engine's kernels, one per instruction set (study/batch.hpp picks one at run time);
# every other file is baseline x86-64. scripts/check_isa.py checks that no wider instruction
# leaks out of these three. GCC 12 gives false -Warray-bounds / -Wmaybe-uninitialized inside
# xsimd's and the AVX-512 intrinsics' headers for these files only. -ffp-contract=off: no fused
# a*b+c the scalar engine does not do (the lanes then differ from it only in exp/log/sin).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(FXSMC_GCC_FALSE_WARNINGS
      "$<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>;$<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/batch_sse2.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/batch_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/batch_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma;-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
  # The packed powers of the single-run SIMD engine (core/packed_pow.hpp), one per instruction set.
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/onerun_sse2.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/onerun_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/onerun_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma;-ffp-contract=off;${FXSMC_GCC_FALSE_WARNINGS}")
endif()
target_compile_features(fxsmc PUBLIC cxx_std_20)
target_include_directories(fxsmc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(fxsmc SYSTEM PRIVATE ${XSIMD_INCLUDE_DIR})
# nlohmann/json is private (header-only, BUILD_INTERFACE: not in the exported link interface):
# the installed headers name no JSON library. The in-tree JSON API (fxsmc/io/json.hpp,
# fxsmc/study/json.hpp, not installed) is for the CLI, Python, the browser build and the tests,
# which link fxsmc_json.
target_link_libraries(fxsmc PUBLIC Eigen3::Eigen fmt::fmt
                      PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                              tomlplusplus::tomlplusplus PkgConfig::MATIO PkgConfig::MUPARSER
                              fxsmc_warnings)
add_library(fxsmc_json INTERFACE)
target_link_libraries(fxsmc_json INTERFACE fxsmc nlohmann_json::nlohmann_json)
target_compile_definitions(fxsmc PRIVATE FXSMC_VERSION="${PROJECT_VERSION}")
# -fno-math-errno (docs/performance.md): libm calls stop setting errno, which fxsmc never reads.
# Results are bit-identical (sqrt becomes the IEEE sqrtsd instruction, correctly rounded either
# way); the compiler may then treat sin/pow as pure and share repeated calls. PUBLIC because the
# controller is header-only and is compiled into every consumer. No -ffast-math.
target_compile_options(fxsmc PUBLIC -fno-math-errno)

target_link_libraries(fxsmc PUBLIC Threads::Threads)
# The heavy optional back-ends are modules that the library loads on first use (core/module.hpp,
# docs/design.md): DART (plant.model = "urdf") and pagmo (`fxsmc tune`). Linked into every
# program they cost ~70 ms of dynamic loading per process start (measured, ~60 libraries); as
# modules only the runs that use them pay. They land in build/lib/fxsmc and <libdir>/fxsmc.
include(GNUInstallDirs)
set(FXSMC_MODULE_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/fxsmc)
function(fxsmc_add_module name src)
  add_library(${name} MODULE ${src})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_link_libraries(${name} PRIVATE fxsmc_warnings ${ARGN})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${FXSMC_MODULE_OUTPUT_DIR}
                                           CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(fxsmc ${name})  # built whenever the library is
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/fxsmc)
endfunction()
fxsmc_add_module(fxsmc_urdf src/plant/urdf_dart_module.cpp dart dart-utils-urdf)
fxsmc_add_module(fxsmc_pagmo src/study/tune_pagmo_module.cpp Pagmo::pagmo)
target_compile_definitions(fxsmc PRIVATE FXSMC_MODULE_DIR_BUILD="${FXSMC_MODULE_OUTPUT_DIR}"
                           FXSMC_MODULE_DIR_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/fxsmc"
                           FXSMC_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
# The URDF checks before DART reads a file (src/plant/urdf_robot.cpp): tinyxml2, a DART dependency.
find_library(FXSMC_TINYXML2 tinyxml2 REQUIRED)
target_link_libraries(fxsmc PRIVATE ${FXSMC_TINYXML2} ${CMAKE_DL_LIBS})
if(FXSMC_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "FXSMC_WITH_MPI=ON but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  target_link_libraries(fxsmc PRIVATE MPI::MPI_CXX)
  target_compile_definitions(fxsmc PRIVATE FXSMC_HAVE_MPI=1)
  find_program(FXSMC_MPIEXEC NAMES mpirun mpiexec)
endif()

file(GLOB FXSMC_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(fxsmc_cli ${FXSMC_CLI_SOURCES})
set_target_properties(fxsmc_cli PROPERTIES OUTPUT_NAME fxsmc)
target_link_libraries(fxsmc_cli PRIVATE fxsmc fxsmc_json CLI11::CLI11 fxsmc_warnings)
set(FXSMC_DEFAULT_PYTHON "/usr/bin/python3" CACHE STRING
    "Interpreter for the plotting scripts when FXSMC_PYTHON is unset (python3 on PATH if missing)")
target_compile_definitions(fxsmc_cli PRIVATE FXSMC_DEFAULT_PYTHON="${FXSMC_DEFAULT_PYTHON}")
# The CLI's data files (apps/data_dir.hpp): the plotting scripts of `fxsmc plot`, `settle` and
# `tune`, and the paper's configurations that `fxsmc reproduce` runs. The CLI finds them relative
# to its own executable, <bindir>/FXSMC_DATA_FROM_BIN (../share/fxsmc): installed in
# <datadir>/fxsmc, and in the build tree the same layout, build/share/fxsmc/*, as links to the
# source files (edits take effect without a build), so that both find them by one rule.
set(FXSMC_DATA_FILES scripts/fxsmc_plot.py scripts/plot_settle.py scripts/plot_tune.py
                     configs/paper/ffsmc.toml configs/paper/ftsmc.toml configs/paper/ofsmc.toml)
file(RELATIVE_PATH FXSMC_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/fxsmc)
cmake_path(ABSOLUTE_PATH FXSMC_DATA_FROM_BIN BASE_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
           NORMALIZE OUTPUT_VARIABLE FXSMC_DATA_DIR_BUILD)
foreach(f ${FXSMC_DATA_FILES})
  cmake_path(GET f PARENT_PATH sub)
  file(MAKE_DIRECTORY ${FXSMC_DATA_DIR_BUILD}/${sub})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${f} ${FXSMC_DATA_DIR_BUILD}/${f} COPY_ON_ERROR SYMBOLIC)
  install(FILES ${PROJECT_SOURCE_DIR}/${f} DESTINATION ${CMAKE_INSTALL_DATADIR}/fxsmc/${sub})
endforeach()
target_compile_definitions(fxsmc_cli PRIVATE FXSMC_DATA_FROM_BIN="${FXSMC_DATA_FROM_BIN}"
                           FXSMC_DATA_DIR_INSTALL="${CMAKE_INSTALL_FULL_DATADIR}/fxsmc")
# `fxsmc --version`: the version, build type and the features this build has.
if(FXSMC_WITH_MPI)
  set(FXSMC_MPI_01 1)
else()
  set(FXSMC_MPI_01 0)
endif()
if(FXSMC_BUILD_PYTHON)
  set(FXSMC_PYTHON_01 1)
else()
  set(FXSMC_PYTHON_01 0)
endif()
target_compile_definitions(fxsmc_cli PRIVATE FXSMC_VERSION="${PROJECT_VERSION}"
                                             FXSMC_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                                             FXSMC_WITH_MPI_BUILD=${FXSMC_MPI_01}
                                             FXSMC_WITH_PYTHON_BUILD=${FXSMC_PYTHON_01})

if(FXSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FXSMC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(FXSMC_BUILD_PYTHON)
  if(NOT (pybind11_FOUND AND Python_FOUND))
    message(FATAL_ERROR "FXSMC_BUILD_PYTHON=ON needs pybind11-dev and python3-dev (run make deps)")
  endif()
  add_subdirectory(python)
endif()
if(FXSMC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FXSMC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# `cmake --install build --prefix P`: the library, the public headers (include/fxsmc/**), the CLI
# with its data files (P/share/fxsmc, FXSMC_DATA_FILES above) and a CMake package (P/lib/cmake/fxsmc: find_package(fxsmc CONFIG) -> fxsmc::fxsmc, its
# dependencies found again by cmake/fxsmcConfig.cmake.in). tests/consumer builds against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(FXSMC_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fxsmc)
target_include_directories(fxsmc PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# fxsmc_warnings is linked PRIVATE (link-only in the export, so no flags reach consumers) but a
# static library's private links must be exported too.
install(TARGETS fxsmc fxsmc_warnings EXPORT fxsmcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fxsmc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# In-tree headers, not installed: the JSON API (nlohmann is private) and the SIMD lane type of
# the batch kernels (xsimd). Every other installed header includes only the standard library,
# Eigen and fmt (scripts/check_layers.py reads this list and checks it).
set(FXSMC_IN_TREE_HEADERS io/json.hpp study/json.hpp core/simd.hpp core/vecmath.hpp)
set(FXSMC_HEADER_EXCLUDES)
foreach(h ${FXSMC_IN_TREE_HEADERS})
  list(APPEND FXSMC_HEADER_EXCLUDES REGEX "/fxsmc/${h}$" EXCLUDE)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fxsmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        ${FXSMC_HEADER_EXCLUDES})
install(EXPORT fxsmcTargets NAMESPACE fxsmc:: DESTINATION ${FXSMC_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fxsmcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fxsmcConfig.cmake
                              INSTALL_DESTINATION ${FXSMC_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fxsmcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fxsmcConfig.cmake ${PROJECT_BINARY_DIR}/fxsmcConfigVersion.cmake
        DESTINATION ${FXSMC_CMAKE_INSTALL_DIR})
