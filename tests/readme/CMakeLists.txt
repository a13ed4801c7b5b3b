# README.md as a contract (#26): every ```sh block run in order, as a user types it, in a scratch
# directory (conventions: readme_test.py's header, docs/readme-test.md). Stacks, realtime runs and
# an install + cpack: alone, like the other multi-process tests.
if(NOT TARGET adaptarm)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME readme_commands
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py --readme ${PROJECT_SOURCE_DIR}/README.md
                 --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} --domain 46 --timeout 900)
set_tests_properties(readme_commands PROPERTIES TIMEOUT 960 RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)
