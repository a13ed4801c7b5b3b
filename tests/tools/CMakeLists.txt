# The repository's own tools, no build needed: the bench scripts' command line
# (tools/lib/script_support.sh parse_options, each bench script's --help and refusal of an unknown
# flag) and the shrunken-suite check CI runs (tools/check_required_tests.py).
add_test(NAME bench_script_options COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_options_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_script_options PROPERTIES TIMEOUT 60)
add_test(NAME check_required_tests_refuses_a_shrunken_suite
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_required_tests_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(check_required_tests_refuses_a_shrunken_suite PROPERTIES TIMEOUT 60)
# Every DDS domain a registered test is given lies outside Linux's ephemeral ports (0..100,
# 215..232: docs/testing.md "DDS domains"), and the check refuses each way of giving one that does not.
add_test(NAME test_domains_below_ephemeral_ports
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_test_domains.py ${PROJECT_BINARY_DIR})
set_tests_properties(test_domains_below_ephemeral_ports PROPERTIES TIMEOUT 60)
add_test(NAME check_test_domains_refuses_ephemeral_domains
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_domains_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(check_test_domains_refuses_ephemeral_domains PROPERTIES TIMEOUT 60)
