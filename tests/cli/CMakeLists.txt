# The verbs as a user runs them (exit codes, messages, files): scripts over the built `adaptarm`.
add_test(NAME cli_failed_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/failed_run_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR} 53)
# Two lockstep stacks (launch, demo): alone, like the other multi-process tests.
set_tests_properties(cli_failed_run PROPERTIES TIMEOUT 240 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
# Process-wide flags: --version on every executable, ADAPTARM_DOMAIN_ID beside --domain.
set(version_exes $<TARGET_FILE:adaptarm>)
foreach(verb plant controller supervisor recorder)
  list(APPEND version_exes $<TARGET_FILE:adaptarm-${verb}>)
endforeach()
add_test(NAME cli_version
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/version_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${version_exes})
set_tests_properties(cli_version PROPERTIES TIMEOUT 60)
# The describe of a source tree that is not a git checkout (a tarball): no git part, or the
# ADAPTARM_GIT_DESCRIBE given at configure time.
add_test(NAME cli_version_without_git
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/version_without_git_test.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(cli_version_without_git PROPERTIES TIMEOUT 60)
# Bad values, flag precedence, and the variable really choosing the domain of a process and of
# `launch` (Cyclone DDS, domains 69 and 70, a partition of its own); `adaptarm param list/get/set`
# against a waiting lockstep controller, plant and supervisor shows each value with its units.
add_test(NAME cli_domain_environment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/domain_environment_test.sh $<TARGET_FILE:adaptarm> ${PROJECT_SOURCE_DIR} 69 70)
set_tests_properties(cli_domain_environment PROPERTIES TIMEOUT 120 RESOURCE_LOCK cpu_heavy)
# `adaptarm sim -o DIR --series` and `adaptarm tune` from the command line (in-process, no DDS):
# the files the README names, their contents checked against independent runs.
add_test(NAME cli_sim_output COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_output_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR})
set_tests_properties(cli_sim_output PROPERTIES TIMEOUT 60)
add_test(NAME cli_tune COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR})
set_tests_properties(cli_tune PROPERTIES TIMEOUT 180 RESOURCE_LOCK cpu_heavy)
# `adaptarm campaign` and its one-case re-run (--case, --series): the row and the re-run agree.
add_test(NAME cli_campaign_case COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_case_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR})
set_tests_properties(cli_campaign_case PROPERTIES TIMEOUT 120)
# The recorder names the plant backend (the robot file's or --plant's) and its sub-step in the run metadata.
add_test(NAME cli_record_plant COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_plant_test.sh $<TARGET_FILE:adaptarm> ${ADAPTARM_CONFIG_DIR})
set_tests_properties(cli_record_plant PROPERTIES TIMEOUT 60)
# `adaptarm plant`'s parameter flags: help and refusals from the plant's parameter table.
add_test(NAME cli_plant_flags COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plant_flags_test.sh $<TARGET_FILE:adaptarm>)
set_tests_properties(cli_plant_flags PROPERTIES TIMEOUT 60)
# `adaptarm controller --spin-us --rt-priority` refused where the poll would starve its own middleware.
add_test(NAME cli_controller_spin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/controller_spin_test.sh $<TARGET_FILE:adaptarm>)
set_tests_properties(cli_controller_spin PROPERTIES TIMEOUT 60)
