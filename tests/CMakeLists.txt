find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test_*.cpp; every TEST is discovered as its own CTest test.
function(add_fxsmc_test src)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fxsmc GTest::gtest GTest::gmock GTest::gtest_main
                        PkgConfig::MATIO fxsmc_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FXSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FXSMC_CLI="$<TARGET_FILE:fxsmc_cli>")
  add_dependencies(${name} fxsmc_cli)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB FXSMC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FXSMC_TEST_SOURCES})
  add_fxsmc_test(${src})
endforeach()

# The same sweep under `mpirun -n 2` must write a results.csv byte-identical to one process.
if(FXSMC_WITH_MPI AND FXSMC_MPIEXEC)
  add_test(NAME SweepMpi.TwoRanksMatchOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.sh $<TARGET_FILE:fxsmc_cli> ${FXSMC_MPIEXEC}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_small.toml)
endif()
