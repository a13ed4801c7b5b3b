#pragma once
// The arm node's safety pieces, each small and free of I/O so it is tested on its own: safe mode
// (what the arm does without a usable command), the realtime grace window (SPEC §11: hold the last
// command a little before braking) and fault injection (scheduled drop/delay/freeze windows).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "adaptarm/config/arm_parameters.hpp"
#include "adaptarm/nodes/arm_interface.hpp"
#include "adaptarm/stack/schedule_codec.hpp"

namespace adaptarm::nodes {

using config::SafeMode;
using stack::FaultKind;
using stack::ScheduledFault;

/// Safe mode on or off, and one period of it on an arm.
class SafeModeState {
 public:
  SafeModeState(SafeMode behaviour, double damping) : behaviour_(behaviour), damping_(damping) {}

  bool active() const { return active_; }
  /// Switches safe mode on or off; true if that changed it (the caller counts and announces it).
  bool engage(bool on);

  /// One period of safe mode: brake (Hold) or τ = −D q̇ (Damping).
  void step(ArmInterface& arm);

  SafeMode behaviour() const { return behaviour_; }
  double damping() const { return damping_; }
  void set_behaviour(SafeMode behaviour) { behaviour_ = behaviour; }
  void set_damping(double damping) { damping_ = damping; }

 private:
  SafeMode behaviour_;
  double damping_;
  bool active_ = false;
  Eigen::VectorXd tau_;  // −D q̇, kept so a damping period does not allocate
};

/// The command deadline as the plant's loop sees it, period by period: the middleware's deadline
/// signal (SPEC §4) or the loop's own count of periods without a fresh command, whichever comes.
/// A vendor signals from its timer thread, which a loaded host can starve: a Fast DDS plant once
/// counted 12 signals through a 548 ms link cut and never braked. The loop's count cannot be
/// starved apart from the loop itself.
class CommandDeadline {
 public:
  /// deadline_periods: periods without a fresh command that make a miss (0: the signal only).
  explicit CommandDeadline(std::uint64_t deadline_periods) : deadline_periods_(deadline_periods) {}
  /// One period: `fresh` = a command newer than the last arrived; `signalled` = the middleware
  /// signalled a missed deadline since the previous period. True: this period is a miss — a
  /// signal, or the deadline's count reached (and each further deadline of the silence).
  bool next(bool fresh, bool signalled) {
    if (fresh) {
      silent_ = 0;
      return signalled;
    }
    ++silent_;
    return signalled || (deadline_periods_ > 0 && silent_ % deadline_periods_ == 0);
  }

 private:
  std::uint64_t deadline_periods_;
  std::uint64_t silent_ = 0;
};

/// Realtime grace window: after a missed command deadline the arm keeps the last command
/// (zero-order hold) for up to `grace` before it brakes; a fresh command ends the miss.
class GraceWindow {
 public:
  /// grace_s ≥ 0 [s] (0: brake at once); period_s > 0. Throws std::invalid_argument otherwise.
  GraceWindow(double grace_s, double period_s);
  /// grace_s checked against the plant table's deadline_grace entry (config::visit_arm_parameters):
  /// a refusal reads as the run file's and the registry's, "deadline_grace = <value>: <why>".
  void set_grace(double grace_s);
  double grace_s() const { return grace_s_; }
  std::uint64_t grace_periods() const { return grace_periods_; }

  enum class Action {
    kApply,  ///< a fresh command, or the last one between commands (no miss): apply it
    kHold,   ///< within the grace window of a miss: apply the last command, counted as held
    kBrake,  ///< past the grace window: safe mode
  };
  /// One period: `fresh` = a command newer than the last one arrived; `missed` = the command
  /// deadline passed (again) since the previous period; `safe` = the arm is in safe mode, which
  /// only a fresh command ends (so a hold never follows a brake).
  Action next(bool fresh, bool missed, bool safe);

 private:
  double grace_s_ = 0;
  double period_s_;
  std::uint64_t grace_periods_ = 0;
  bool in_miss_ = false;
  std::uint64_t held_in_miss_ = 0;
};

/// Scheduled faults on the arm's time: drop commands, delay them, freeze the state stream.
class FaultInjector {
 public:
  FaultInjector(int dof, double period_s);
  void add(const stack::ScheduledFault& fault) { faults_.push_back(fault); }
  /// The fault of `kind` whose window [start, end) holds t, or null.
  const stack::ScheduledFault* active(stack::FaultKind kind, double t) const;

  /// The command the arm gets at t: `command` itself or, in a delay window, the one recorded
  /// delay_s earlier (zero torque if none is that old). Records `command` for later delays.
  const Eigen::VectorXd& delayed(const Eigen::VectorXd& command, double t);

 private:
  // The last kHistory commands (a ring: no allocation per step).
  static constexpr std::size_t kHistory = 4096;
  std::vector<stack::ScheduledFault> faults_;
  double period_s_;
  std::vector<Eigen::VectorXd> ring_;
  std::size_t stored_ = 0;
  Eigen::VectorXd out_;
};

}  // namespace adaptarm::nodes
