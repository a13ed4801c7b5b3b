adaptarm_add_library(supervisor STATIC SOURCES src/safety_monitor.cpp
  PUBLIC Eigen3::Eigen DEPENDS "Eigen3 3.4 NO_MODULE")
