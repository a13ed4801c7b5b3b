// libFuzzer target: the URDF arm loader. Input: "BASE TIP\n" then the URDF XML. A bad robot must
// end in a std::exception with a message (urdfdom, KDL and our checks); a crash, a sanitizer report
// or a non-std exception is a finding.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "adaptarm/plant/urdf_arm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto newline = input.find('\n');
  if (newline == std::string::npos) return 0;
  const std::string names = input.substr(0, newline);
  const auto space = names.find(' ');
  if (space == std::string::npos) return 0;
  try {
    auto arm = adaptarm::plant::parse_urdf_arm(input.substr(newline + 1), names.substr(0, space),
                                               names.substr(space + 1), {0, 0, -9.81}, "fuzz.urdf");
    // A model that loads must also evaluate: M, C (matrix and C q̇), G, the combined terms the
    // integrator calls and the energy, at a non-trivial state.
    const int n = arm->dof();
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.3), qd = Eigen::VectorXd::LinSpaced(n, -0.5, 0.5);
    Eigen::MatrixXd m(n, n), c(n, n);
    Eigen::VectorXd cqd(n), g(n);
    adaptarm::plant::ArmData arm_data = arm->make_data();
    arm->mass_matrix(arm_data, q, m);
    arm->coriolis_matrix(arm_data, q, qd, c);
    arm->coriolis_vector(arm_data, q, qd, cqd);
    arm->gravity(arm_data, q, g);
    arm->dynamics_terms(arm_data, q, qd, m, cqd, g);
    (void)arm->potential_energy(arm_data, q);
  } catch (const std::exception&) {
  }
  return 0;
}
