# The event-driven engine (issue 4): library sandswim_edmd, CLI sandswim-edmd,
# Python module sandswim._edmd.  No LAMMPS dependency.

option(SANDSWIM_EDMD_NATIVE "Compile the EDMD kernels for this CPU (-march=native)" OFF)

function(sandswim_edmd_library name)
  add_library(${name} STATIC engine.cpp setup.cpp checkpoint.cpp swimmer.cpp watchdog.cpp driven.cpp
              intervals.cpp
              scene.cpp data_file.cpp builders.cpp)
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC sandswim_model)
  # sqrt without errno lets the compiler keep it inline in the prediction
  # loops; no -ffast-math: the kernels rely on IEEE comparisons and rounding.
  # No fused multiply-adds either (GCC fuses by default wherever FMA exists,
  # e.g. with SANDSWIM_EDMD_NATIVE, and not alike in every kernel): every
  # kernel, the SSE2 and the scalar prediction loops and every CPU then
  # round alike, bit for bit.
  target_compile_options(${name} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -ffp-contract=off -Wall -Wextra>)
  if(SANDSWIM_EDMD_NATIVE)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
endfunction()

sandswim_edmd_library(sandswim_edmd)
# the benchmark's reference build: only the kernel without effects exists
# (bench/features_off.sh compares it with the engine)
sandswim_edmd_library(sandswim_edmd_flat_only)
target_compile_definitions(sandswim_edmd_flat_only PRIVATE SANDSWIM_EDMD_FLAT_ONLY)
# the prediction loop without its SSE2 two-lane part, for the test that
# both take the same trajectories (tests/cpp/edmd_lanes.cpp)
if(SANDSWIM_BUILD_TESTS)
  sandswim_edmd_library(sandswim_edmd_scalar)
  target_compile_definitions(sandswim_edmd_scalar PRIVATE SANDSWIM_EDMD_SCALAR)
endif()

add_executable(sandswim-edmd main.cpp)
target_link_libraries(sandswim-edmd PRIVATE sandswim_edmd)

if(SANDSWIM_BUILD_PYTHON)
  # Debian's interpreter, the one the tests run
  if(NOT PYTHON_EXECUTABLE)
    set(PYTHON_EXECUTABLE ${SANDSWIM_PYTHON})
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    pybind11_add_module(_edmd MODULE python_module.cpp)
    target_link_libraries(_edmd PRIVATE sandswim_edmd)
    set_target_properties(_edmd PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${SANDSWIM_PYTHON_DIR}/sandswim)
  else()
    message(WARNING "pybind11 not found: the Python module sandswim._edmd is not built")
  endif()
endif()
