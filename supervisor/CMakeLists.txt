adaptarm_add_library(supervisor STATIC SOURCES src/safety_monitor.cpp src/supervisor.cpp
  PUBLIC Eigen3::Eigen adaptarm::parameters DEPENDS "Eigen3 3.4 NO_MODULE")
