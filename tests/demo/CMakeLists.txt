# demo_builds_no_tests: tools/demo.sh's target list builds no test, benchmark or fuzzer (SPEC §12).
add_test(NAME demo_builds_no_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_builds_no_tests.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
