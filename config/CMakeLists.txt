find_package(yaml-cpp REQUIRED)
adaptarm_add_library(config STATIC
  SOURCES src/yaml_reader.cpp src/disturbance_reader.cpp src/friction_reader.cpp src/robot_config.cpp src/scenario_config.cpp
          src/controller_config.cpp src/run_config.cpp src/stack_config.cpp src/tune_grid.cpp
          src/plant_substep.cpp src/campaign_config.cpp src/arm_parameters.cpp
  PUBLIC adaptarm::plant adaptarm::plant_urdf adaptarm::controller
  PRIVATE yaml-cpp
  DEPENDS yaml-cpp)
# Tests and tools find the shipped YAML files here.
set(ADAPTARM_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
