add_library(adaptarm_launch STATIC src/process_group.cpp)
add_library(adaptarm::launch ALIAS adaptarm_launch)
target_include_directories(adaptarm_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adaptarm_launch PRIVATE adaptarm_warnings)
