# demo_builds_no_tests: tools/demo.sh's target list builds no test, benchmark or fuzzer (SPEC §12).
add_test(NAME demo_builds_no_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_builds_no_tests.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# demo_first_table: the first arm's table comes before the other arms' runs; -j2 = -j1 (six 1 s lockstep
# runs twice, domains 47..52).
add_test(NAME demo_first_table
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/first_table_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR} 47)
set_tests_properties(demo_first_table PROPERTIES TIMEOUT 300 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
