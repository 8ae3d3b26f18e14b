cmake_minimum_required(VERSION 3.25)
project(motron-sim VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(MOTRON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOTRON_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MOTRON_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MOTRON_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(MOTRON_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; own tree, see scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(MOTRON_NATIVE)
  add_compile_options(-march=native)
endif()
# Instrumented trees keep line tables only (comes after the build type's -g, and the last -g
# wins): with full -g, GCC takes 442 s of CPU for network.cc under ASan and UBSan, against 108 s
# with -g1 (20 s uninstrumented), and the sanitizer tree's build dominated CI. Stack traces still
# name files and lines. Set MOTRON_SANITIZER_DEBUG_FLAG=-g for a debugger session.
if(MOTRON_SANITIZE OR MOTRON_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_motron_gflag "-gline-tables-only")
  else()
    set(_motron_gflag "-g1")
  endif()
  set(MOTRON_SANITIZER_DEBUG_FLAG "${_motron_gflag}" CACHE STRING
      "debug-information flag of sanitizer and fuzzing trees (line tables only by default)")
  add_compile_options(${MOTRON_SANITIZER_DEBUG_FLAG})
endif()
if(MOTRON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOTRON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MOTRON_FUZZ needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the harnesses alone link its main (fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the shared research data lives (never committed). Tests that need it skip when absent.
set(MOTRON_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Path to the shared mocap data")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)

# Debian's MuJoCo config names a qhull include directory that exists only with libqhull-dev;
# setup.sh installs it, so a missing path here means setup was skipped.
find_package(mujoco REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(forecasting)
add_subdirectory(forecasting/config)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(cli)

if(MOTRON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The Python module motron_sim (optional: needs pybind11-dev and python3-dev; docs/python.md).
add_subdirectory(python)
if(MOTRON_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(MOTRON_FUZZ)
  add_subdirectory(fuzz)
endif()
