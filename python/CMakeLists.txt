# Python bindings (pybind11 + numpy): the module `motron_sim` (docs/python.md). Optional: skipped
# with a message where pybind11 or the Python headers are missing (scripts/setup.sh installs
# them), and in sanitizer and fuzzing trees (an instrumented module cannot load into the
# system's python3). The module links the project's static libraries, which are therefore
# built position-independent.
option(MOTRON_PYTHON "Build the Python module motron_sim (needs pybind11-dev, python3-dev)" ON)
if(NOT MOTRON_PYTHON OR MOTRON_SANITIZE OR MOTRON_FUZZ)
  return()
endif()

# CI (CI or MOTRON_REQUIRE_DATA set, not 0/false) fails where the module cannot be built.
set(_motron_required OFF)
foreach(_v CI MOTRON_REQUIRE_DATA)
  if(DEFINED ENV{${_v}} AND NOT "$ENV{${_v}}" STREQUAL "" AND NOT "$ENV{${_v}}" STREQUAL "0"
     AND NOT "$ENV{${_v}}" STREQUAL "false")
    set(_motron_required ON)
  endif()
endforeach()

# The system interpreter (Debian's numpy and pytest), not whatever python3 is first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  set(_msg "motron_sim Python module: skipped (needs pybind11-dev and python3-dev, which scripts/setup.sh installs)")
  if(_motron_required)
    message(FATAL_ERROR "${_msg}: required under CI / MOTRON_REQUIRE_DATA=1")
  endif()
  message(STATUS "${_msg}")
  return()
endif()
message(STATUS "motron_sim Python module: Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION}")

# Static libraries linked into a shared module must be compiled with -fPIC.
set_target_properties(motron_forecasting motron_sim motron_render motron_config motron_scenarios
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(motron_sim_py MODULE src/module.cc src/clip_py.cc src/forecaster_py.cc
  src/scenario_py.cc src/alloc_count.cc)
set_target_properties(motron_sim_py PROPERTIES OUTPUT_NAME motron_sim
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(motron_sim_py PRIVATE motron_scenarios motron_sim motron_forecasting)
target_compile_definitions(motron_sim_py PRIVATE MOTRON_VERSION="${PROJECT_VERSION}")

# cmake --install build --prefix P puts it in P/${MOTRON_PYTHON_DIR} (component python).
set(MOTRON_PYTHON_DIR "lib/python3/dist-packages" CACHE STRING
  "Install folder of the Python module, relative to the prefix")
install(TARGETS motron_sim_py LIBRARY DESTINATION ${MOTRON_PYTHON_DIR} COMPONENT python)

if(MOTRON_BUILD_TESTS)
  # pytest through CTest (label python). run_pytest.py skips (exit 77) without numpy or pytest,
  # and fails instead under CI; the tests find the module, the source tree and the motron-sim
  # program through the environment.
  add_test(NAME python_motron_sim
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py
            ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_motron_sim PROPERTIES LABELS python TIMEOUT 900
    SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MOTRON_SOURCE_DIR=${CMAKE_SOURCE_DIR};MOTRON_BINARY_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
