add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE adaptarm::controller adaptarm::plant adaptarm::plant_urdf adaptarm_warnings
  benchmark::benchmark)
target_compile_definitions(bench_controller PRIVATE ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
# controller/src: the laws' private weight kernels (the weight_passes rows: the step's floor).
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/controller/src)
