#pragma once
// The supervisor process (SPEC §8): sends the scenario's schedule to the plant, starts the run,
// watches every state and the tracking error against the safety limits (e-stop on breach, naming
// the limit, the joint and the value), and ends the run at the scenario's end time.
#include <atomic>
#include <memory>
#include <string>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/supervisor/safety_monitor.hpp"

namespace adaptarm::nodes {

struct SupervisorNodeConfig {
  config::ScenarioConfig scenario;  ///< bound to the arm (bind_scenario)
  supervisor::SafetyLimits limits;
  StackSettings stack;
  /// Start only when this many event readers matched (plant, controller, recorder, …), so no
  /// process misses run_start.
  int expect_event_readers = 2;
  std::string name = "supervisor";
};

struct SupervisorNodeStats {
  std::uint64_t states = 0;
  std::uint64_t estops = 0;
  std::uint64_t last_seq = 0;
  std::string first_estop;  ///< "e-stop at step k: <breach>" of the first e-stop, empty if none
};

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
