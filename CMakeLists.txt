cmake_minimum_required(VERSION 3.16)
project(sandswim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SANDSWIM_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(SANDSWIM_BUILD_LAMMPS "Build the LAMMPS plugin and launcher" ON)
option(SANDSWIM_BUILD_PYTHON "Build the Python package (pybind11 EDMD binding)" ON)
set(LAMMPS_SOURCE_DIR "" CACHE PATH
    "LAMMPS source tree (or its src/) of the installed version; empty: headers from Debian's source package")

set(SANDSWIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Debian's python3 (the one that sees python3-lammps, numpy, pytest)
set(SANDSWIM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter for tests and tools")

add_subdirectory(src/model)
add_subdirectory(src/edmd)
add_subdirectory(src/field)
if(SANDSWIM_BUILD_LAMMPS)
  add_subdirectory(src/lammps)
endif()
add_subdirectory(src/python)

if(SANDSWIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
