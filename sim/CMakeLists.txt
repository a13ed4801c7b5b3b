find_package(Threads REQUIRED)
add_library(adaptarm_sim STATIC src/plant_runner.cpp src/controller_runner.cpp src/closed_loop.cpp src/safety.cpp src/tune.cpp)
add_library(adaptarm::sim ALIAS adaptarm_sim)
target_include_directories(adaptarm_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(adaptarm_sim PUBLIC adaptarm::config adaptarm::metrics adaptarm::controller adaptarm::plant adaptarm::supervisor
  PRIVATE Threads::Threads adaptarm_warnings)
adaptarm_install_library(adaptarm_sim DEPENDS Threads)
