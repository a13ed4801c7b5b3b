# test_recorder: the MCAP library and the recording core. mcap_js_*: our files read back by the
# official TypeScript readers (@mcap/core, indexed and streaming, CRCs validated).
add_executable(test_recorder
  test_mcap_roundtrip.cpp
  test_mcap_corruption.cpp
  test_recording.cpp)
target_include_directories(test_recorder PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)  # internals: CRC, codecs
target_compile_definitions(test_recorder PRIVATE ADAPTARM_IDL_PATH="${PROJECT_SOURCE_DIR}/idl/adaptarm.idl")
target_link_libraries(test_recorder PRIVATE adaptarm::mcap GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_recorder DISCOVERY_TIMEOUT 60)

# Writes the sample files the Node validator reads (and their expected counts).
add_executable(mcap_sample_writer mcap_sample_writer.cpp)
target_link_libraries(mcap_sample_writer PRIVATE adaptarm::mcap adaptarm_warnings)
target_include_directories(mcap_sample_writer PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

if(NOT ADAPTARM_NODE OR NOT ADAPTARM_NPM)
  message(WARNING "node/npm not found: the mcap_js_validate test is not registered")
  return()
endif()
set(mcap_js_dir ${CMAKE_CURRENT_BINARY_DIR}/mcap_js)
foreach(file package.json package-lock.json validate.mjs)
  configure_file(mcap_js/${file} ${mcap_js_dir}/${file} COPYONLY)
endforeach()
add_test(NAME mcap_js_npm_ci
         COMMAND ${ADAPTARM_NPM} ci --no-audit --no-fund --prefix ${mcap_js_dir})
set_tests_properties(mcap_js_npm_ci PROPERTIES FIXTURES_SETUP mcap_js_modules TIMEOUT 600)
add_test(NAME mcap_js_samples COMMAND mcap_sample_writer ${mcap_js_dir}/samples)
set_tests_properties(mcap_js_samples PROPERTIES FIXTURES_SETUP mcap_js_samples)
add_test(NAME mcap_js_validate
         COMMAND ${ADAPTARM_NODE} ${mcap_js_dir}/validate.mjs ${mcap_js_dir}/samples)
set_tests_properties(mcap_js_validate PROPERTIES
  FIXTURES_REQUIRED "mcap_js_modules;mcap_js_samples" TIMEOUT 120)
