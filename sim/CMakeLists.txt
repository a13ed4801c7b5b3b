find_package(Threads REQUIRED)
adaptarm_add_library(sim STATIC
  SOURCES src/plant_runner.cpp src/plant_backend.cpp src/controller_runner.cpp src/closed_loop.cpp src/safety.cpp src/tune.cpp
          src/campaign.cpp
  PUBLIC adaptarm::config adaptarm::metrics adaptarm::controller adaptarm::plant adaptarm::plant_mujoco adaptarm::supervisor
  PRIVATE Threads::Threads
  DEPENDS Threads)
