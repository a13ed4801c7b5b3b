# adaptarm_bridge: the Foxglove WebSocket protocol server over the stack's topics (SPEC §12).
# Debian 12: libwebsocketpp-dev on standalone Asio (libasio-dev), nlohmann-json3-dev.
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_path(WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
find_path(ASIO_INCLUDE asio.hpp)
if(NOT WEBSOCKETPP_INCLUDE OR NOT ASIO_INCLUDE)
  message(FATAL_ERROR "adaptarm bridge needs libwebsocketpp-dev and libasio-dev (tools/setup.sh installs them)")
endif()

# The protocol texts and the parameter mapping: no sockets, no DDS (unit-tested alone).
adaptarm_add_library(bridge_protocol STATIC SOURCES src/protocol.cpp src/parameter_bridge.cpp
  PUBLIC adaptarm::transport PRIVATE nlohmann_json::nlohmann_json)

# idl/ros2_joint_state.idl as the omgidl schema of the optional rt/joint_states channel.
set(ROS2_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/ros2_joint_state.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ROS2_IDL_FILE})
file(READ ${ROS2_IDL_FILE} ROS2_IDL_TEXT)
configure_file(src/ros2_idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2_idl_text.cpp @ONLY)

adaptarm_add_library(bridge STATIC
  SOURCES src/ws_server.cpp src/bridge_node.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2_idl_text.cpp
  PUBLIC adaptarm_bridge_protocol adaptarm::stack adaptarm::mcap adaptarm::frames PRIVATE spdlog::spdlog)
target_include_directories(adaptarm_bridge SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE} ${ASIO_INCLUDE})
target_compile_definitions(adaptarm_bridge PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
