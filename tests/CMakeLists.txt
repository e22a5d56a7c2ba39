find_package(GTest REQUIRED)
include(GoogleTest)

# One precompiled header for every test (gtest, nlohmann, the library's config/run headers and
# with them Eigen and fmt), built with the first test and reused by the others: CI compiles the
# tests twice (release and ASan), and these headers dominated each test's compile time.
set(FXSMC_TEST_PCH_FROM "")

# One executable per test_*.cpp; every TEST is discovered as its own CTest test.
function(add_fxsmc_test src)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fxsmc fxsmc_json GTest::gtest GTest::gmock GTest::gtest_main
                        PkgConfig::MATIO fxsmc_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${name} SYSTEM PRIVATE ${XSIMD_INCLUDE_DIR})
  target_compile_definitions(${name} PRIVATE
    FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FXSMC_CLI="$<TARGET_FILE:fxsmc_cli>")
  add_dependencies(${name} fxsmc_cli)
  if(FXSMC_TEST_PCH_FROM)
    target_precompile_headers(${name} REUSE_FROM ${FXSMC_TEST_PCH_FROM})
  else()
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <algorithm> <cmath> <filesystem>
                              <fstream> <string> <vector> <nlohmann/json.hpp>
                              [["fxsmc/io/config.hpp"]] [["fxsmc/study/run.hpp"]])
    set(FXSMC_TEST_PCH_FROM ${name} PARENT_SCOPE)
  endif()
  # The binaries whose tests run longest start first (CTest starts higher COST first), so that
  # `ctest -j` does not end on a lone long test; later runs use CTest's measured costs.
  set(cost 0)
  if(name MATCHES "^test_(tune|sweep|simd)$")
    set(cost 100)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES COST ${cost})
endfunction()

file(GLOB FXSMC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FXSMC_TEST_SOURCES})
  add_fxsmc_test(${src})
endforeach()
# tests/test_export.cpp builds exported folders with this build's C++ compiler and Eigen, and
# (when installed) with arm-none-eabi-g++ for qemu-system-arm's MPS2 boards.
get_target_property(FXSMC_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET FXSMC_EIGEN_INCLUDE 0 FXSMC_EIGEN_INCLUDE)
target_compile_definitions(test_export PRIVATE FXSMC_HOST_CXX="${CMAKE_CXX_COMPILER}"
                           FXSMC_EIGEN_DIR="${FXSMC_EIGEN_INCLUDE}")
# tests/test_export_expr.cpp compiles translated expressions with the same compiler.
target_compile_definitions(test_export_expr PRIVATE FXSMC_HOST_CXX="${CMAKE_CXX_COMPILER}")
# tests/test_vecmath.cpp checks core/vecmath.hpp on xsimd::sse2 (the test program, baseline) and,
# where the CPU has them, on AVX2+FMA and AVX-512F: the same source compiled as two more objects
# that each export one function (-ffp-contract=off, as the batch kernels). Each renames xsimd's one
# non-template inline function (sin/cos's large-argument reduction) so that no copy built with
# wider instructions is merged into the baseline program (docs/vector-math.md, the ODR trap).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  foreach(part avx2 avx512)
    add_library(test_vecmath_${part} OBJECT test_vecmath.cpp)
    target_compile_features(test_vecmath_${part} PRIVATE cxx_std_20)
    target_include_directories(test_vecmath_${part} PRIVATE ${PROJECT_SOURCE_DIR}/include)
    target_include_directories(test_vecmath_${part} SYSTEM PRIVATE ${XSIMD_INCLUDE_DIR})
    target_link_libraries(test_vecmath_${part} PRIVATE fxsmc_warnings)
    target_sources(test_vecmath PRIVATE $<TARGET_OBJECTS:test_vecmath_${part}>)
  endforeach()
  target_compile_definitions(test_vecmath_avx2 PRIVATE FXSMC_VM_TEST_PART=2)
  target_compile_options(test_vecmath_avx2 PRIVATE -mavx2 -mfma -ffp-contract=off
                         ${FXSMC_GCC_FALSE_WARNINGS})
  target_compile_definitions(test_vecmath_avx512 PRIVATE FXSMC_VM_TEST_PART=3)
  target_compile_options(test_vecmath_avx512 PRIVATE -mavx512f -mavx2 -mfma -ffp-contract=off
                         ${FXSMC_GCC_FALSE_WARNINGS})
  target_compile_definitions(test_vecmath PRIVATE FXSMC_VM_TEST_HAVE_AVX2=1
                             FXSMC_VM_TEST_HAVE_AVX512=1)
endif()
# tests/test_robots.cpp checks DART's dynamics against Orocos KDL reading the same URDF (the
# independent library of issue 17; the library itself does not use KDL). Debian's kdl_parser
# CMake package pulls in ROS's ament; the libraries are found directly.
find_library(FXSMC_KDL_LIB orocos-kdl REQUIRED)
find_library(FXSMC_KDL_PARSER_LIB kdl_parser REQUIRED)
find_library(FXSMC_URDFDOM_LIB urdfdom_model REQUIRED)
find_path(FXSMC_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
target_link_libraries(test_robots PRIVATE ${FXSMC_KDL_PARSER_LIB} ${FXSMC_KDL_LIB}
                      ${FXSMC_URDFDOM_LIB})
target_include_directories(test_robots SYSTEM PRIVATE ${FXSMC_KDL_PARSER_INCLUDE})

# The same sweep under `mpirun -n 2` must write a results.csv byte-identical to one process.
if(FXSMC_WITH_MPI AND FXSMC_MPIEXEC)
  add_test(NAME SweepMpi.TwoRanksMatchOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.sh $<TARGET_FILE:fxsmc_cli> ${FXSMC_MPIEXEC}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_small.toml)
  # OpenMPI's MCA plugins leak at MPI_Finalize (not ours; OpenMPI ships its own suppressions): in
  # the ASan build LeakSanitizer would fail this test on them. ASan's other checks stay on.
  set_tests_properties(SweepMpi.TwoRanksMatchOneProcess PROPERTIES COST 200
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  # The same tune under mpirun -n 2 and -n 3 must write the files of one process.
  add_test(NAME TuneMpi.RanksMatchOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tune.sh $<TARGET_FILE:fxsmc_cli> ${FXSMC_MPIEXEC}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/tune_small.toml)
  set_tests_properties(TuneMpi.RanksMatchOneProcess PROPERTIES COST 200
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# The include-layering check (scripts/check_layers.py, run by make lint) passes on the tree and
# fails on a wrong-way include.
add_test(NAME Layers.WrongWayIncludeFails
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh ${PROJECT_SOURCE_DIR})

# `cmake --install` into a temporary prefix, then the downstream project tests/consumer built
# against it with find_package(fxsmc) and run on the paper case (tests/consumer.sh), with this
# build's compiler, flags (the sanitizers of the ASan build) and compiler launcher (ccache).
add_test(NAME Install.Consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} $<CONFIG>)
set_tests_properties(Install.Consumer PROPERTIES TIMEOUT 300 COST 200 ENVIRONMENT
  "FXSMC_CONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS};FXSMC_CONSUMER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")

# The docs check (scripts/check_docs.py; docs/design.md "The docs check"): every `$ fxsmc ...`
# line of README.md and docs/*.md is run and its output compared with the text, unless tagged
# not-run. Fails with a diff; `scripts/check_docs.py --update` rewrites the expected output.
if(Python_EXECUTABLE)
  set(FXSMC_DOCS_PYTHON ${Python_EXECUTABLE})
else()
  find_program(FXSMC_DOCS_PYTHON python3 REQUIRED)
endif()
add_test(NAME Docs.ExamplesMatch
         COMMAND ${FXSMC_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_docs.py
                 --fxsmc $<TARGET_FILE:fxsmc_cli>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.ExamplesMatch PROPERTIES TIMEOUT 300 COST 200)

# The installed CLI draws its figures: `cmake --install` into a temporary prefix, then from a
# folder outside the source and build trees `fxsmc plot`, `settle`, `tune` and `reproduce` (its
# paper configurations) use the scripts and configurations installed in P/share/fxsmc, found
# relative to the executable (apps/data_dir.hpp; tests/install_plot.sh).
add_test(NAME Install.DrawsFigures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_plot.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${FXSMC_DEFAULT_PYTHON})
set_tests_properties(Install.DrawsFigures PROPERTIES TIMEOUT 120 COST 100 SKIP_RETURN_CODE 77)
