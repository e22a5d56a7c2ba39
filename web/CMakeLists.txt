# The browser build (issue 18): fxsmc's library compiled to WebAssembly with Debian's emscripten
# (em++), for the page in web/src. Configure with `cmake --preset wasm` from web/ (make web).
# The same sources as the native library; left out are the parts whose libraries Debian ships
# only as native code: matio (output.mat), muParser (expression plants and references), tinyxml2
# and DART (URDF robots), pagmo (tune), MPI and the x86 batch kernels. web/wasm/unavailable.cpp
# refuses those features with a configuration error naming the key.
cmake_minimum_required(VERSION 3.25)
project(fxsmc_web VERSION 0.1.0 LANGUAGES CXX)

if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with emscripten: cmake --preset wasm (from web/)")
endif()
get_filename_component(FXSMC_ROOT ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)

# The header-only libraries, from Debian's /usr/include through links: adding /usr/include
# itself would put glibc's headers in front of emscripten's libc.
set(FXSMC_WEB_INCLUDE ${PROJECT_BINARY_DIR}/include-debian)
file(MAKE_DIRECTORY ${FXSMC_WEB_INCLUDE})
foreach(dir eigen3/Eigen eigen3/unsupported fmt toml++ nlohmann)
  get_filename_component(leaf ${dir} NAME)
  if(NOT EXISTS /usr/include/${dir})
    message(FATAL_ERROR "/usr/include/${dir} is missing: run scripts/deps.sh")
  endif()
  file(CREATE_LINK /usr/include/${dir} ${FXSMC_WEB_INCLUDE}/${leaf} SYMBOLIC)
endforeach()

set(FXSMC_WEB_SOURCES
    core/error.cpp core/module.cpp core/stop.cpp
    control/bounds.cpp control/known_input.cpp control/levant.cpp control/params.cpp
    control/sampled_controller.cpp
    sim/engine.cpp sim/measurement.cpp
    metrics/metrics.cpp
    io/config.cpp io/file_kind.cpp io/output.cpp io/schema.cpp
    study/onerun.cpp study/run.cpp study/run_urdf.cpp study/watch.cpp)
list(TRANSFORM FXSMC_WEB_SOURCES PREPEND ${FXSMC_ROOT}/src/)

add_executable(fxsmc_wasm wasm/fxsmc_wasm.cpp wasm/unavailable.cpp ${FXSMC_WEB_SOURCES})
set_target_properties(fxsmc_wasm PROPERTIES OUTPUT_NAME fxsmc SUFFIX ".js"
                                            RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/wasm)
target_compile_features(fxsmc_wasm PRIVATE cxx_std_20)
target_include_directories(fxsmc_wasm PRIVATE ${FXSMC_ROOT}/include ${FXSMC_ROOT}/src)
target_include_directories(fxsmc_wasm SYSTEM PRIVATE ${FXSMC_WEB_INCLUDE})
# FMT_HEADER_ONLY: Debian's libfmt is a native library. -fno-math-errno as the native build.
target_compile_definitions(fxsmc_wasm PRIVATE FMT_HEADER_ONLY=1 FXSMC_VERSION="${PROJECT_VERSION}"
                           FXSMC_WASM=1 FXSMC_MODULE_DIR_BUILD="" FXSMC_MODULE_DIR_INSTALL=""
                           FXSMC_LIBDIR="lib")
target_compile_options(fxsmc_wasm PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror
                       -fno-math-errno -fexceptions)
target_link_options(fxsmc_wasm PRIVATE --bind -fexceptions -sMODULARIZE=1 -sEXPORT_NAME=createFxsmc
                    -sENVIRONMENT=worker,node -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0
                    -sINITIAL_MEMORY=33554432)
