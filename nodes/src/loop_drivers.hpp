#pragma once
// Internal: the two ways a control period is clocked, as thin drivers around ArmCore::advance().
// Lockstep: one period per command answering the current state, stepped in the middleware thread
// that delivers it (lockstep_loop.cpp). Realtime: a wall-clock period with zero-order hold and the
// grace window (realtime_loop.cpp). Each owns the joint_command subscriber it is called back by.
#include <atomic>
#include <memory>

#include "arm_core.hpp"

namespace adaptarm::nodes {

class LoopDriver {
 public:
  virtual ~LoopDriver() = default;
  /// Runs the periods until the run is over or `stop`.
  virtual void run(const std::atomic<bool>& stop, ArmNodeStats& stats) = 0;
};

std::unique_ptr<LoopDriver> make_lockstep_loop(ArmCore& core, transport::Participant& participant);
std::unique_ptr<LoopDriver> make_realtime_loop(ArmCore& core, transport::Participant& participant);

}  // namespace adaptarm::nodes
