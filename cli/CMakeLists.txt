find_package(CLI11 REQUIRED)
add_executable(adaptarm src/main.cpp src/cmd_sim.cpp src/series_writer.cpp)
target_link_libraries(adaptarm PRIVATE adaptarm::sim adaptarm::config adaptarm::metrics CLI11::CLI11 adaptarm_warnings)
