# The verbs as a user runs them (exit codes, messages, files): scripts over the built `adaptarm`.
add_test(NAME cli_failed_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/failed_run_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR} 185)
# Two lockstep stacks (launch, demo): alone, like the other multi-process tests.
set_tests_properties(cli_failed_run PROPERTIES TIMEOUT 240 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
