add_executable(test_transport
  test_cdr.cpp
  test_qos.cpp
  test_conformance.cpp
  test_ros2_joint_state.cpp
  test_environment.cpp
  test_sample_queue.cpp
  test_queued_publisher.cpp)
target_link_libraries(test_transport PRIVATE adaptarm::transport_all GTest::gtest_main adaptarm_warnings)
target_include_directories(test_transport PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # test_domain.hpp
# Byte-equality with fastddsgen's serializer (the Cyclone side is checked through the wire).
if(TARGET adaptarm_fastdds_reference_types)
  target_sources(test_transport PRIVATE test_fastdds_reference.cpp)
  target_link_libraries(test_transport PRIVATE adaptarm_fastdds_reference_types)
endif()
target_compile_definitions(test_transport PRIVATE ADAPTARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # config/qos files
gtest_discover_tests(test_transport DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
