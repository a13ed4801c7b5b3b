# test_bridge: the protocol texts, the parameter mapping and the client queue (no sockets, no DDS).
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_bridge test_protocol.cpp test_parameter_bridge.cpp)
target_link_libraries(test_bridge PRIVATE adaptarm::bridge_protocol nlohmann_json::nlohmann_json GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_bridge DISCOVERY_TIMEOUT 60)

# bridge_ws_client_*: a lockstep stack + `adaptarm bridge` on loopback, driven by Foxglove's own
# ws-protocol client and decoded with its OMG IDL parser/deserializer (ws_js/, npm).
if(NOT ADAPTARM_NODE OR NOT ADAPTARM_NPM OR NOT TARGET adaptarm)
  message(WARNING "node/npm or the adaptarm CLI not available: the bridge_ws_client tests are not registered")
  return()
endif()
set(ws_js_dir ${CMAKE_CURRENT_BINARY_DIR}/ws_js)
foreach(file package.json package-lock.json harness.mjs bridge_client_test.mjs ros2_joint_states_test.mjs frames_test.mjs
             assets_test.mjs browser_page_test.mjs)
  configure_file(ws_js/${file} ${ws_js_dir}/${file} COPYONLY)
endforeach()
add_test(NAME bridge_ws_js_npm_ci
         COMMAND sh -c "test -d node_modules || exec '${ADAPTARM_NPM}' ci --no-audit --no-fund"
         WORKING_DIRECTORY ${ws_js_dir})
set_tests_properties(bridge_ws_js_npm_ci PROPERTIES FIXTURES_SETUP bridge_ws_js_modules TIMEOUT 600)
set(bridge_domain 230)  # + a per-run partition (the script's pid): no other stack can reach it
# Reliable readers: every state must arrive (deterministic); the default best-effort readers:
# whatever arrives must be the recorded bytes.
foreach(variant fastdds:reliable cyclonedds:reliable fastdds:best-effort)
  string(REPLACE ":" ";" parts ${variant})
  list(GET parts 0 vendor)
  list(GET parts 1 reliability)
  set(name bridge_ws_client_${vendor}_${reliability})
  string(REPLACE "-" "_" name ${name})
  add_test(NAME ${name}
           COMMAND ${ADAPTARM_NODE} ${ws_js_dir}/bridge_client_test.mjs $<TARGET_FILE:adaptarm>
                   ${PROJECT_SOURCE_DIR}/config/runs/paper_nominal.yaml ${PROJECT_SOURCE_DIR}/config/foxglove/adaptarm_layout.json
                   ${CMAKE_CURRENT_BINARY_DIR}/${name} ${bridge_domain} ${vendor} ${reliability})
  set_tests_properties(${name} PROPERTIES
    FIXTURES_REQUIRED bridge_ws_js_modules TIMEOUT 180 RESOURCE_LOCK cpu_heavy)
  math(EXPR bridge_domain "${bridge_domain} + 1")
endforeach()

# bridge_ros2_joint_states_*: the plant's --ros2-joint-states on the wire (rt/joint_states,
# sensor_msgs::msg::dds_::JointState_), decoded against an IDL written from the ROS 2 field list.
set(ros2_domain 228)
foreach(vendor fastdds cyclonedds)
  add_test(NAME bridge_ros2_joint_states_${vendor}
           COMMAND ${ADAPTARM_NODE} ${ws_js_dir}/ros2_joint_states_test.mjs $<TARGET_FILE:adaptarm>
                   ${PROJECT_SOURCE_DIR}/config/runs/paper_nominal.yaml ${PROJECT_SOURCE_DIR}/config/robots/two_link_paper_urdf.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/ros2_${vendor} ${ros2_domain} ${vendor})
  set_tests_properties(bridge_ros2_joint_states_${vendor} PROPERTIES
    FIXTURES_REQUIRED bridge_ws_js_modules TIMEOUT 180 RESOURCE_LOCK cpu_heavy)
  math(EXPR ros2_domain "${ros2_domain} + 1")
endforeach()

# bridge_frames: tf (foxglove.FrameTransforms) and robot_description live and in a recording
# (@mcap/core), equal to the paper arm's forward kinematics; the layout names only served topics.
add_test(NAME bridge_frames_fastdds
         COMMAND ${ADAPTARM_NODE} ${ws_js_dir}/frames_test.mjs $<TARGET_FILE:adaptarm>
                 ${PROJECT_SOURCE_DIR}/config/runs/paper_nominal.yaml ${PROJECT_SOURCE_DIR}/config/foxglove/adaptarm_layout.json
                 ${CMAKE_CURRENT_BINARY_DIR}/frames_fastdds 226 fastdds)
set_tests_properties(bridge_frames_fastdds PROPERTIES
  FIXTURES_REQUIRED bridge_ws_js_modules TIMEOUT 180 RESOURCE_LOCK cpu_heavy)

# bridge_assets: fetchAsset serves the meshes a URDF names byte for byte (relative and file://)
# and refuses, naming it, each one it cannot serve (missing file, package://, not in the URDF).
add_test(NAME bridge_assets_cyclonedds
         COMMAND ${ADAPTARM_NODE} ${ws_js_dir}/assets_test.mjs $<TARGET_FILE:adaptarm>
                 ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/assets_cyclonedds 217 cyclonedds)
set_tests_properties(bridge_assets_cyclonedds PROPERTIES FIXTURES_REQUIRED bridge_ws_js_modules TIMEOUT 120)

# bridge_browser_page_*: the live page in headless Chromium (Debian's chromium, npm playwright-core)
# against a lockstep and a realtime stack of each vendor; screenshot in <build>/tests/bridge/<name>/.
find_program(ADAPTARM_CHROMIUM NAMES chromium chromium-browser)
if(NOT ADAPTARM_CHROMIUM OR NOT TARGET adaptarm_web)
  message(WARNING "chromium or the live page (web/, needs npm) missing: the bridge_browser_page tests are not registered")
  return()
endif()
set(page_domain 220)
foreach(variant lockstep:fastdds lockstep:cyclonedds realtime:fastdds realtime:cyclonedds)
  string(REPLACE ":" ";" parts ${variant})
  list(GET parts 0 mode)
  list(GET parts 1 vendor)
  set(name bridge_browser_page_${mode}_${vendor})
  add_test(NAME ${name}
           COMMAND ${ADAPTARM_NODE} ${ws_js_dir}/browser_page_test.mjs $<TARGET_FILE:adaptarm>
                   ${PROJECT_SOURCE_DIR}/config/runs/paper_nominal.yaml ${CMAKE_CURRENT_BINARY_DIR}/${name}
                   ${page_domain} ${vendor} ${mode} ${ADAPTARM_CHROMIUM})
  set_tests_properties(${name} PROPERTIES
    FIXTURES_REQUIRED bridge_ws_js_modules TIMEOUT 420 RESOURCE_LOCK cpu_heavy)
  math(EXPR page_domain "${page_domain} + 1")
endforeach()
