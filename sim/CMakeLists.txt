find_package(Threads REQUIRED)
adaptarm_add_library(sim STATIC
  SOURCES src/plant_runner.cpp src/controller_runner.cpp src/closed_loop.cpp src/safety.cpp src/tune.cpp
  PUBLIC adaptarm::config adaptarm::metrics adaptarm::controller adaptarm::plant adaptarm::supervisor
  PRIVATE Threads::Threads
  DEPENDS Threads)
