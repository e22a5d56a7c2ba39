# The fxsmc Python package: the compiled module _fxsmc (pybind11) plus the pure-Python part,
# assembled in ${PROJECT_BINARY_DIR}/python/fxsmc so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import fxsmc"
# works from the repository root. `pip install --no-build-isolation ./python` (pyproject.toml,
# setup.py) installs it into an environment; `cmake --install build --component python` into
# FXSMC_PYTHON_INSTALL_DIR.
set(FXSMC_PY_PKG ${PROJECT_BINARY_DIR}/python/fxsmc)

file(GLOB FXSMC_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_fxsmc MODULE ${FXSMC_PY_SOURCES})
target_link_libraries(_fxsmc PRIVATE fxsmc fxsmc_json fxsmc_warnings)
target_compile_definitions(_fxsmc PRIVATE FXSMC_VERSION="${PROJECT_VERSION}")
set_target_properties(_fxsmc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FXSMC_PY_PKG})
# The static core library goes into a shared module: position-independent code.
set_target_properties(fxsmc PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Pure-Python files and the paper's configurations, copied next to the module (re-copied when
# they change: configure_file makes them configure dependencies).
file(GLOB FXSMC_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fxsmc/*.py)
file(GLOB FXSMC_PAPER_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper/*.toml)
foreach(f ${FXSMC_PY_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${FXSMC_PY_PKG}/${n} COPYONLY)
endforeach()
foreach(f ${FXSMC_PAPER_CONFIGS})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${FXSMC_PY_PKG}/configs/paper/${n} COPYONLY)
endforeach()

set(FXSMC_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the fxsmc package (relative to CMAKE_INSTALL_PREFIX, or absolute)")
install(TARGETS _fxsmc LIBRARY DESTINATION ${FXSMC_PYTHON_INSTALL_DIR}/fxsmc COMPONENT python)
install(FILES ${FXSMC_PY_FILES} DESTINATION ${FXSMC_PYTHON_INSTALL_DIR}/fxsmc COMPONENT python)
install(FILES ${FXSMC_PAPER_CONFIGS} DESTINATION ${FXSMC_PYTHON_INSTALL_DIR}/fxsmc/configs/paper COMPONENT python)

if(FXSMC_BUILD_TESTS)
  # `make test` runs pytest once, against the package as a user installs it: the fixture
  # python_install makes the venv ${PROJECT_BINARY_DIR}/venv (--system-site-packages, offline) and
  # pip-installs ./python into it, reusing this build folder (FXSMC_CMAKE_BUILD_DIR); pytest
  # then runs with the venv's interpreter and no PYTHONPATH. FXSMC_CLI lets the tests compare
  # with the CLI.
  set(FXSMC_VENV ${PROJECT_BINARY_DIR}/venv)
  add_test(NAME python_install
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_venv.py ${FXSMC_VENV}
                   ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_install PROPERTIES FIXTURES_SETUP fxsmc_venv TIMEOUT 1200)
  # (`cmake -E env` starts it: the venv's python does not exist before the fixture has run.)
  add_test(NAME python_pytest
           COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH
                   ${FXSMC_VENV}/bin/python -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES
    FIXTURES_REQUIRED fxsmc_venv
    ENVIRONMENT "FXSMC_CLI=$<TARGET_FILE:fxsmc_cli>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
endif()
