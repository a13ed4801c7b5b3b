add_library(adaptarm_metrics STATIC src/run_metrics.cpp src/tables.cpp)
add_library(adaptarm::metrics ALIAS adaptarm_metrics)
target_include_directories(adaptarm_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adaptarm_metrics PUBLIC Eigen3::Eigen PRIVATE adaptarm_warnings)
