add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE adaptarm::controller adaptarm::plant adaptarm::plant_urdf adaptarm_warnings
  benchmark::benchmark)
target_compile_definitions(bench_controller PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
