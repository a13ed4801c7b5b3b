# Real processes over real DDS on loopback: each test runs `adaptarm` children on its own domain.
add_library(adaptarm_stack_harness STATIC stack_harness.cpp)
target_link_libraries(adaptarm_stack_harness PUBLIC adaptarm::transport adaptarm::stack adaptarm::mcap PRIVATE adaptarm::sim adaptarm::config
  adaptarm::transport_all adaptarm_warnings)
target_compile_definitions(adaptarm_stack_harness PRIVATE
  ADAPTARM_EXE="$<TARGET_FILE:adaptarm>" ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
target_include_directories(adaptarm_stack_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(adaptarm_stack_harness adaptarm)

add_executable(test_integration lockstep_test.cpp failure_test.cpp realtime_test.cpp many_arms_test.cpp
  mujoco_lockstep_test.cpp)
target_link_libraries(test_integration PRIVATE adaptarm_stack_harness adaptarm::sim adaptarm::nodes adaptarm::report adaptarm::transport_all
  GTest::gtest_main adaptarm_warnings)
# Multi-process stacks take every core while they run: alone (RUN_SERIAL), so a recorder starved
# by a neighbouring test never decides a result; the fuzzers hold the same lock.
gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
