add_executable(test_metrics metrics_test.cpp)
target_link_libraries(test_metrics PRIVATE adaptarm::metrics GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_metrics DISCOVERY_TIMEOUT 60)
