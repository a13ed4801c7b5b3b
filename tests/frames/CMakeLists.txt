# test_frames: the arm's frames (KDL forward kinematics of the URDF) and their CDR messages.
find_package(orocos_kdl CONFIG REQUIRED)
find_package(urdfdom CONFIG REQUIRED)
add_executable(test_frames test_frames.cpp)
target_compile_definitions(test_frames PRIVATE ADAPTARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_include_directories(test_frames SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(test_frames PRIVATE adaptarm::frames ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model
                      GTest::gtest_main adaptarm_warnings)
gtest_discover_tests(test_frames DISCOVERY_TIMEOUT 60)
