#include "adaptarm/nodes/arm_interface.hpp"

namespace adaptarm::nodes {

std::vector<std::string> ArmInterface::joint_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= dof(); ++i) names.push_back("joint_" + std::to_string(i));
  return names;
}

}  // namespace adaptarm::nodes
