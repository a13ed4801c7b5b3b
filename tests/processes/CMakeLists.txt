# What the README promises of the processes (plant clamp and safe mode, supervisor e-stops,
# launch on Ctrl-C and on a crash, a SIGKILLed recorder, a bridge client too slow), on real processes over Cyclone DDS
# (domains 61..68), with the test as the peer a case needs.
# A raw WebSocket client stalls on purpose against `adaptarm bridge` (domain 68).
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_processes process_promises_test.cpp slow_client_test.cpp)
target_link_libraries(test_processes PRIVATE adaptarm_stack_harness adaptarm::nodes adaptarm::mcap adaptarm::transport_all
  nlohmann_json::nlohmann_json GTest::gtest_main adaptarm_warnings)
# Multi-process stacks: alone, like tests/integration.
gtest_discover_tests(test_processes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
