#pragma once
// Internal: what both loop drivers of the arm node share — the arm, its topics, the run's
// state and the safety pieces — and the one advance() of a control period. Not thread-safe: a
// loop driver calls it from one thread at a time (lockstep_loop.cpp, realtime_loop.cpp).

#include <spdlog/logger.h>

#include <chrono>
#include <memory>
#include <optional>

#include "adaptarm/nodes/arm_node.hpp"
#include "adaptarm/nodes/ros2_joint_states.hpp"
#include "adaptarm/nodes/simulated_arm.hpp"
#include "adaptarm/transport/queued_subscriber.hpp"

namespace adaptarm::nodes {

/// One period's command as a loop driver sees it.
struct PeriodCommand {
  const Eigen::VectorXd* tau = nullptr;  ///< the command to apply; null: none (safe mode)
  bool deadline_missed = false;          ///< the command deadline passed: counted, announced
  bool held = false;                     ///< `tau` is the last command held over a miss (grace window)
  const char* reason = "no joint_command within the deadline";  ///< why there is none
};

/// What the plant's start-up wait sleeps on next: the first match still missing (each wait returns
/// at its match, or after a bound), or a short tick once only the supervisor's run_start or a
/// ROS 2 reader is missing. Never a match already made: that wait returns at once, and the loop
/// becomes a busy one. It was: the wait was always on the joint_state readers, so a plant whose
/// state readers matched before its joint_command subscription spun, and at --rt-priority on the
/// CPU of its middleware threads starved the thread that would match it (a Fast DDS plant on
/// --cpus 0 never matched its Cyclone controller: docs/performance.md).
struct StartMatches {
  int state_readers, wanted_state_readers, command_writers, truth_readers, wanted_truth_readers;
};
enum class StartWaitOn { kStateReaders, kCommandWriter, kTruthReaders, kTick };
StartWaitOn start_wait_on(const StartMatches& m);

class ArmCore {
 public:
  ArmCore(ArmNodeConfig config, std::unique_ptr<ArmInterface> arm, transport::Participant& participant);

  const ArmNodeConfig& config() const { return cfg_; }
  ArmInterface& arm() { return *arm_; }
  const ArmInterface& arm() const { return *arm_; }
  spdlog::logger& log() { return *log_; }
  bool lockstep() const { return cfg_.stack.mode == transport::ClockMode::kLockstep; }
  /// Stack time of state `seq` (lockstep) or now (realtime), in ns.
  std::uint64_t stamp(std::uint64_t seq) const { return channels_.stamp(seq); }

  /// Takes the non-loop topics (schedule, events, parameter requests): at a step boundary.
  void handle_inputs();
  enum class Start { kReady, kStopped, kTimedOut, kRediscover };
  /// Blocks until the stack is ready (readers matched, supervisor's run_start), the process is
  /// stopped, or the stack's start timeout passed (logged as an error naming what is missing);
  /// kRediscover: peers still unmatched after stack::StackSettings::rediscover_after_s.
  Start wait_for_start(const std::atomic<bool>& stop);

  /// One control period: safe mode or the command (through the fault injection), then state k+1
  /// goes out. The only place the arm moves while a run is under way.
  void advance(PeriodCommand command, ArmNodeStats& stats);
  /// Realtime: the period's command through the grace window. `last`: the newest command (null:
  /// none yet); `fresh`: it arrived since the previous period; `missed`: the deadline passed.
  PeriodCommand realtime_command(const Eigen::VectorXd* last, bool fresh, bool missed);
  /// Before the first command (realtime): the arm waits on its brakes, not a fault.
  void idle_period(ArmNodeStats& stats);
  /// Sends state k (and its truth when read); not while a freeze fault holds the stream.
  void publish_state();
  /// Lockstep: the current state once more (unanswered: lost on the way, or its command was).
  void resend_state();
  /// Lockstep: waits (up to `bound`) until every reliable reader of joint_state and plant_truth
  /// acknowledged all of them; false when one did not (it stays behind, or it left).
  bool wait_for_state_readers(std::chrono::milliseconds bound);
  /// The middleware makes the state writers wait for slow reliable readers by itself (Cyclone);
  /// otherwise (Fast DDS) a lockstep loop paces itself with wait_for_state_readers.
  int state_reader_count() const { return state_pub_->matched_count(); }
  bool state_writers_pace_to_readers() const {
    return state_pub_->paces_to_slow_readers() && truth_pub_->paces_to_slow_readers();
  }

  bool estop() const { return channels_.estop(); }
  bool safe() const { return safe_.active(); }
  bool state_frozen() const { return faults_.active(stack::FaultKind::FreezeState, arm_->time_s()) != nullptr; }
  bool finished() const { return end_seq_ && arm_->seq() >= *end_seq_; }
  bool run_over() const { return finished() || channels_.run_ended() || abandoned_; }
  /// Ends the run before its end (lockstep: the controller is gone, nothing can answer): logged
  /// and announced as an error event; the node then exits as a run that deviated.
  void abandon(std::string_view why);
  std::optional<std::uint64_t> end_seq() const { return end_seq_; }
  GraceWindow& grace() { return grace_; }
  const SafeModeState& safe_mode() const { return safe_; }
  /// The live parameters (cfg_.parameters through config::visit_arm_parameters).
  common::ParameterRegistry& parameters() { return registry_; }

  /// The run's end: run_end when there is no supervisor, then flush the per-step topics.
  void finish(const std::atomic<bool>& stop, const ArmNodeStats& stats);
  /// Ends the run itself (no supervisor): run_end, repeated until the controller left.
  void end_run(const std::atomic<bool>& stop);

  transport::QueuedSubscriber<msg::JointCommand>* command_sub = nullptr;  // owned by the loop driver
  /// Realtime: monotonic ns when state `seq` went out (indexed seq % size), for the latency.
  std::int64_t published_ns(std::uint64_t seq) const { return publish_ns_ring_[seq % publish_ns_ring_.size()]; }

 private:
  void apply_schedule_item(const msg::Disturbance& d);
  void handle_run_start(const msg::Event& e);
  // cfg_.parameters (after a live set) into the safe mode and the grace window.
  void apply_parameters();
  void set_safe(bool on, std::string_view why, ArmNodeStats& stats);
  void wait_for_start_progress() const;  // one bounded sleep of wait_for_start (start_wait_on)
  std::uint64_t seq_of(double t) const;

  ArmNodeConfig cfg_;
  transport::Participant& participant_;
  std::unique_ptr<ArmInterface> arm_;
  std::shared_ptr<spdlog::logger> log_;

  std::unique_ptr<transport::Publisher<msg::JointState>> state_pub_;
  std::unique_ptr<transport::Publisher<msg::PlantTruth>> truth_pub_;
  NodeChannels channels_;  // events out and in (run_end, e-stop latch), parameter requests
  std::unique_ptr<transport::Subscriber<msg::Disturbance>> disturbance_sub_;
  std::unique_ptr<Ros2JointStatePublisher> ros2_pub_;  // --ros2-joint-states

  bool run_started_ = false;
  bool abandoned_ = false;
  std::size_t schedule_expected_ = 0, schedule_received_ = 0;
  std::optional<std::uint64_t> end_seq_;

  SafeModeState safe_;
  GraceWindow grace_;
  FaultInjector faults_;
  common::ParameterRegistry registry_;  // cfg_.parameters, live (config::visit_arm_parameters)
  std::uint64_t held_streak_ = 0;  // periods of the current grace-window hold
  bool miss_announced_ = false;  // a DeadlineMissed event went out for the current run of misses
  Eigen::VectorXd tau_;  // the torque being applied
  msg::JointState state_msg_;
  msg::PlantTruth truth_msg_;
  plant::PlantTruth truth_;  // the simulated arm's ground truth, read into (its vectors reused)
  std::vector<std::int64_t> publish_ns_ring_ = std::vector<std::int64_t>(4096, 0);
};

}  // namespace adaptarm::nodes
