adaptarm_add_library(metrics STATIC SOURCES src/run_metrics.cpp src/tables.cpp
  PUBLIC Eigen3::Eigen DEPENDS "Eigen3 3.4 NO_MODULE")
