# The packing-fraction field (issue 12): library sandswim_field (no LAMMPS
# dependency; FFTW3, double precision, Debian's libfftw3-dev) and its Python
# module sandswim._field.  compute packing/grid (src/lammps) links it.

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
endif()
if(FFTW3_FOUND)
  set(_fftw PkgConfig::FFTW3)
else()
  find_path(FFTW3_INCLUDE_DIR fftw3.h)
  find_library(FFTW3_LIBRARY fftw3)
  if(NOT FFTW3_INCLUDE_DIR OR NOT FFTW3_LIBRARY)
    message(FATAL_ERROR "FFTW3 (double precision: fftw3.h, libfftw3) not found: "
                        "apt-get install libfftw3-dev")
  endif()
  add_library(sandswim_fftw3 INTERFACE)
  target_include_directories(sandswim_fftw3 INTERFACE ${FFTW3_INCLUDE_DIR})
  target_link_libraries(sandswim_fftw3 INTERFACE ${FFTW3_LIBRARY})
  set(_fftw sandswim_fftw3)
endif()

add_library(sandswim_field STATIC packing_field.cpp)
target_include_directories(sandswim_field PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandswim_field PUBLIC ${_fftw})
target_compile_options(sandswim_field PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

if(SANDSWIM_BUILD_PYTHON)
  # Debian's interpreter, as a cache entry (src/edmd's find_package leaves an
  # empty one, which a plain variable does not override on a fresh configure)
  set(PYTHON_EXECUTABLE ${SANDSWIM_PYTHON} CACHE FILEPATH "Python for pybind11" FORCE)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    pybind11_add_module(_field MODULE python_module.cpp)
    target_link_libraries(_field PRIVATE sandswim_field)
    set_target_properties(_field PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${SANDSWIM_PYTHON_DIR}/sandswim)
  else()
    message(WARNING "pybind11 not found: the Python module sandswim._field is not built")
  endif()
endif()
