#pragma once
// What only a simulated arm has, apart from the arm seam (arm_interface.hpp): the ground truth
// published as plant_truth, and the supervisor's scheduled torque disturbances and payload
// changes. SimArm implements it over sim::PlantRunner (RK4 or MuJoCo); a real arm's driver does
// not, and the node refuses those schedule items — and the fault injection, which only makes
// sense against a simulation — before the run starts.
#include <string>
#include <vector>

#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/plant/plant_simulator.hpp"

namespace adaptarm::nodes {

class SimulatedArm {
 public:
  virtual ~SimulatedArm() = default;

  /// Ground truth of the current state into `out` (no allocation once its vectors have dof()
  /// entries: the node calls it every period a plant_truth reader is matched).
  virtual void read_truth(plant::PlantTruth& out) const = 0;
  /// Payload mass per link [kg] into `out` (resized to dof()).
  virtual void read_payloads(std::vector<double>& out) const = 0;

  virtual void add_disturbance(const plant::DisturbanceProfile& profile) = 0;
  virtual void remove_disturbance(const std::string& id) = 0;
  virtual void add_payload_event(const config::PayloadEvent& event) = 0;
};

}  // namespace adaptarm::nodes
