add_executable(test_sim closed_loop_test.cpp tune_test.cpp arms_test.cpp friction_arms_test.cpp nominal_friction_test.cpp)
target_link_libraries(test_sim PRIVATE adaptarm::sim GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_sim PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)
