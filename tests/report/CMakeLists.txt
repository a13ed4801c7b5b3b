# test_report: recordings → series, markers, metrics (also against `adaptarm sim` through a real
# lockstep stack), info, plots, and replay over the in-memory backend with a fake clock; on
# recordings of real stacks: info, sim --from, the replay round trip, record's overwrite refusal.
add_executable(test_report
  synthetic_recording.cpp
  series_test.cpp
  info_test.cpp
  plots_test.cpp
  replay_test.cpp
  report_vs_sim_test.cpp
  realtime_series_test.cpp
  recording_roundtrip_test.cpp
  run_chain_rerun_test.cpp
  recorded_plant_test.cpp)
target_link_libraries(test_report PRIVATE adaptarm::report adaptarm::sim adaptarm::config adaptarm::transport_all
  adaptarm_stack_harness
  GTest::gtest_main adaptarm_warnings)
target_compile_definitions(test_report PRIVATE
  ADAPTARM_EXE="$<TARGET_FILE:adaptarm>" ADAPTARM_CONFIG_DIR="${ADAPTARM_CONFIG_DIR}")
add_dependencies(test_report adaptarm)
gtest_discover_tests(test_report DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
