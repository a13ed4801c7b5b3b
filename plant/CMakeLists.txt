# adaptarm_plant: arm dynamics, friction, disturbances, RK4 simulator (Eigen only).
adaptarm_add_library(plant
  SOURCES src/arm_model.cpp src/two_link_paper_arm.cpp src/friction.cpp src/disturbance.cpp src/simulator.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "Eigen3 3.4 NO_MODULE")

# adaptarm_plant_urdf: an ArmModel of a URDF chain. kdl_parser is ROS-only in Debian, so the
# KDL::Chain is built from urdfdom's model in src/urdf_arm.cpp.
find_package(orocos_kdl CONFIG REQUIRED)
find_package(urdfdom CONFIG REQUIRED)
adaptarm_add_library(plant_urdf
  SOURCES src/urdf_arm.cpp src/chain_dynamics.cpp
  PUBLIC adaptarm_plant
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "orocos_kdl CONFIG" "urdfdom CONFIG")
target_include_directories(adaptarm_plant_urdf SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# adaptarm_plant_mujoco: the arm stepped by MuJoCo (a second plant backend); its own target so
# adaptarm_plant stays Eigen-only. mujocoConfig.cmake finds qhull's headers and OpenGL.
find_package(mujoco CONFIG REQUIRED)
adaptarm_add_library(plant_mujoco
  SOURCES src/mujoco_simulator.cpp
  PUBLIC adaptarm_plant
  PRIVATE mujoco::mujoco $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "mujoco CONFIG")
