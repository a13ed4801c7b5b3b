# test_plant: dynamics properties, friction, disturbances and the RK4 simulator.
add_executable(test_plant
  test_two_link_paper_arm.cpp
  test_friction_disturbance.cpp
  test_simulator.cpp)
target_link_libraries(test_plant PRIVATE adaptarm::plant GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_plant DISCOVERY_TIMEOUT 60)
