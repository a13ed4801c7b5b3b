# test_plant: dynamics properties, friction, disturbances, the RK4 simulator and URDF arms.
add_executable(test_plant
  test_two_link_paper_arm.cpp
  test_friction_disturbance.cpp
  test_simulator.cpp
  test_urdf_arm.cpp)
target_link_libraries(test_plant PRIVATE adaptarm::plant adaptarm::plant_urdf GTest::gtest_main
                                         adaptarm_warnings)
target_compile_definitions(test_plant PRIVATE ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")
gtest_discover_tests(test_plant DISCOVERY_TIMEOUT 60)
