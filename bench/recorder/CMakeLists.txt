# bench_recorder: MCAP write throughput (SPEC §10: >= 200 000 messages/s with zstd).
add_executable(bench_recorder bench_recorder.cpp)
target_include_directories(bench_recorder PRIVATE ${PROJECT_SOURCE_DIR}/tests/recorder)  # cdr_samples.hpp
target_link_libraries(bench_recorder PRIVATE adaptarm::mcap benchmark::benchmark adaptarm_warnings)
