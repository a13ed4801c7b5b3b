find_package(CLI11 REQUIRED)
# The verbs, shared by `adaptarm` and the per-process executables.
add_library(adaptarm_cli_verbs STATIC
  src/cmd_sim.cpp
  src/cmd_processes.cpp
  src/series_writer.cpp
  src/stack_options.cpp
  src/latency_report.cpp
  src/cmd_launch.cpp
  src/cmd_param.cpp
  src/cmd_bridge.cpp
  src/cmd_demo.cpp
  src/cmd_tune.cpp
  src/cmd_campaign.cpp
  src/cmd_info.cpp
  src/cmd_replay.cpp
  src/cmd_report.cpp)
# The verbs as two translation units (unity build): each cmd_*.cpp includes CLI11 and most
# libraries' headers, and compiled their inline code again (14 files, 113 of the demo tree's
# 389 CPU-seconds at -O2).
option(ADAPTARM_UNITY_CLI "Compile the CLI's verbs as a unity build" ON)
set_target_properties(adaptarm_cli_verbs PROPERTIES UNITY_BUILD ${ADAPTARM_UNITY_CLI} UNITY_BUILD_BATCH_SIZE 7)
target_link_libraries(adaptarm_cli_verbs
  PUBLIC adaptarm::sim adaptarm::config adaptarm::metrics adaptarm::nodes adaptarm::bridge adaptarm::report adaptarm::launch adaptarm::transport_all adaptarm::version CLI11::CLI11
  PRIVATE adaptarm_warnings)

target_compile_definitions(adaptarm_cli_verbs PRIVATE ADAPTARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   ADAPTARM_WEB_BUILD_DIR="${PROJECT_BINARY_DIR}/web/dist")

add_executable(adaptarm src/main.cpp)
target_link_libraries(adaptarm PRIVATE adaptarm_cli_verbs adaptarm_warnings)
install(TARGETS adaptarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(verb plant controller supervisor recorder)
  add_executable(adaptarm-${verb} src/main.cpp)
  set(single_verb ${verb})
  if(verb STREQUAL "recorder")
    set(single_verb record)
  endif()
  target_compile_definitions(adaptarm-${verb} PRIVATE ADAPTARM_SINGLE_VERB="${single_verb}")
  target_link_libraries(adaptarm-${verb} PRIVATE adaptarm_cli_verbs adaptarm_warnings)
  install(TARGETS adaptarm-${verb} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
