// The arm seam and the arm node's safety pieces on their own: the grace window period by period
// (SPEC §11), safe mode, fault injection, the lockstep re-send timer, and the arm node driving a test-double arm over the
// in-memory transport in lockstep.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/detail/validation.hpp"
#include "adaptarm/nodes/arm_driver_template.hpp"
#include "adaptarm/nodes/arm_node.hpp"
#include "adaptarm/nodes/controller_node.hpp"
#include "arm_core.hpp"
#include "fake_arm.hpp"
#include "resend_timer.hpp"

namespace adaptarm::nodes {
namespace {

using namespace std::chrono_literals;
using Action = GraceWindow::Action;
using testing::FakeArm;

constexpr double kPeriod = 1e-3;

// A controller answering every period until `killed_at`, then silent; the command deadline is
// `deadline` periods of silence and signals again every `deadline` periods while it lasts (the
// transport's watchdog). Returns the grace window's action per period.
std::vector<Action> killed_controller(GraceWindow& grace, int killed_at, int deadline, int periods) {
  std::vector<Action> actions;
  bool safe = false;
  for (int k = 0; k < periods; ++k) {
    const bool fresh = k < killed_at;
    const int silent = k - (killed_at - 1);  // periods since the last command
    const bool missed = !fresh && silent >= deadline && silent % deadline == 0;
    actions.push_back(grace.next(fresh, missed, safe));
    safe = actions.back() == Action::kBrake;
  }
  return actions;
}

// The plant's start-up wait sleeps on a match still missing, never on one already made (that
// wait returns at once: a busy loop, which at --rt-priority starved the plant's own middleware
// threads on its CPU so that they never matched the controller).
TEST(PlantStartWait, SleepsOnTheFirstMatchStillMissing) {
  //                                state  of  command  truth  of
  EXPECT_EQ(start_wait_on(StartMatches{0, 1, 0, 0, 0}), StartWaitOn::kStateReaders);
  EXPECT_EQ(start_wait_on(StartMatches{1, 1, 0, 0, 0}), StartWaitOn::kCommandWriter) << "the case that spun";
  EXPECT_EQ(start_wait_on(StartMatches{2, 1, 0, 0, 1}), StartWaitOn::kCommandWriter);
  EXPECT_EQ(start_wait_on(StartMatches{1, 1, 1, 0, 1}), StartWaitOn::kTruthReaders);
  EXPECT_EQ(start_wait_on(StartMatches{1, 1, 1, 1, 1}), StartWaitOn::kTick) << "only the supervisor can be missing";
  EXPECT_EQ(start_wait_on(StartMatches{0, 0, 1, 0, 0}), StartWaitOn::kTick) << "--wait-for-readers 0";
}
TEST(PlantStartWait, NeverSleepsOnAMatchAlreadyMade) {
  for (int state = 0; state <= 2; ++state) {
    for (int wanted_state = 0; wanted_state <= 2; ++wanted_state) {
      for (int command = 0; command <= 1; ++command) {
        for (int truth = 0; truth <= 2; ++truth) {
          for (int wanted_truth = 0; wanted_truth <= 2; ++wanted_truth) {
            const StartMatches m{state, wanted_state, command, truth, wanted_truth};
            const StartWaitOn on = start_wait_on(m);
            const bool missing = on == StartWaitOn::kStateReaders   ? state < wanted_state
                                 : on == StartWaitOn::kCommandWriter ? command < 1
                                 : on == StartWaitOn::kTruthReaders  ? truth < wanted_truth
                                                                     : true;  // a tick always sleeps
            EXPECT_TRUE(missing) << state << "/" << wanted_state << " " << command << " " << truth << "/" << wanted_truth;
          }
        }
      }
    }
  }
}

TEST(GraceWindow, DefaultTenMillisecondsAtOneKilohertzIsTenPeriods) {
  EXPECT_EQ(GraceWindow(0.01, kPeriod).grace_periods(), 10u);
  EXPECT_EQ(GraceWindow(0.0, kPeriod).grace_periods(), 0u);
  EXPECT_EQ(GraceWindow(0.0105, kPeriod).grace_periods(), 10u);  // whole periods only
}

TEST(GraceWindow, AMissHoldsTheLastCommandForTheGraceThenBrakes) {
  GraceWindow grace(0.01, kPeriod);
  EXPECT_EQ(grace.next(true, false, false), Action::kApply);
  EXPECT_EQ(grace.next(false, false, false), Action::kApply) << "zero-order hold between commands is no miss";
  EXPECT_EQ(grace.next(false, true, false), Action::kHold);
  for (int i = 1; i < 10; ++i) EXPECT_EQ(grace.next(false, false, false), Action::kHold) << "held period " << i + 1;
  EXPECT_EQ(grace.next(false, false, false), Action::kBrake) << "past the grace window";
  EXPECT_EQ(grace.next(false, true, true), Action::kBrake);
  EXPECT_EQ(grace.next(true, false, true), Action::kApply) << "a fresh command ends the miss";
  EXPECT_EQ(grace.next(false, true, false), Action::kHold) << "and a later miss gets the whole window again";
}

// The loop's own deadline count beside the middleware's signal: a starved vendor timer thread
// (no signal through a link cut) must not leave the arm on its last command for ever.
TEST(CommandDeadline, APeriodWithoutFreshCommandsPastTheDeadlineIsAMissWithoutAnySignal) {
  CommandDeadline deadline(3);
  EXPECT_FALSE(deadline.next(true, false));
  std::vector<bool> misses;
  for (int k = 1; k <= 7; ++k) misses.push_back(deadline.next(false, false));
  EXPECT_EQ(misses, (std::vector<bool>{false, false, true, false, false, true, false})) << "one per deadline of silence";
  EXPECT_FALSE(deadline.next(true, false)) << "a fresh command ends the silence";
  EXPECT_FALSE(deadline.next(false, false));
  EXPECT_TRUE(deadline.next(false, true)) << "the middleware's signal counts at once";
  EXPECT_TRUE(deadline.next(true, true)) << "a signal that came with a late command is still a miss";
  CommandDeadline signal_only(0);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(signal_only.next(false, false)) << k;
  EXPECT_TRUE(signal_only.next(false, true));
}

TEST(GraceWindow, ZeroGraceBrakesAtOnce) {
  GraceWindow grace(0.0, kPeriod);
  EXPECT_EQ(grace.next(true, false, false), Action::kApply);
  EXPECT_EQ(grace.next(false, true, false), Action::kBrake);
}

TEST(GraceWindow, SafeModeIsOnlyLeftOnAFreshCommand) {
  GraceWindow grace(0.01, kPeriod);
  EXPECT_EQ(grace.next(false, false, true), Action::kBrake) << "e.g. after an e-stop, without a new command";
  EXPECT_EQ(grace.next(true, false, true), Action::kApply);
}

TEST(GraceWindow, AKilledControllerBrakesWithinGracePlusOneDeadline) {
  for (const double grace_s : {0.0, 0.005, 0.01}) {
    GraceWindow grace(grace_s, kPeriod);
    const int killed_at = 100, deadline = 3;  // SPEC §4: joint_command deadline = 3 periods
    const auto actions = killed_controller(grace, killed_at, deadline, 200);
    const auto first_brake = std::find(actions.begin(), actions.end(), Action::kBrake) - actions.begin();
    const auto held = std::count(actions.begin(), actions.end(), Action::kHold);
    // Silent from period 100 on: the deadline passes at 102, the last command is held over the
    // whole grace window and not a period longer.
    EXPECT_EQ(held, static_cast<long>(grace.grace_periods())) << grace_s;
    EXPECT_EQ(first_brake, killed_at - 1 + deadline + static_cast<long>(grace.grace_periods())) << grace_s;
    EXPECT_LE(first_brake - (killed_at - 1), deadline + std::llround(grace_s / kPeriod)) << grace_s;
    EXPECT_TRUE(std::all_of(actions.begin() + first_brake, actions.end(), [](Action a) { return a == Action::kBrake; }))
        << "no hold after the brake while the controller stays away";
  }
}

// The window checks its grace with the plant table's entry: the same refusal, word for word, as a
// run file's deadline_grace gets (config::validate walks the same table).
TEST(GraceWindow, RefusesANegativeOrNonFiniteGraceAsThePlantTableDoes) {
  config::ArmParameters from_run_file;
  from_run_file.deadline_grace = -0.001;
  std::string table_says;
  try {
    config::validate(from_run_file);
  } catch (const std::invalid_argument& e) {
    table_says = e.what();
  }
  ASSERT_NE(table_says.find("deadline_grace"), std::string::npos) << table_says;
  ASSERT_NE(table_says.find("-0.001"), std::string::npos) << table_says;
  try {
    GraceWindow(-0.001, kPeriod);
    FAIL() << "a negative grace was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), table_says);
  }
  GraceWindow grace(0.01, kPeriod);
  EXPECT_THROW(grace.set_grace(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(grace.grace_periods(), 10u) << "a refused value leaves the window as it was";
}

TEST(SafeModeState, HoldBrakesAndDampingAppliesMinusDTimesQd) {
  FakeArm arm(2, kPeriod, 100.0);
  arm.write_torque(Eigen::Vector2d(1000.0, -500.0));
  arm.write_torque(Eigen::Vector2d::Zero());  // q̇ = (1, -0.5)
  SafeModeState safe(SafeMode::Damping, 10.0);
  EXPECT_TRUE(safe.engage(true));
  EXPECT_FALSE(safe.engage(true)) << "already on: no second entry";
  safe.step(arm);
  EXPECT_EQ(arm.periods().back().tau, Eigen::Vector2d(-10.0, 5.0));
  safe.set_behaviour(SafeMode::Hold);
  safe.step(arm);
  EXPECT_TRUE(arm.periods().back().braked);
  EXPECT_EQ(arm.qd(), Eigen::Vector2d::Zero());
}

TEST(FaultInjector, DelayReturnsTheCommandOfLagPeriodsBeforeOnlyInItsWindow) {
  FaultInjector faults(1, kPeriod);
  faults.add({stack::FaultKind::DelayCommands, 0.010, 0.020, 0.003});
  faults.add({stack::FaultKind::DropCommands, 0.030, 0.031, 0.0});
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd command = Eigen::VectorXd::Constant(1, k);
    const double expected = k < 10 ? k : k - 3;
    EXPECT_EQ(faults.delayed(command, k * kPeriod)[0], expected) << "period " << k;
  }
  EXPECT_EQ(faults.delayed(Eigen::VectorXd::Constant(1, 20), 0.020)[0], 20.0) << "the window is [start, end)";
  EXPECT_NE(faults.active(stack::FaultKind::DropCommands, 0.030), nullptr);
  EXPECT_EQ(faults.active(stack::FaultKind::DropCommands, 0.031), nullptr);
  EXPECT_EQ(faults.active(stack::FaultKind::FreezeState, 0.0305), nullptr);
}

TEST(ResendTimer, WaitsOneMillisecondUntilARoundTripIsMeasured) {
  ResendTimer timer;
  EXPECT_EQ(timer.first_wait(), 1ms);
}

TEST(ResendTimer, FollowsTheRoundTripAsSrttPlusFourRttvarWithinItsFloors) {
  ResendTimer timer;
  timer.on_round_trip(300us);  // SRTT 300, RTTVAR 150
  EXPECT_EQ(timer.first_wait(), 1ms) << "no loss seen: the quiet floor";
  timer.on_resend();
  EXPECT_EQ(timer.first_wait(), 900us);
  timer.on_round_trip(100us);  // RTTVAR (3·150 + 200) / 4 = 162.5, SRTT (7·300 + 100) / 8 = 275
  EXPECT_EQ(timer.first_wait(), 925us);
  for (int i = 0; i < 200; ++i) timer.on_round_trip(50us);  // steady: RTTVAR → 0, SRTT → 50
  EXPECT_EQ(timer.first_wait(), ResendTimer::kFloor);
  timer.on_round_trip(100ms);
  EXPECT_EQ(timer.first_wait(), ResendTimer::kCap);
}

TEST(ResendTimer, TheShortFloorLastsTheLossMemoryThenTheQuietOneReturns) {
  ResendTimer timer;
  timer.on_resend();
  for (std::uint32_t i = 0; i + 1 < ResendTimer::kLossMemory; ++i) timer.on_round_trip(50us);
  EXPECT_EQ(timer.first_wait(), ResendTimer::kFloor);
  timer.on_round_trip(50us);
  EXPECT_EQ(timer.first_wait(), ResendTimer::kQuietFloor);
}

TEST(ResendTimer, BackoffDoublesUpToTheCap) {
  EXPECT_EQ(ResendTimer::backoff(200us), 400us);
  EXPECT_EQ(ResendTimer::backoff(40ms), ResendTimer::kCap);
}

// The arm seam a real driver implements (arm_interface.hpp) has no simulation side: the node
// clamps to the driver's limits, drives its lifecycle, and refuses a scenario that schedules
// disturbances, payload changes or faults for it when it is configured, naming them.
TEST(ArmInterface, ATemplateDriverHasNoSimulationSideAndItsSchedulesAreRefusedAtConfiguration) {
  TemplateArmDriver driver(2, kPeriod, Eigen::Vector2d(5.0, 5.0));
  EXPECT_EQ(driver.simulation(), nullptr);
  EXPECT_EQ(driver.limits().effort, Eigen::Vector2d(5.0, 5.0));
  driver.write_torque(Eigen::Vector2d(5.0, -5.0));
  EXPECT_EQ(driver.seq(), 1u);

  const std::string dir = ADAPTARM_CONFIG_DIR;
  const auto run = config::make_run_config(dir + "/robots/two_link_paper.yaml", dir + "/controllers/rbf_smc.yaml",
                                           dir + "/scenarios/paper_disturbance.yaml");
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = 232;
  auto p = transport::make_participant(t);
  ArmNodeConfig config;
  config.scenario = run.scenario;
  try {
    ArmNode node(config, std::make_unique<TemplateArmDriver>(2, kPeriod, Eigen::Vector2d(5.0, 5.0)), *p);
    FAIL() << "a real arm accepted a simulated disturbance schedule";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("template arm driver, which is not a simulated arm"), std::string::npos) << what;
    EXPECT_NE(what.find("1 disturbances"), std::string::npos) << what;
  }
  // Without a schedule the same arm is accepted.
  config.scenario.reset();
  EXPECT_NO_THROW(ArmNode(config, std::make_unique<TemplateArmDriver>(2, kPeriod, Eigen::Vector2d(5.0, 5.0)), *p));
}

// The realtime period as the realtime loop runs it (ArmCore::realtime_command + advance), period
// by period without a wall clock: a controller answering each period, then killed (silent from
// period 100; the transport's deadline signals after 3 silent periods and every 3 after that)
// and, in the second case, back after `back_after` silent periods.
struct RealtimeRun {
  std::vector<FakeArm::Period> periods;
  ArmNodeStats stats;
  std::vector<msg::Event> events;
};
RealtimeRun run_realtime_periods(int domain, double grace_s, int back_after) {
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = domain;
  auto p = transport::make_participant(t);
  stack::StackSettings stack;
  stack.mode = transport::ClockMode::kRealtime;
  transport::QosProfile all = stack::stack_qos(transport::topics::kEvent, stack);
  auto events = p->create_subscriber<msg::Event>(all);
  ArmNodeConfig config;
  config.stack = stack;
  config.parameters.deadline_grace = grace_s;
  auto fake = std::make_unique<FakeArm>(2, kPeriod, 50.0);
  const FakeArm& arm = *fake;
  RealtimeRun run;
  {
    ArmCore core(config, std::move(fake), *p);
    const Eigen::VectorXd command = Eigen::Vector2d(1.0, -1.0);
    constexpr int kKilledAt = 100, kDeadline = 3;
    for (int k = 0; k < 200; ++k) {
      const bool answering = k < kKilledAt || (back_after > 0 && k >= kKilledAt + back_after);
      const int silent = k - (kKilledAt - 1);
      const bool missed = !answering && silent >= kDeadline && silent % kDeadline == 0;
      core.advance(core.realtime_command(&command, answering, missed), run.stats);
    }
    run.periods = arm.periods();
  }  // the core's event sender writes what it queued before it stops
  run.events = events->take_all();
  return run;
}

TEST(ArmCoreRealtime, AKilledControllerIsHeldForTheGraceWindowThenBraked) {
  const RealtimeRun run = run_realtime_periods(224, 0.01, 0);
  ASSERT_EQ(run.periods.size(), 200u);
  // Silent from 100: deadline at 102; held 102..111 with the last command; braked from 112 on,
  // i.e. within grace (10) + one deadline (3) of the last command at 99.
  for (int k = 0; k < 112; ++k) EXPECT_FALSE(run.periods[k].braked) << "period " << k;
  for (int k = 102; k < 112; ++k) EXPECT_EQ(run.periods[k].tau, Eigen::Vector2d(1.0, -1.0)) << "held period " << k;
  for (int k = 112; k < 200; ++k) EXPECT_TRUE(run.periods[k].braked) << "period " << k;
  EXPECT_EQ(run.stats.held_periods, 10u);
  EXPECT_EQ(run.stats.safe_mode_entries, 1u);
  EXPECT_EQ(run.stats.deadline_misses, 33u) << "every deadline signal of the silence is counted";
  int enters = 0;
  for (const auto& e : run.events) {
    if (e.kind != msg::EventKind::kSafeModeEnter) continue;
    ++enters;
    EXPECT_NE(e.detail.find("deadline_grace (10 periods held)"), std::string::npos) << e.detail;
  }
  EXPECT_EQ(enters, 1);
}

TEST(ArmCoreRealtime, AControllerBackWithinTheGraceWindowNeverBrakesTheArm) {
  const RealtimeRun run = run_realtime_periods(225, 0.01, 8);  // back at 108, held 102..107
  for (const auto& period : run.periods) EXPECT_FALSE(period.braked);
  EXPECT_EQ(run.stats.held_periods, 6u);
  EXPECT_EQ(run.stats.safe_mode_entries, 0u);
  bool resumed = false;
  for (const auto& e : run.events) {
    EXPECT_NE(e.kind, msg::EventKind::kSafeModeEnter);
    if (e.kind == msg::EventKind::kInfo && e.detail.find("after 6 periods held") != std::string::npos) {
      resumed = true;
      EXPECT_EQ(e.value, 6.0);
    }
  }
  EXPECT_TRUE(resumed) << "the hold is recorded as an event";
}

TEST(ArmCoreRealtime, ZeroGraceBrakesAtTheFirstMissedDeadline) {
  const RealtimeRun run = run_realtime_periods(226, 0.0, 0);
  for (int k = 0; k < 102; ++k) EXPECT_FALSE(run.periods[k].braked) << "period " << k;
  for (int k = 102; k < 200; ++k) EXPECT_TRUE(run.periods[k].braked) << "period " << k;
  EXPECT_EQ(run.stats.held_periods, 0u);
  EXPECT_EQ(run.stats.safe_mode_entries, 1u);
}

// The setting of the ArmNode tests below: the paper's lockstep run, three participants on one
// in-memory domain (the arm node's, the controller's, the test's) and the controller node.
struct PaperControllerInMemory {
  explicit PaperControllerInMemory(int domain)
      : run(paper_run()),
        arm_p(participant(domain)),
        controller_p(participant(domain)),
        test_p(participant(domain)),
        controller({run.robot, run.controller, run.scenario.trajectory, stack, "controller"}, *controller_p) {}
  ArmNodeConfig arm_config(double duration) const {
    ArmNodeConfig config;
    config.stack = stack;
    config.duration = duration;
    return config;
  }
  static config::RunConfig paper_run() {
    const std::string dir = ADAPTARM_CONFIG_DIR;
    return config::make_run_config(dir + "/robots/two_link_paper.yaml", dir + "/controllers/rbf_smc.yaml",
                                   dir + "/scenarios/paper_nominal.yaml");
  }
  static std::unique_ptr<transport::Participant> participant(int domain) {
    transport::TransportConfig t;
    t.vendor = transport::Vendor::kInMemory;
    t.domain_id = domain;
    return transport::make_participant(t);
  }

  config::RunConfig run;
  stack::StackSettings stack;
  std::unique_ptr<transport::Participant> arm_p, controller_p, test_p;
  ControllerNode controller;
};

// The arm node drives any ArmInterface: with the test double and the paper's controller in
// lockstep, every period applies exactly the command that answered that period's state.
TEST(ArmNode, DrivesATestDoubleArmWithTheCommandAnsweringEachState) {
  PaperControllerInMemory s(231);
  const stack::StackSettings& stack = s.stack;
  auto fake = std::make_unique<FakeArm>(2, stack.control_period, 50.0);
  const FakeArm& arm = *fake;
  ArmNode node(s.arm_config(0.3), std::move(fake), *s.arm_p);

  std::mutex m;
  std::map<std::uint64_t, std::vector<double>> command_for_state;
  transport::SubscriberCallbacks<msg::JointCommand> commands;
  commands.on_data = [&](const msg::JointCommand& c) {
    std::lock_guard<std::mutex> lock(m);
    command_for_state[c.state_seq] = c.tau;
  };
  transport::QosProfile all = stack::stack_qos(transport::topics::kJointCommand, stack);
  all.history = transport::QosProfile::History::kKeepAll;
  all.deadline_s.reset();
  auto command_sub = s.test_p->create_subscriber<msg::JointCommand>(all, commands);
  auto truth_sub = s.test_p->create_subscriber<msg::PlantTruth>(stack::stack_qos(transport::topics::kPlantTruth, stack));

  std::atomic<bool> stop{false};
  std::thread controller_thread([&] { s.controller.run(stop); });
  auto done = std::async(std::launch::async, [&] { return node.run(stop); });
  const bool ended = done.wait_for(60s) == std::future_status::ready;
  stop = true;
  controller_thread.join();
  ASSERT_TRUE(ended) << "the run did not end";
  EXPECT_EQ(done.get(), 0);

  ASSERT_EQ(arm.periods().size(), 300u);
  EXPECT_EQ(node.stats().commands_applied, 300u);
  EXPECT_EQ(node.stats().deadline_misses, 0u);
  std::lock_guard<std::mutex> lock(m);
  for (std::uint64_t k = 0; k < 300; ++k) {
    ASSERT_TRUE(command_for_state.count(k)) << k;
    Eigen::VectorXd expected = Eigen::Map<const Eigen::VectorXd>(command_for_state[k].data(), 2);
    expected = expected.cwiseMax(-50.0).cwiseMin(50.0);
    EXPECT_FALSE(arm.periods()[k].braked) << k;
    EXPECT_EQ(arm.periods()[k].tau, expected) << "period " << k;
  }
  EXPECT_TRUE(truth_sub->take_all().empty()) << "an arm without ground truth sends no plant_truth";
}

// Without a supervisor the arm node ends the run, and run_end is the controller's one cue to stop.
// A reader whose match completed after the first run_end (discovery repaired late over a lossy
// link: netns_two_hosts) still gets one, because the arm node repeats it while a joint_command
// writer is matched; the controller withdraws its writer at run_end, the repeats then stop.
TEST(ArmNode, RepeatsRunEndUntilTheControllerLeavesSoALateEventReaderStillGetsIt) {
  PaperControllerInMemory s(232);
  const stack::StackSettings& stack = s.stack;
  ArmNode node(s.arm_config(0.05), std::make_unique<FakeArm>(2, stack.control_period, 50.0), *s.arm_p);
  // A second joint_command writer that stays: it keeps the arm node repeating after the
  // controller left, until the late reader has had its run_end.
  auto stayer = s.test_p->create_publisher<msg::JointCommand>(stack::stack_qos(transport::topics::kJointCommand, stack));
  auto early = s.test_p->create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack));
  auto commands = s.test_p->create_subscriber<msg::JointCommand>(stack::stack_qos(transport::topics::kJointCommand, stack));
  auto run_ends = [](transport::Subscriber<msg::Event>& events) {
    int n = 0;
    for (const msg::Event& e : events.take_all()) n += e.kind == msg::EventKind::kRunEnd ? 1 : 0;
    return n;
  };

  std::atomic<bool> stop{false};
  auto controller_done = std::async(std::launch::async, [&] { return s.controller.run(stop); });
  auto done = std::async(std::launch::async, [&] { return node.run(stop); });
  const auto bound = std::chrono::steady_clock::now() + 60s;
  int early_run_ends = 0;
  while (early_run_ends == 0 && std::chrono::steady_clock::now() < bound) {
    early->wait_for_data(10ms);
    early_run_ends += run_ends(*early);
  }
  ASSERT_EQ(early_run_ends, 1) << "no run_end from the arm node";
  auto late = s.test_p->create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack));
  int late_run_ends = 0;
  while (late_run_ends == 0 && std::chrono::steady_clock::now() < bound) {
    late->wait_for_data(10ms);
    late_run_ends += run_ends(*late);
  }
  EXPECT_GE(late_run_ends, 1) << "a reader matched after the first run_end never got one";
  // The controller stopped on the run_end and withdrew its writer: only the stayer is left.
  const bool controller_ended = controller_done.wait_for(60s) == std::future_status::ready;
  EXPECT_TRUE(controller_ended) << "the controller did not stop at run_end";
  EXPECT_EQ(commands->matched_count(), 1) << "the controller's joint_command writer is still there";
  stayer.reset();
  const bool ended = done.wait_for(60s) == std::future_status::ready;
  stop = true;
  ASSERT_TRUE(ended) << "the arm node did not end after the last joint_command writer left";
  EXPECT_EQ(done.get(), 0);
  if (controller_ended) {
    EXPECT_EQ(controller_done.get(), 0);
  }
}

// The arm node's table (config::visit_arm_parameters) walked through its surfaces: every entry
// is a run-file key landing in RunConfig::plant, refused there, by the node's validation and by
// its live registry for the same bad value (naming it), live with its units, and applied to the
// safe mode or the grace window when set. The table's order is the registry's.
TEST(ParameterTable, EveryPlantParameterLoadsIsRefusedIsLiveAndHasItsUnits) {
  const std::string cfg = ADAPTARM_CONFIG_DIR;
  const auto run_file = std::filesystem::temp_directory_path() / ("adaptarm_plant_table_" + std::to_string(::getpid()) + ".yaml");
  // The run file with one more top-level line; what load_run_config made of it, or its refusal.
  auto load = [&](const std::string& line, config::ArmParameters& out) -> std::string {
    std::ofstream(run_file) << "robot: " << cfg << "/robots/two_link_paper.yaml\n"
                            << "controller: " << cfg << "/controllers/pd_robust.yaml\n"
                            << "scenario: " << cfg << "/scenarios/paper_nominal.yaml\n"
                            << line << "\n";
    try {
      out = config::load_run_config(run_file.string()).plant;
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = 231;
  auto p = transport::make_participant(t);
  auto core_with = [&](const config::ArmParameters& parameters) {
    ArmNodeConfig config;
    config.parameters = parameters;
    return std::make_unique<ArmCore>(config, std::make_unique<FakeArm>(2, kPeriod, 50.0), *p);
  };
  // What the node applies, as the registry's list of values (safe_mode: 1 = damping).
  auto applied = [](ArmCore& core, const std::string& name) -> double {
    if (name == "damping") return core.safe_mode().damping();
    if (name == "safe_mode") return core.safe_mode().behaviour() == SafeMode::Damping ? 1.0 : 0.0;
    return core.grace().grace_s();
  };

  std::vector<std::string> walked;
  const config::ArmParameters defaults;
  config::visit_arm_parameters([&](const common::ParameterSpec& spec, auto member) {
    walked.push_back(spec.name);
    SCOPED_TRACE(spec.name);
    constexpr bool is_mode = std::is_same_v<decltype(member), SafeMode config::ArmParameters::*>;
    // A good value other than the default, and a bad one, as YAML text and on the wire.
    std::string good_text = "0.25", bad_text = "-1";
    double good = 0.25, bad = -1.0;
    if constexpr (is_mode) {
      good_text = "damping", bad_text = "brake", good = 1.0, bad = 0.5;
    } else if (spec.constraint == common::Constraint::Positive) {
      bad_text = "0", bad = 0.0;
    }

    // Run file: the key lands in the member; the bad value is refused naming the key and value.
    config::ArmParameters loaded;
    ASSERT_EQ(load(spec.name + ": " + good_text, loaded), "");
    config::ArmParameters expected = defaults;
    if constexpr (is_mode) {
      expected.*member = SafeMode::Damping;
    } else {
      expected.*member = good;
    }
    EXPECT_EQ(loaded.*member, expected.*member);
    const std::string refused_yaml = load(spec.name + ": " + bad_text, loaded);
    EXPECT_NE(refused_yaml.find(spec.name), std::string::npos) << refused_yaml;
    EXPECT_NE(refused_yaml.find("'" + bad_text + "'"), std::string::npos) << refused_yaml;

    // Validation: the node refuses the bad value in its config, naming field and value.
    if constexpr (!is_mode) {
      config::ArmParameters invalid = defaults;
      invalid.*member = bad;
      try {
        core_with(invalid);
        ADD_FAILURE() << "the node must refuse " << bad;
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), spec.name + " = " + adaptarm::detail::format_value(bad) + ": " +
                                             common::violation(spec.constraint, bad));
      }
    }

    // Live: declared as the table says, set and applied, refused with the units, nothing changed.
    auto core = core_with(defaults);
    common::ParameterRegistry& live = core->parameters();
    const common::ParameterSpec* declared = live.spec(spec.name);
    ASSERT_NE(declared, nullptr);
    EXPECT_EQ(declared->constraint, spec.constraint);
    EXPECT_EQ(declared->units, spec.units);
    EXPECT_EQ(declared->units.empty(), is_mode) << "every number has a unit, the flag none";
    ASSERT_TRUE(live.set(spec.name, {good}));
    EXPECT_EQ(applied(*core, spec.name), good);
    const common::ParameterResult refused = live.set(spec.name, {bad});
    EXPECT_EQ(refused.reason, spec.name + " = [" + adaptarm::detail::format_value(bad) + "]: " +
                                  common::violation(spec.constraint, bad) + (spec.units.empty() ? "" : " (" + spec.units + ")"));
    EXPECT_EQ(applied(*core, spec.name), good) << "a refusal changes nothing";

    // The default satisfies the constraint, and is what an unconfigured node runs with.
    if constexpr (!is_mode) {
      EXPECT_TRUE(common::satisfies(spec.constraint, defaults.*member));
    }
    EXPECT_EQ(applied(*core_with(defaults), spec.name), is_mode ? 0.0 : static_cast<double>(defaults.*member));
  });
  std::filesystem::remove(run_file);
  EXPECT_EQ(walked, (std::vector<std::string>{"damping", "safe_mode", "deadline_grace"}));
  std::vector<std::string> listed;
  for (const common::ParameterSpec& spec : core_with(defaults)->parameters().specs()) listed.push_back(spec.name);
  EXPECT_EQ(listed, walked) << "the registry lists the table, in its order";
}

}  // namespace
}  // namespace adaptarm::nodes
