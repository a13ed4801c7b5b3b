#pragma once
// The supervisor process (SPEC §8): sends the scenario's schedule to the plant, starts the run,
// feeds every state and tracking error to supervisor::Supervisor (the limits, the e-stop latch,
// the live parameters, the run's end) and publishes what it decides.
#include <atomic>
#include <memory>
#include <string>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/supervisor/supervisor.hpp"

namespace adaptarm::nodes {

struct SupervisorNodeConfig {
  config::ScenarioConfig scenario;  ///< bound to the arm (bind_scenario)
  supervisor::SafetyLimits limits;
  stack::StackSettings stack;
  /// Start only when this many event readers matched (plant, controller, recorder, …), so no
  /// process misses run_start.
  int expect_event_readers = 2;
  std::string name = "supervisor";
};

using SupervisorNodeStats = supervisor::SupervisorStats;

class SupervisorNode {
 public:
  SupervisorNode(SupervisorNodeConfig config, transport::Participant& participant);
  ~SupervisorNode();
  int run(const std::atomic<bool>& stop);
  const SupervisorNodeStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::nodes
