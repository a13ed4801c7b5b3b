if(NOT ADAPTARM_BUILD_TESTS)
  return()
endif()

# adaptarm_add_no_malloc_test(<name> SOURCES <test file>... REBUILD <library target>... [LINK <lib>...])
# A gtest executable that compiles the REBUILD libraries' own sources again with Eigen's runtime
# allocation guard (EIGEN_RUNTIME_NO_MALLOC) and assertions on, so an Eigen heap allocation inside
# them while the test forbids it (tests/support/eigen_no_malloc.hpp) aborts the test.
function(adaptarm_add_no_malloc_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;REBUILD;LINK" ${ARGN})
  set(sources ${arg_SOURCES})
  set(includes ${PROJECT_SOURCE_DIR}/tests/support)
  foreach(library ${arg_REBUILD})
    get_target_property(library_sources ${library} SOURCES)
    get_target_property(library_dir ${library} SOURCE_DIR)
    list(TRANSFORM library_sources PREPEND ${library_dir}/)
    list(APPEND sources ${library_sources})
    list(APPEND includes ${library_dir}/include)
  endforeach()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${includes})
  target_compile_definitions(${name} PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(${name} PRIVATE -UNDEBUG)
  target_link_libraries(${name} PRIVATE ${arg_LINK} adaptarm::common Eigen3::Eigen GTest::gtest_main adaptarm_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
# One suite per component: tests/<component>/, built only when the component is.
adaptarm_add_subdirectories(${ADAPTARM_COMPONENTS})

# Real processes over real DDS on loopback (needs the CLI and every library).
if("cli" IN_LIST ADAPTARM_COMPONENTS)
  add_subdirectory(integration)
  add_subdirectory(processes)  # the README's process promises, on the same harness
endif()

# Deployment (compose, secure mode, rogue publishers) and the libFuzzer harnesses.
add_subdirectory(deploy)
# The installed prefix and a project built against it (examples/embed_controller).
add_subdirectory(install)
add_subdirectory(fuzz)
# Two hosts in two network namespaces joined by a veth pair (SPEC §9).
add_subdirectory(netns)
# tools/demo.sh builds no test (its target list's build closure).
add_subdirectory(demo)
# Every command block of README.md, run as written.
add_subdirectory(readme)
# The repository's tools: bench script options, the required-tests check.
add_subdirectory(tools)
