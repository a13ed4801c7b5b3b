#pragma once
// Internal: the two ways a control period is clocked, as thin drivers around ArmCore::advance(),
// both plain loops on the node's loop thread (the thread that called ArmNode::run()). Lockstep:
// one period per command answering the current state (lockstep_loop.cpp). Realtime: a wall-clock
// period with zero-order hold and the grace window (realtime_loop.cpp). Each owns the
// joint_command queue the middleware thread deposits into (transport::QueuedSubscriber).
#include <atomic>
#include <cstddef>
#include <memory>

#include "arm_core.hpp"

namespace adaptarm::nodes {

// Commands the middleware can deposit before the loop thread takes them: realtime, one per period
// is normal; lockstep, the answer plus the copies its re-sends bring. A full queue refuses more
// (a lockstep loop then re-sends the state again).
inline constexpr std::size_t kCommandQueueCapacity = 16;

class LoopDriver {
 public:
  virtual ~LoopDriver() = default;
  /// Runs the periods until the run is over or `stop`.
  virtual void run(const std::atomic<bool>& stop, ArmNodeStats& stats) = 0;
};

std::unique_ptr<LoopDriver> make_lockstep_loop(ArmCore& core, transport::Participant& participant);
std::unique_ptr<LoopDriver> make_realtime_loop(ArmCore& core, transport::Participant& participant);

}  // namespace adaptarm::nodes
