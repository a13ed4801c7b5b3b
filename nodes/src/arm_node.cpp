#include "adaptarm/nodes/arm_node.hpp"

#include "arm_core.hpp"
#include "loop_drivers.hpp"

namespace adaptarm::nodes {

struct ArmNode::Impl {
  ArmCore core;
  transport::Participant& participant;
  std::unique_ptr<LoopDriver> loop;  // after core: destroyed first (its callbacks use core)

  Impl(ArmNodeConfig c, std::unique_ptr<ArmInterface> arm, transport::Participant& p)
      : core(std::move(c), std::move(arm), p),
        participant(p),
        loop(core.lockstep() ? make_lockstep_loop(core, p) : make_realtime_loop(core, p)) {}
};

ArmNode::ArmNode(ArmNodeConfig config, std::unique_ptr<ArmInterface> arm, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(arm), participant)) {}

ArmNode::~ArmNode() = default;

int ArmNode::run(const std::atomic<bool>& stop) {
  ArmCore& core = impl_->core;
  const auto& cfg = core.config();
  core.log().info("{}, {} joints, {} mode, period {} ms, deadline grace {} ms, vendor {}", core.arm().describe(),
                  core.arm().dof(), core.lockstep() ? "lockstep" : "realtime", cfg.stack.control_period * 1e3,
                  core.grace().grace_s() * 1e3, transport::to_string(impl_->participant.vendor()));
  switch (core.wait_for_start(stop)) {
    case ArmCore::Start::kReady: break;
    case ArmCore::Start::kStopped: return 0;
    case ArmCore::Start::kTimedOut: return stack::kStartTimeoutExitCode;
    case ArmCore::Start::kRediscover: return stack::kRecreateParticipant;
  }
  const auto end = core.end_seq();
  core.log().info("starting at t = 0 (run end: {})",
                  end ? std::to_string(static_cast<double>(*end) * cfg.stack.control_period) + " s" : "none");
  core.arm().activate();
  impl_->loop->run(stop, stats_);
  core.arm().deactivate();
  core.finish(stop, stats_);
  if (core.lockstep() && stats_.deadline_misses > 0) {
    // A lockstep run is worth its equality with `sim`; one that stepped without a command is
    // not that run any more, and must not pass for it.
    core.log().error("the run deviated from lockstep: {} deadline misses, {} safe-mode entries (sim would differ)",
                     stats_.deadline_misses, stats_.safe_mode_entries);
    return 3;
  }
  return 0;
}

}  // namespace adaptarm::nodes
