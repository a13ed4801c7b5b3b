add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE adaptarm::controller adaptarm::plant adaptarm_warnings
  benchmark::benchmark)
