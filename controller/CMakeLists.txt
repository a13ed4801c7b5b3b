add_library(adaptarm_controller
  src/basis.cpp
  src/arm_scales.cpp
  src/config.cpp
  src/controller.cpp
  src/estimator.cpp
  src/estimators.cpp
  src/parameters.cpp
  src/rbf_structured.cpp
  src/sliding_frame.cpp
  src/trajectory.cpp)
add_library(adaptarm::controller ALIAS adaptarm_controller)
target_include_directories(adaptarm_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# adaptarm::plant: only the ArmModel / FrictionModel interfaces (computed torque, Lyapunov M).
target_link_libraries(adaptarm_controller
  PUBLIC Eigen3::Eigen adaptarm::plant
  PRIVATE $<BUILD_INTERFACE:adaptarm::common> adaptarm_warnings)
adaptarm_install_library(adaptarm_controller DEPENDS "Eigen3 3.4 NO_MODULE")

# Tuning / boundary-layer study of docs/control-law.md (uses the plant simulator).
add_executable(controller_study tools/controller_study.cpp)
target_include_directories(controller_study PRIVATE tools)
target_link_libraries(controller_study PRIVATE adaptarm::controller adaptarm::plant adaptarm_warnings)
