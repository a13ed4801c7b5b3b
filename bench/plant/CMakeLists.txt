# bench_plant: cost of one 1 ms control period of the 2-link paper arm and the 2/3/7/16-joint URDF arms.
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE adaptarm::plant adaptarm::plant_urdf benchmark::benchmark
                                          adaptarm_warnings)
target_compile_definitions(bench_plant PRIVATE ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")

# bench_mujoco_plant: the same 1 ms period on the MuJoCo plant (2, 7 and 16 joints).
add_executable(bench_mujoco_plant bench_mujoco_plant.cpp)
target_link_libraries(bench_mujoco_plant PRIVATE adaptarm::plant_mujoco adaptarm::plant_urdf benchmark::benchmark
                                                 adaptarm_warnings)
target_compile_definitions(bench_mujoco_plant PRIVATE ADAPTARM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/config/robots")
