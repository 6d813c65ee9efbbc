cmake_minimum_required(VERSION 3.25)
project(kerb VERSION 0.1.0 LANGUAGES CXX)

# Release with -O3 -march=native unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KERB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(KERB_NATIVE "Optimise for this machine (-march=native)" ON)
option(KERB_BUILD_TESTS "Build the test suite" ON)
option(KERB_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)
# The Python module needs pybind11 and Python's headers; an ASan build cannot be loaded by an
# uninstrumented interpreter, so it builds none.
if(KERB_SANITIZE)
  set(KERB_PYTHON_DEFAULT OFF)
else()
  set(KERB_PYTHON_DEFAULT ON)
endif()
option(KERB_PYTHON "Build the Python module kerb (python/)" ${KERB_PYTHON_DEFAULT})

include(GNUInstallDirs)
include(cmake/KerbWarnings.cmake)
include(cmake/KerbDependencies.cmake)
set(KERB_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
configure_file(cmake/version.h.in ${KERB_GENERATED_DIR}/kerb/version.h @ONLY)

add_subdirectory(env)
add_subdirectory(optim)
add_subdirectory(ppo)
add_subdirectory(studies)

if(KERB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KERB_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/KerbInstall.cmake)
