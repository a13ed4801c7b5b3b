// The simulation-only defaults of ArmBackend: a real arm has no ground truth and cannot apply
// a simulated torque profile or payload change, so it says so (the node refuses the item).
#include "adaptarm/nodes/arm_backend.hpp"

#include <stdexcept>

namespace adaptarm::nodes {

std::vector<std::string> ArmBackend::joint_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= dof(); ++i) names.push_back("joint_" + std::to_string(i));
  return names;
}

plant::PlantTruth ArmBackend::truth() const {
  throw std::logic_error(describe() + ": has no ground truth (has_truth() is false)");
}

void ArmBackend::add_disturbance(const plant::DisturbanceProfile& profile) {
  throw std::invalid_argument(describe() + " cannot apply the torque profile '" + profile.id +
                              "': scheduled disturbances need a simulated arm");
}

void ArmBackend::remove_disturbance(const std::string& id) {
  throw std::invalid_argument(describe() + " has no torque profile '" + id + "' to clear (not a simulated arm)");
}

void ArmBackend::add_payload_event(const config::PayloadEvent& event) {
  throw std::invalid_argument(describe() + " cannot change the payload of link " + std::to_string(event.link) +
                              ": payload events need a simulated arm");
}

}  // namespace adaptarm::nodes
