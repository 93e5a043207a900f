cmake_minimum_required(VERSION 3.22)
project(blocksim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKSIM_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(BLOCKSIM_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS graph)
find_package(pugixml REQUIRED)
find_package(muparser REQUIRED)

# Warnings for our own targets only.
add_library(blocksim_warnings INTERFACE)
# -Wno-restrict: GCC 12 false positives in std::string concatenation (GCC bug 105329).
target_compile_options(blocksim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_subdirectory(solvers)
add_subdirectory(engine)
add_subdirectory(blocks)
add_subdirectory(blocksim ${PROJECT_BINARY_DIR}/blocksim_api)  # build/blocksim is the command
add_subdirectory(plot)
add_subdirectory(anim)
add_subdirectory(report)
add_subdirectory(cli)
add_subdirectory(examples)
# Python module (python/): only when the interpreter, its headers and pybind11 are installed.
# Debian's interpreter first: scripts/install-deps.sh installs numpy and pytest for it (a pyenv
# or virtualenv python3 earlier on PATH may lack them); -DPython3_EXECUTABLE=... overrides.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# On by default; -DBLOCKSIM_PYTHON=OFF skips the module and its tests without looking for Python.
option(BLOCKSIM_PYTHON "Build the Python module (python/) and its pytest suite" ON)
if(BLOCKSIM_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "Python3 development files or pybind11 not found: no Python module")
  endif()
endif()
include(cmake/install.cmake)
include(cmake/package.cmake)  # cpack -G DEB
# blocksim_add_block_library (a block plugin, docs/adding-a-block.md) in this build too: against
# the shared library target itself (tests/package/plugins/, or a project that adds blocksim as
# a subdirectory).
set(BLOCKSIM_PLUGIN_LINK_TARGET blocksim_shared)
include(cmake/blocksimPlugin.cmake)
if(BLOCKSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BLOCKSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
