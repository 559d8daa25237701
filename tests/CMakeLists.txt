# Test tiers (HOOMD-style): C++ unit tests in tests/cpp (GoogleTest, one
# executable per file), and Python integration tests in tests/python (pytest,
# run with Debian's /usr/bin/python3).  Validation runs that take minutes are
# marked "validation" in pytest and are off unless SANDSWIM_VALIDATION=1.

find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SANDSWIM_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
foreach(src ${SANDSWIM_CPP_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sandswim_model GTest::gtest GTest::gtest_main)
  # tests of the event-driven engine link it; model tests need only headers
  if(name MATCHES "^test_edmd" AND TARGET sandswim_edmd)
    target_link_libraries(${name} PRIVATE sandswim_edmd)
  endif()
  target_compile_definitions(${name} PRIVATE
    SANDSWIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SANDSWIM_BUILD_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cpp)
endforeach()

# the SSE2 two-lane and the scalar pair-prediction loops take the same
# trajectories, bit for bit (two builds of one program, outputs compared)
if(TARGET sandswim_edmd_scalar)
  add_executable(edmd_lanes cpp/edmd_lanes.cpp)
  target_link_libraries(edmd_lanes PRIVATE sandswim_edmd)
  add_executable(edmd_lanes_scalar cpp/edmd_lanes.cpp)
  target_link_libraries(edmd_lanes_scalar PRIVATE sandswim_edmd_scalar)
  add_test(NAME EdmdLanes.ScalarLoopTakesTheSameTrajectories
           COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:edmd_lanes>
                   -DB=$<TARGET_FILE:edmd_lanes_scalar> -P ${CMAKE_CURRENT_SOURCE_DIR}/cpp/same_output.cmake)
  set_tests_properties(EdmdLanes.ScalarLoopTakesTheSameTrajectories PROPERTIES LABELS cpp)
endif()

# one ctest entry runs the whole pytest suite against this build
add_test(NAME pytest
         COMMAND ${SANDSWIM_PYTHON} -m pytest -q -ra ${CMAKE_CURRENT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(pytest PROPERTIES LABELS python TIMEOUT 3000
  ENVIRONMENT "PYTHONPATH=${SANDSWIM_PYTHON_DIR};SANDSWIM_BUILD=${CMAKE_BINARY_DIR};SANDSWIM_SOURCE=${PROJECT_SOURCE_DIR}")
