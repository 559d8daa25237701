# Model code both engines include: the stroke schedule, contact parameters,
# the per-stroke file format.  Header-only, no LAMMPS dependency.
add_library(sandswim_model INTERFACE)
target_include_directories(sandswim_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
