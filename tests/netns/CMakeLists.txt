# Two hosts in network namespaces joined by a veth pair (SPEC §9): plant in one namespace,
# controller in the other, for Cyclone/Cyclone, Fast/Fast and Fast plant/Cyclone controller
# (domains 171..173). Needs root (CAP_SYS_ADMIN + CAP_NET_ADMIN); otherwise skipped (exit 77).
if(NOT TARGET adaptarm)
  message(STATUS "tests/netns: cli not built: two-hosts test skipped")
  return()
endif()
add_test(NAME netns_two_hosts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_test.sh $<TARGET_FILE:adaptarm> ${PROJECT_SOURCE_DIR} 171)
set_tests_properties(netns_two_hosts PROPERTIES TIMEOUT 120 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
