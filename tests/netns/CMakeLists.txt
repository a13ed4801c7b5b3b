# Two hosts in network namespaces joined by a veth pair (SPEC §9), then a lossy link (SPEC §11):
# plant in one namespace, controller in the other, for Cyclone/Cyclone, Fast/Fast and Fast
# plant/Cyclone controller (domains 30..32), loss and a cut for two pairings (33..40), then
# discovery without multicast through the peer templates (42..45). Needs root (CAP_SYS_ADMIN +
# CAP_NET_ADMIN) and nft; otherwise skipped (exit 77), which CI refuses (tests/required_tests.txt).
if(NOT TARGET adaptarm OR NOT TARGET adaptarm_stack_harness)
  message(STATUS "tests/netns: cli or the integration harness not built: two-hosts test skipped")
  return()
endif()
# Every recorded state of a lockstep run against `adaptarm sim`, bit for bit (also used by
# bench/many_arms).
add_executable(recording_equals_sim recording_equals_sim.cpp)
target_link_libraries(recording_equals_sim PRIVATE adaptarm_stack_harness adaptarm_warnings)
add_test(NAME netns_two_hosts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_test.sh $<TARGET_FILE:adaptarm> ${PROJECT_SOURCE_DIR} 30
                 $<TARGET_FILE:recording_equals_sim>)
set_tests_properties(netns_two_hosts PROPERTIES TIMEOUT 600 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
