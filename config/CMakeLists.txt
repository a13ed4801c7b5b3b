find_package(yaml-cpp REQUIRED)
add_library(adaptarm_config STATIC
  src/yaml_reader.cpp
  src/disturbance_reader.cpp
  src/robot_config.cpp
  src/scenario_config.cpp
  src/controller_config.cpp
  src/run_config.cpp
  src/stack_config.cpp
  src/tune_grid.cpp)
add_library(adaptarm::config ALIAS adaptarm_config)
target_include_directories(adaptarm_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(adaptarm_config
  PUBLIC adaptarm::plant adaptarm::plant_urdf adaptarm::controller
  PRIVATE yaml-cpp adaptarm_warnings)
adaptarm_install_library(adaptarm_config DEPENDS yaml-cpp)
# Tests and tools find the shipped YAML files here.
set(ADAPTARM_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
