add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE adaptarm::sim benchmark::benchmark adaptarm_warnings)
target_compile_definitions(bench_sim PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
