// The supervisor's logic without a transport: the limits' table walked by the validation and the
// live registry, the e-stop latch (the first breach counts, the operator trips and clears it),
// the run's end, and the monitor's own failure (samples its node's queue could not take).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "adaptarm/supervisor/supervisor.hpp"

namespace adaptarm::supervisor {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SafetyLimits limits() {
  SafetyLimits l = SafetyLimits::unbounded(2);
  l.velocity << 3, 4;
  l.tracking_error << 0.1, 0.2;
  return l;
}

struct Watched {
  std::vector<Transition> heard;
  Supervisor logic{limits(), 10, "supervisor", [this](const Transition& t) { heard.push_back(t); }};
};

TEST(Supervisor, EveryLimitIsValidatedAndSetLiveFromOneTable) {
  std::vector<std::string> walked;
  visit_limit_parameters([&](const common::ParameterSpec& spec, Eigen::VectorXd SafetyLimits::*which) {
    walked.push_back(spec.name);
    SCOPED_TRACE(spec.name);
    SafetyLimits bad = limits();
    (bad.*which)[1] = -1;
    try {
      SafetyMonitor{bad};
      ADD_FAILURE() << "a negative limit must be refused";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), spec.name + "[1] = -1: must be > 0");
    }
    SafetyLimits none = limits();
    (none.*which)[1] = kInf;
    EXPECT_NO_THROW(SafetyMonitor{none}) << "+inf disables a limit";

    Watched run;
    common::ParameterRegistry& live = run.logic.parameters();
    ASSERT_NE(live.spec(spec.name), nullptr);
    EXPECT_EQ(live.spec(spec.name)->units, spec.units);
    EXPECT_FALSE(spec.units.empty());
    ASSERT_TRUE(live.set(spec.name, {0.5, kInf}));
    EXPECT_EQ(run.logic.monitor().limits().*which, Eigen::Vector2d(0.5, kInf));
    EXPECT_EQ(live.set(spec.name, {-1}).reason, spec.name + " = [-1]: must be > 0 (" + spec.units + ")");
    EXPECT_EQ(run.logic.monitor().limits().*which, Eigen::Vector2d(0.5, kInf)) << "a refusal changes nothing";
  });
  EXPECT_EQ(walked, (std::vector<std::string>{"torque_limit", "velocity_limit", "tracking_error_limit"}));
}

TEST(Supervisor, TheFirstBreachTripsTheLatchedEstopOnce) {
  Watched run;
  const Eigen::Vector2d zero(0, 0);
  run.logic.on_state(1, zero, zero, zero);
  EXPECT_TRUE(run.heard.empty());
  run.logic.on_state(2, zero, Eigen::Vector2d(0, 4.5), zero);
  run.logic.on_tracking_error(2, Eigen::Vector2d(0.5, 0));  // a second breach: latched, not another e-stop
  ASSERT_EQ(run.heard.size(), 1u);
  EXPECT_EQ(run.heard[0].kind, Transition::Kind::Estop);
  EXPECT_EQ(run.heard[0].seq, 2u);
  EXPECT_EQ(run.heard[0].breach.limit, SafetyBreach::Limit::Velocity);
  EXPECT_EQ(run.heard[0].breach.joint, 1);
  EXPECT_EQ(run.logic.stats().estops, 1u);
  EXPECT_EQ(run.logic.stats().first_estop, "e-stop at step 2: " + run.heard[0].breach.describe());
  EXPECT_TRUE(run.logic.parameters().get<bool>("estop"));
}

TEST(Supervisor, TheOperatorTripsAndClearsTheEstopThroughItsParameter) {
  Watched run;
  run.logic.on_state(3, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  ASSERT_TRUE(run.logic.parameters().set_as("estop", true));
  ASSERT_TRUE(run.logic.parameters().set_as("estop", false));
  ASSERT_EQ(run.heard.size(), 2u);
  EXPECT_EQ(run.heard[0].kind, Transition::Kind::Estop);
  EXPECT_EQ(run.heard[0].breach.limit, SafetyBreach::Limit::Operator);
  EXPECT_EQ(run.heard[0].what, "requested (parameter estop = 1)");
  EXPECT_EQ(run.heard[0].seq, 3u) << "at the last state's step";
  EXPECT_EQ(run.heard[1].kind, Transition::Kind::Clear);
  EXPECT_FALSE(run.logic.estopped());
}

// A state of the wrong size is a breach that names its sizes, not an operator request.
TEST(Supervisor, AWrongSizeStateIsNotTakenForTheOperator) {
  Watched run;
  run.logic.on_state(1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  ASSERT_EQ(run.heard.size(), 1u);
  EXPECT_EQ(run.heard[0].what, "wrong-size state: 3 values for 2 joints");
}

TEST(Supervisor, TheRunIsOverAtItsLastStep) {
  Watched run;
  const Eigen::Vector2d zero(0, 0);
  EXPECT_FALSE(run.logic.run_over());
  run.logic.on_state(9, zero, zero, zero);
  EXPECT_FALSE(run.logic.run_over());
  run.logic.on_state(10, zero, zero, zero);
  EXPECT_TRUE(run.logic.run_over());
  EXPECT_EQ(run.logic.stats().states, 2u);
}

// A state that never arrived (lost, or written before the reader received) is counted as missed;
// a re-sent copy is not a new state, a refused one was not missed.
TEST(Supervisor, CountsTheStatesThatNeverArrived) {
  Watched run;
  const Eigen::Vector2d zero(0, 0);
  EXPECT_EQ(run.logic.stats().states_missed(), 0u);
  run.logic.on_state(3, zero, zero, zero);  // 0..2 written before this reader heard the plant
  EXPECT_EQ(run.logic.stats().states_missed(), 3u);
  run.logic.on_state(3, zero, zero, zero);  // a re-sent copy
  run.logic.on_state(4, zero, zero, zero);
  run.logic.on_state(7, zero, zero, zero);  // 5 and 6 lost
  EXPECT_EQ(run.logic.stats().states, 4u);
  EXPECT_EQ(run.logic.stats().states_distinct, 3u);
  EXPECT_EQ(run.logic.stats().states_missed(), 5u);
  run.logic.on_unchecked(SafetyBreach::Limit::UncheckedStates, 2, 9, 16);  // 8 and 9 refused by the queue
  run.logic.on_state(10, zero, zero, zero);
  EXPECT_EQ(run.logic.stats().states_missed(), 5u);
}

// States the node's queue refused were never checked: the monitor failed, which trips the e-stop
// naming it (latched: once), and is counted per topic. The newest refused state still ends the run.
TEST(Supervisor, SamplesItsQueueRefusedTripTheEstopAndStillCountTowardTheRunsEnd) {
  Watched run;
  const Eigen::Vector2d zero(0, 0);
  run.logic.on_state(4, zero, zero, zero);
  run.logic.on_unchecked(SafetyBreach::Limit::UncheckedStates, 0, 0, 16);
  EXPECT_TRUE(run.heard.empty()) << "nothing refused, nothing to report";
  run.logic.on_unchecked(SafetyBreach::Limit::UncheckedStates, 5, 9, 16);
  run.logic.on_unchecked(SafetyBreach::Limit::UncheckedTracking, 2, 0, 16);
  run.logic.on_unchecked(SafetyBreach::Limit::UncheckedStates, 0, 10, 16);  // a newest seq that came after its count
  ASSERT_EQ(run.heard.size(), 1u);
  EXPECT_EQ(run.heard[0].kind, Transition::Kind::Estop);
  EXPECT_EQ(run.heard[0].seq, 9u);
  EXPECT_EQ(run.heard[0].breach.limit, SafetyBreach::Limit::UncheckedStates);
  EXPECT_EQ(run.heard[0].breach.joint, -1);
  EXPECT_EQ(run.heard[0].breach.value, 5.0);
  EXPECT_EQ(run.heard[0].breach.bound, 16.0);
  EXPECT_EQ(run.heard[0].what, "safety monitor overflow: 5 joint_state samples never checked (its queue of 16 was full)");
  EXPECT_EQ(to_string(SafetyBreach::Limit::UncheckedTracking), "unchecked_tracking");
  EXPECT_EQ(SafetyBreach::unchecked(SafetyBreach::Limit::UncheckedTracking, 2, 16).describe(),
            "safety monitor overflow: 2 controller_status samples (tracking error) never checked (its queue of 16 was full)");
  EXPECT_EQ(run.logic.stats().states, 1u);
  EXPECT_EQ(run.logic.stats().states_unchecked, 5u);
  EXPECT_EQ(run.logic.stats().tracking_unchecked, 2u);
  EXPECT_EQ(run.logic.stats().estops, 1u);
  EXPECT_EQ(run.logic.stats().last_seq, 10u);
  EXPECT_TRUE(run.logic.run_over()) << "the run's last state was among the unchecked";
}

}  // namespace
}  // namespace adaptarm::supervisor
