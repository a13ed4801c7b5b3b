# adaptarm transport: vendor-neutral interface + in-memory backend, and one backend library per
# DDS vendor found. Vendor headers are only seen by src/fastdds and src/cyclonedds.

adaptarm_add_library(transport
  SOURCES src/cdr.cpp src/cdr_layout.cpp src/ros2_joint_state.cpp src/qos.cpp src/messages.cpp src/participant.cpp src/deadline_watchdog.cpp
          src/in_memory.cpp
  PUBLIC Threads::Threads
  PRIVATE $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS Threads)

set(ADAPTARM_IDL ${PROJECT_SOURCE_DIR}/idl/adaptarm.idl)
set(ADAPTARM_TRANSPORT_BACKENDS "")

# ---- Fast DDS 2.9 (CMake package still named fastrtps; its targets have no namespace) ----------
if(ADAPTARM_WITH_FASTDDS)
  find_package(fastcdr QUIET)
  find_package(fastrtps QUIET)
endif()
if(ADAPTARM_WITH_FASTDDS AND fastrtps_FOUND AND fastcdr_FOUND)
  add_library(adaptarm_transport_fastdds src/fastdds/fastdds_participant.cpp)
  target_link_libraries(adaptarm_transport_fastdds
    PUBLIC adaptarm_transport PRIVATE fastrtps fastcdr adaptarm_warnings)
  list(APPEND ADAPTARM_TRANSPORT_BACKENDS adaptarm_transport_fastdds)
  adaptarm_install_library(adaptarm_transport_fastdds DEPENDS fastcdr fastrtps)

  # fastddsgen's own serializer, generated WITHOUT -typeobject (its TYPE_INFORMATION breaks
  # Cyclone 0.10 discovery). The backend writes our CDR bytes; these generated types are the
  # reference the conformance test compares them with. The module is renamed (adaptarm ->
  # adaptarm_fastddsgen) so the generated classes never share a name with adaptarm::msg.
  set(FASTGEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
  set(FASTGEN_IDL ${FASTGEN_DIR}/adaptarm_fastddsgen.idl)
  add_custom_command(
    OUTPUT ${FASTGEN_DIR}/adaptarm_fastddsgen.cxx ${FASTGEN_DIR}/adaptarm_fastddsgenPubSubTypes.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FASTGEN_DIR}
    COMMAND ${CMAKE_COMMAND} -DIN=${ADAPTARM_IDL} -DOUT=${FASTGEN_IDL} -DMODULE=adaptarm_fastddsgen
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rename_idl_module.cmake
    COMMAND fastddsgen -replace -d ${FASTGEN_DIR} ${FASTGEN_IDL}
    DEPENDS ${ADAPTARM_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rename_idl_module.cmake
    COMMENT "fastddsgen (no -typeobject): reference types for the CDR conformance test"
    VERBATIM)
  add_library(adaptarm_fastdds_reference_types STATIC
    ${FASTGEN_DIR}/adaptarm_fastddsgen.cxx ${FASTGEN_DIR}/adaptarm_fastddsgenPubSubTypes.cxx)
  target_include_directories(adaptarm_fastdds_reference_types SYSTEM PUBLIC ${FASTGEN_DIR})
  target_link_libraries(adaptarm_fastdds_reference_types PUBLIC fastrtps fastcdr)
elseif(ADAPTARM_WITH_FASTDDS)
  message(STATUS "adaptarm transport: Fast DDS (fastrtps, fastcdr) not found, backend not built")
endif()

# ---- Cyclone DDS 0.10 (C API; Debian ships no cyclonedds-cxx) ----------------------------------
if(ADAPTARM_WITH_CYCLONEDDS)
  find_package(CycloneDDS QUIET)
endif()
if(ADAPTARM_WITH_CYCLONEDDS AND CycloneDDS_FOUND)
  # idlc writes adaptarm.h/.c into this directory (fastddsgen's output lives in ./fastddsgen and is
  # named differently, so the two generators' headers cannot be confused). The .c is compiled as C.
  idlc_generate(TARGET adaptarm_cyclonedds_idl FILES ${ADAPTARM_IDL}
                WARNINGS no-implicit-extensibility)
  # ROS 2's sensor_msgs/JointState (the opt-in rt/joint_states), as ros2_joint_state.h/.c
  idlc_generate(TARGET adaptarm_cyclonedds_ros2_idl FILES ${PROJECT_SOURCE_DIR}/idl/ros2_joint_state.idl
                WARNINGS no-implicit-extensibility)
  # Installed only as the backend's link dependency: the generated headers stay in the build tree.
  add_library(adaptarm_cyclonedds_types STATIC)
  target_link_libraries(adaptarm_cyclonedds_types
                        PRIVATE $<BUILD_INTERFACE:adaptarm_cyclonedds_idl> $<BUILD_INTERFACE:adaptarm_cyclonedds_ros2_idl>
                        PUBLIC CycloneDDS::ddsc)
  target_include_directories(adaptarm_cyclonedds_types SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
  adaptarm_install_library(adaptarm_cyclonedds_types DEPENDS CycloneDDS)

  add_library(adaptarm_transport_cyclonedds src/cyclonedds/cyclonedds_participant.cpp)
  target_link_libraries(adaptarm_transport_cyclonedds
    PUBLIC adaptarm_transport PRIVATE adaptarm_cyclonedds_types CycloneDDS::ddsc adaptarm_warnings)
  list(APPEND ADAPTARM_TRANSPORT_BACKENDS adaptarm_transport_cyclonedds)
  adaptarm_install_library(adaptarm_transport_cyclonedds DEPENDS CycloneDDS)
elseif(ADAPTARM_WITH_CYCLONEDDS)
  message(STATUS "adaptarm transport: CycloneDDS not found, backend not built")
endif()

# ---- every built backend, registered by register_builtin_backends() ----------------------------
add_library(adaptarm_transport_all STATIC src/builtin_backends.cpp)
add_library(adaptarm::transport_all ALIAS adaptarm_transport_all)
target_include_directories(adaptarm_transport_all PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(adaptarm_transport_all
  PUBLIC adaptarm_transport ${ADAPTARM_TRANSPORT_BACKENDS} PRIVATE adaptarm_warnings)
if(TARGET adaptarm_transport_fastdds)
  target_compile_definitions(adaptarm_transport_all PRIVATE ADAPTARM_HAVE_FASTDDS)
endif()
if(TARGET adaptarm_transport_cyclonedds)
  target_compile_definitions(adaptarm_transport_all PRIVATE ADAPTARM_HAVE_CYCLONEDDS)
endif()
adaptarm_install_library(adaptarm_transport_all)
message(STATUS "adaptarm transport backends: inmemory ${ADAPTARM_TRANSPORT_BACKENDS}")
