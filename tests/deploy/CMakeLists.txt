# Deployment and secure mode (SPEC §9, §11): the compose file run for real, its mirror stack, and
# DDS Security against a rogue publisher. Scripts, so they exercise the shipped files and
# executables as is.
set(deploy_dir ${CMAKE_CURRENT_SOURCE_DIR})

find_program(ADAPTARM_DOCKER_COMPOSE docker-compose)
add_test(NAME deploy_compose_config
         COMMAND ${deploy_dir}/compose_config_test.sh ${PROJECT_SOURCE_DIR} "${ADAPTARM_DOCKER_COMPOSE}")
set_tests_properties(deploy_compose_config PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# Pure Python on the compose file as written (no docker-compose needed).
add_test(NAME deploy_compose_mirror_in_sync
         COMMAND python3 ${deploy_dir}/compose_stack_sync.py ${PROJECT_SOURCE_DIR}/docker/compose.yaml
                 ${PROJECT_SOURCE_DIR}/config/stacks/compose_mirror.yaml)
set_tests_properties(deploy_compose_mirror_in_sync PROPERTIES TIMEOUT 60)

if(NOT TARGET adaptarm OR NOT TARGET adaptarm_transport_all OR NOT TARGET adaptarm_mcap OR NOT TARGET adaptarm_stack_harness)
  message(STATUS "tests/deploy: cli, transport, recorder or the stack harness not built: launch, compose-run and secure-mode tests skipped")
  return()
endif()

add_executable(rogue_publisher rogue_publisher.cpp)
target_link_libraries(rogue_publisher PRIVATE adaptarm::transport_all adaptarm_warnings)
add_executable(recorded_torque_scan recorded_torque_scan.cpp)
target_link_libraries(recorded_torque_scan PRIVATE adaptarm::mcap adaptarm::transport adaptarm_warnings)

# The stack mirroring docker/compose.yaml really runs and records (domain 56); recording_equals_sim
# is tests/netns's (same conditions as this directory's).
add_test(NAME deploy_compose_mirror_launch
         COMMAND ${deploy_dir}/compose_mirror_launch_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:adaptarm>
                 $<TARGET_FILE:recording_equals_sim> 56)
set_tests_properties(deploy_compose_mirror_launch PROPERTIES TIMEOUT 120 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)

# docker/compose.yaml for real on a Docker daemon of the test's own (needs root, docker.io,
# docker-compose, mmdebstrap; skipped, saying why, without them): the image built once, each vendor
# pairing's recording equal to sim, the live profile's bridge from the host (Foxglove's client from
# tests/bridge/ws_js, when registered), host networking, a failing stack. The image build is most of
# its time (867 s of 1209 s at load 7-13, docs/deployment.md); cpu_heavy keeps the timing-sensitive
# tests off its cores.
# (if(TEST) does not see tests/bridge's tests: the node/npm lookup decides, as it does there.)
set(compose_live_args "")
if(ADAPTARM_NODE AND ADAPTARM_NPM)
  set(compose_live_args ${deploy_dir}/compose_live_client.cjs ${PROJECT_BINARY_DIR}/tests/bridge/ws_js/node_modules)
endif()
add_test(NAME deploy_compose_run
         COMMAND ${deploy_dir}/compose_run_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:recording_equals_sim> ${compose_live_args})
set_tests_properties(deploy_compose_run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 3600 RESOURCE_LOCK cpu_heavy)
if(compose_live_args)
  set_tests_properties(deploy_compose_run PROPERTIES FIXTURES_REQUIRED bridge_ws_js_modules)
endif()

# Secure mode: a rogue without identity, one with a valid identity but no grant for
# joint_command, and one with a self-signed grant; the plant must never apply their torque.
# One vendor per test (domains 57, 58). Mixed Fast DDS <-> Cyclone secure stacks fail the
# authentication handshake in these versions (docs/security.md); `secure_rogue_test.sh ... mixed`
# reproduces it.
set(secure_domain 57)
foreach(pairing fastdds cyclonedds)
  add_test(NAME deploy_secure_rogue_${pairing}
           COMMAND ${deploy_dir}/secure_rogue_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:adaptarm>
                   $<TARGET_FILE:rogue_publisher> $<TARGET_FILE:recorded_torque_scan> ${pairing} ${secure_domain})
  # 10 000 secure lockstep steps take ~5 s on an idle 2-core VM and ~90 s when it is shared with
  # several builds: the bound is for a hang, not a speed.
  set_tests_properties(deploy_secure_rogue_${pairing} PROPERTIES TIMEOUT 300 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
  math(EXPR secure_domain "${secure_domain} + 1")
endforeach()
# A secure process whose peers never all match recreates its participant, at most 3 times (domain 60).
add_test(NAME deploy_secure_rediscovery
         COMMAND ${deploy_dir}/secure_rediscovery_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:adaptarm> 60)
set_tests_properties(deploy_secure_rediscovery PROPERTIES TIMEOUT 180)
# The same rogue without security: proves the test above can fail (the plant applies its torque).
add_test(NAME deploy_insecure_rogue_is_applied
         COMMAND ${deploy_dir}/secure_rogue_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:adaptarm>
                 $<TARGET_FILE:rogue_publisher> $<TARGET_FILE:recorded_torque_scan> insecure 59)
set_tests_properties(deploy_insecure_rogue_is_applied PROPERTIES TIMEOUT 120 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
