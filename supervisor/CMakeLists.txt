add_library(adaptarm_supervisor STATIC src/safety_monitor.cpp)
add_library(adaptarm::supervisor ALIAS adaptarm_supervisor)
target_include_directories(adaptarm_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adaptarm_supervisor PUBLIC Eigen3::Eigen PRIVATE adaptarm_warnings)
