add_executable(test_controller
  test_trajectory.cpp
  test_sliding_frame.cpp
  test_basis.cpp
  test_controller.cpp
  test_closed_loop.cpp
  test_adaptive_laws.cpp
  test_parameters.cpp
  test_weight_kernels.cpp)
# controller/src: the private weight kernels, tested against their documented definitions.
target_include_directories(test_controller PRIVATE ${PROJECT_SOURCE_DIR}/controller/tools ${PROJECT_SOURCE_DIR}/controller/src)
target_link_libraries(test_controller PRIVATE adaptarm::controller adaptarm::plant adaptarm_warnings
  GTest::gtest_main)
gtest_discover_tests(test_controller DISCOVERY_TIMEOUT 60)

# The no-allocation check needs Eigen's malloc guard active in the controller code itself, so this
# executable compiles the controller sources again with EIGEN_RUNTIME_NO_MALLOC and assertions on.
adaptarm_add_no_malloc_test(test_controller_no_malloc SOURCES test_no_allocation.cpp
  REBUILD adaptarm_controller LINK adaptarm::plant)
