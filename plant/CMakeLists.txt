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
target_link_libraries(adaptarm_plant PUBLIC Eigen3::Eigen PRIVATE adaptarm_warnings)
