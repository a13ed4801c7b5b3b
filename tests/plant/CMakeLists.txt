# test_plant: dynamics properties, friction, disturbances, the RK4 simulator and URDF arms.
add_executable(test_plant
  test_two_link_paper_arm.cpp
  test_friction_disturbance.cpp
  test_simulator.cpp
  test_urdf_arm.cpp
  test_urdf_public.cpp
  test_mujoco_plant.cpp)
target_link_libraries(test_plant PRIVATE adaptarm::plant adaptarm::plant_urdf adaptarm::plant_mujoco GTest::gtest_main
                                         adaptarm_warnings)
target_compile_definitions(test_plant PRIVATE ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")
gtest_discover_tests(test_plant DISCOVERY_TIMEOUT 60)

# test_plant_no_malloc: the plant sources rebuilt with Eigen's runtime allocation guard (and
# assertions on), so step() allocating anything through Eigen aborts the test.
find_package(orocos_kdl CONFIG REQUIRED)  # imported targets are directory-scoped
find_package(urdfdom CONFIG REQUIRED)
find_package(mujoco CONFIG REQUIRED)
adaptarm_add_no_malloc_test(test_plant_no_malloc SOURCES test_no_malloc.cpp
  REBUILD adaptarm_plant adaptarm_plant_urdf adaptarm_plant_mujoco
  LINK ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model mujoco::mujoco)
target_compile_definitions(test_plant_no_malloc PRIVATE ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")

# test_plant_backend: choosing the plant backend from a robot file, the robot-file side of public
# URDFs, and the MuJoCo plant under the closed loop.
add_executable(test_plant_backend test_plant_backend.cpp)
target_link_libraries(test_plant_backend PRIVATE adaptarm::sim adaptarm::config adaptarm::plant_mujoco GTest::gtest_main
                                                 adaptarm_warnings)
target_compile_definitions(test_plant_backend PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
gtest_discover_tests(test_plant_backend DISCOVERY_TIMEOUT 60)
