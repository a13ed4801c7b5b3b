add_executable(test_nodes nodes_test.cpp)
target_link_libraries(test_nodes PRIVATE adaptarm::nodes adaptarm::sim GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_nodes PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_nodes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(test_arm arm_test.cpp)
target_link_libraries(test_arm PRIVATE adaptarm::nodes GTest::gtest_main adaptarm_warnings)
target_include_directories(test_arm PRIVATE ${PROJECT_SOURCE_DIR}/nodes/src)  # ArmCore, white-box
target_compile_definitions(test_arm PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_arm DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
