if(NOT ADAPTARM_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
# One benchmark source per component, built only when the component is.
adaptarm_add_subdirectories(${ADAPTARM_COMPONENTS})

# Every bench runs in CI, briefly, so a stale one cannot hide (SPEC §10): each Google Benchmark
# executable with a tiny minimum time (every benchmark runs a few iterations), and each bench run
# file through `adaptarm sim` (its robot, controller and scenario load, its gains pass the
# discrete-time check, its closed loop runs; a few seconds of simulated time each).
foreach(bench bench_plant bench_controller bench_sim bench_recorder)
  if(TARGET ${bench})
    add_test(NAME bench_smoke.${bench} COMMAND ${bench} --benchmark_min_time=0.0001)
  endif()
endforeach()
if(TARGET adaptarm)
  file(GLOB bench_runs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/run_*.yaml)
  foreach(run ${bench_runs})
    get_filename_component(run_name ${run} NAME_WE)
    get_filename_component(run_dir ${run} DIRECTORY)
    get_filename_component(run_dir ${run_dir} NAME)
    add_test(NAME bench_config.${run_dir}.${run_name} COMMAND adaptarm sim ${run})
  endforeach()
endif()
