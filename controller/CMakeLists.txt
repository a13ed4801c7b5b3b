# adaptarm::plant: only the ArmModel / FrictionModel interfaces (computed torque, Lyapunov M).
adaptarm_add_library(controller
  SOURCES src/basis.cpp src/arm_scales.cpp src/config.cpp src/controller.cpp src/estimator.cpp
          src/estimators.cpp src/rbf_structured.cpp src/sliding_frame.cpp src/trajectory.cpp
          src/weight_kernels.cpp
  PUBLIC Eigen3::Eigen adaptarm::plant adaptarm::parameters
  PRIVATE $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "Eigen3 3.4 NO_MODULE")

# The per-weight loops: vectorised (-O3, AVX2 clone) and never contracted to FMA, so every clone
# gives the same bits (src/weight_kernels.hpp).
set_source_files_properties(src/weight_kernels.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off;-fno-math-errno;-Wno-psabi")

# Tuning / boundary-layer study of docs/control-law.md (uses the plant simulator).
add_executable(controller_study tools/controller_study.cpp)
target_include_directories(controller_study PRIVATE tools)
target_link_libraries(controller_study PRIVATE adaptarm::controller adaptarm::plant adaptarm_warnings)
