# The event-driven engine (issue 4): library sandswim_edmd, CLI sandswim-edmd,
# Python module sandswim._edmd.  No LAMMPS dependency.

add_library(sandswim_edmd STATIC engine.cpp scene.cpp data_file.cpp builders.cpp)
target_include_directories(sandswim_edmd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandswim_edmd PUBLIC sandswim_model)
# sqrt without errno lets the compiler keep it inline in the prediction loops;
# no -ffast-math: the kernels rely on IEEE comparisons and exact rounding.
target_compile_options(sandswim_edmd PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -Wall -Wextra>)
option(SANDSWIM_EDMD_NATIVE "Compile the EDMD kernels for this CPU (-march=native)" OFF)
if(SANDSWIM_EDMD_NATIVE)
  target_compile_options(sandswim_edmd PRIVATE -march=native)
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
