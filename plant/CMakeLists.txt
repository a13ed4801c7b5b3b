# adaptarm_plant: arm dynamics, friction, disturbances, RK4 simulator (Eigen only).
add_library(adaptarm_plant
  src/arm_model.cpp
  src/two_link_paper_arm.cpp
  src/friction.cpp
  src/disturbance.cpp
  src/simulator.cpp)
add_library(adaptarm::plant ALIAS adaptarm_plant)
target_include_directories(adaptarm_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(adaptarm_plant PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:adaptarm::common> adaptarm_warnings)
adaptarm_install_library(adaptarm_plant DEPENDS "Eigen3 3.4 NO_MODULE")

# adaptarm_plant_urdf: an ArmModel of a URDF chain. kdl_parser is ROS-only in Debian, so the
# KDL::Chain is built from urdfdom's model in src/urdf_arm.cpp.
find_package(orocos_kdl CONFIG REQUIRED)
find_package(urdfdom CONFIG REQUIRED)
add_library(adaptarm_plant_urdf src/urdf_arm.cpp)
add_library(adaptarm::plant_urdf ALIAS adaptarm_plant_urdf)
target_link_libraries(adaptarm_plant_urdf
  PUBLIC adaptarm_plant
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model $<BUILD_INTERFACE:adaptarm::common> adaptarm_warnings)
target_include_directories(adaptarm_plant_urdf SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
adaptarm_install_library(adaptarm_plant_urdf DEPENDS "orocos_kdl CONFIG" "urdfdom CONFIG")
