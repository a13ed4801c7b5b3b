# Copied into the build tree's top (ctest reads it from there). The JUnit file keeps a passed
# test's output up to this size: the figure tests (deploy_compose_run's per-pairing state counts
# and timings, netns_two_hosts' drop counts) print their figures into the CI log from it
# (tools/test.sh), and they run to 4-20 kB; ctest's default keeps 1 kB.
set(CTEST_CUSTOM_MAXIMUM_PASSED_TEST_OUTPUT_SIZE 32768)
