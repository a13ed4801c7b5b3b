#pragma once
// The supervisor process (SPEC §8): sends the scenario's schedule to the plant, starts the run,
// feeds every state and tracking error to supervisor::Supervisor (the limits, the e-stop latch,
// the live parameters, the run's end) and publishes what it decides.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/stack/stack_qos.hpp"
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

/// Joint states (and controller statuses) the middleware can deposit before the supervisor's loop
/// thread has checked them. The plant never waits for the supervisor (lockstep paces it to the
/// controller, realtime to the clock), so no protocol bounds this backlog: it is the states of
/// the loop's longest stall. The slack is the one every reliable reader of a per-step topic gets
/// (a lockstep writer keeps that many for repair; in realtime, that many periods); more refused
/// is the monitor's failure — counted and an e-stop (SafetyBreach::Limit::UncheckedStates).
inline constexpr std::size_t kSupervisorQueueCapacity = stack::kLockstepHistoryDepth;

class SupervisorNode {
 public:
  SupervisorNode(SupervisorNodeConfig config, transport::Participant& participant);
  ~SupervisorNode();
  int run(const std::atomic<bool>& stop);
  const SupervisorNodeStats& stats() const;
  /// States checked so far, updated after each batch the loop thread took (both queues done):
  /// safe to read from any thread while run() runs, unlike stats().
  std::uint64_t states_checked() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::nodes
