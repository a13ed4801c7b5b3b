add_executable(test_nodes nodes_test.cpp node_channels_test.cpp)
target_link_libraries(test_nodes PRIVATE adaptarm::nodes adaptarm::sim GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_nodes PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_nodes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(test_arm arm_test.cpp)
target_link_libraries(test_arm PRIVATE adaptarm::nodes $<BUILD_INTERFACE:adaptarm::common> GTest::gtest_main adaptarm_warnings)
target_include_directories(test_arm PRIVATE ${PROJECT_SOURCE_DIR}/nodes/src)  # ArmCore, white-box
target_compile_definitions(test_arm PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_arm DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The nodes' per-step path on their loop threads: no allocation there after start-up (every
# malloc counted: tests/support/allocation_counter.cpp interposes glibc's for this executable).
add_executable(test_node_loops loop_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_include_directories(test_node_loops PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_node_loops PRIVATE adaptarm::nodes adaptarm::sim GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_node_loops PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_node_loops DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
