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

# test_plant_no_malloc: the plant sources rebuilt with Eigen's runtime allocation guard (and
# assertions on), so step() allocating anything through Eigen aborts the test.
find_package(orocos_kdl CONFIG REQUIRED)  # imported targets are directory-scoped
find_package(urdfdom CONFIG REQUIRED)
set(plant_dir ${PROJECT_SOURCE_DIR}/plant)
add_executable(test_plant_no_malloc
  test_no_malloc.cpp
  ${plant_dir}/src/arm_model.cpp
  ${plant_dir}/src/two_link_paper_arm.cpp
  ${plant_dir}/src/friction.cpp
  ${plant_dir}/src/disturbance.cpp
  ${plant_dir}/src/simulator.cpp
  ${plant_dir}/src/urdf_arm.cpp)
target_include_directories(test_plant_no_malloc PRIVATE ${plant_dir}/include)
target_compile_definitions(test_plant_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC
                           ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")
target_compile_options(test_plant_no_malloc PRIVATE -UNDEBUG)
target_link_libraries(test_plant_no_malloc PRIVATE Eigen3::Eigen ${orocos_kdl_LIBRARIES}
                      urdfdom::urdfdom_model adaptarm::common GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_plant_no_malloc DISCOVERY_TIMEOUT 60)
