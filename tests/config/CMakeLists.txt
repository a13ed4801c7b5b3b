add_executable(test_config config_test.cpp parameter_table_test.cpp)
target_link_libraries(test_config PRIVATE adaptarm::config $<BUILD_INTERFACE:adaptarm::common> GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_config PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)
