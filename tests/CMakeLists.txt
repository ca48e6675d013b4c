find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit and physics tests of the core.
add_executable(core_tests
  core/contact/hertz_impact_test.cpp
  core/contact/restitution_test.cpp
  core/contact/oblique_impact_test.cpp
  core/engine/periodic_contact_test.cpp
  core/engine/energy_test.cpp
  core/engine/determinism_test.cpp
  core/engine/neighbor_test.cpp
  core/engine/wall_motion_test.cpp
  core/io/units_test.cpp
  core/io/scenario_errors_test.cpp
)
target_link_libraries(core_tests PRIVATE caldem_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE CALDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

# End-to-end: the caldem program on scenario files.
add_test(NAME e2e.run_default COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_default
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/run_default.cmake)
set_tests_properties(e2e.run_default PROPERTIES LABELS "e2e;slow")
