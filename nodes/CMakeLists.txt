find_package(spdlog REQUIRED)
# The processes' logic: each node wires one library to the transport under the stack policy
# (adaptarm::stack). Vendor-neutral: it links adaptarm::transport only; executables add
# adaptarm::transport_all.
adaptarm_add_library(nodes STATIC
  SOURCES src/node_support.cpp src/arm_interface.cpp src/arm_safety.cpp
          src/sim_arm.cpp src/arm_core.cpp src/lockstep_loop.cpp src/realtime_loop.cpp src/arm_node.cpp
          src/controller_node.cpp src/supervisor_node.cpp src/recorder_node.cpp src/ros2_joint_states.cpp
  PUBLIC adaptarm::stack adaptarm::sim adaptarm::config adaptarm::supervisor adaptarm::transport adaptarm::recording_metadata
         adaptarm::frames spdlog::spdlog
  DEPENDS spdlog)
