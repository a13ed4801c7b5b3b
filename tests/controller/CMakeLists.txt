add_executable(test_controller
  test_trajectory.cpp
  test_sliding_frame.cpp
  test_basis.cpp
  test_controller.cpp
  test_closed_loop.cpp
  test_adaptive_laws.cpp
  test_parameters.cpp
  test_weight_kernels.cpp
  test_small_dense.cpp
  weight_kernels_avx2.cpp
  weight_kernels_baseline.cpp
  weight_kernels_avx512.cpp
  test_friction.cpp)
# controller/src: the private weight kernels, tested against their documented definitions, each
# ISA clone compiled on its own (weight_kernels_*.cpp) with the library's options for that file.
get_source_file_property(weight_kernel_options ${PROJECT_SOURCE_DIR}/controller/src/weight_kernels.cpp
  DIRECTORY ${PROJECT_SOURCE_DIR}/controller COMPILE_OPTIONS)
set_source_files_properties(weight_kernels_avx2.cpp weight_kernels_baseline.cpp weight_kernels_avx512.cpp PROPERTIES
  COMPILE_OPTIONS "${weight_kernel_options}")
target_include_directories(test_controller PRIVATE ${PROJECT_SOURCE_DIR}/controller/tools ${PROJECT_SOURCE_DIR}/controller/src)
target_link_libraries(test_controller PRIVATE adaptarm::controller adaptarm::plant adaptarm_warnings
  GTest::gtest_main)
# A test that cannot run here (the AVX2 clone on a CPU without AVX2) is reported skipped, not passed.
gtest_discover_tests(test_controller DISCOVERY_TIMEOUT 60 PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# The no-allocation check needs Eigen's malloc guard active in the controller code itself, so this
# executable compiles the controller sources again with EIGEN_RUNTIME_NO_MALLOC and assertions on.
adaptarm_add_no_malloc_test(test_controller_no_malloc SOURCES test_no_allocation.cpp
  REBUILD adaptarm_controller LINK adaptarm::plant adaptarm::parameters)
