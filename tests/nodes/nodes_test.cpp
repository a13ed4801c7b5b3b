// The nodes wired together over the in-memory transport, in lockstep, in one process: parameter
// changes take effect at their step and nowhere else, refused requests change nothing, the
// supervisor's scenario equals the in-process run, safety limits and faults reach safe mode.
#include <gtest/gtest.h>

#include <map>

#include <algorithm>
#include <future>
#include <sstream>
#include <thread>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/nodes/controller_node.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"
#include "adaptarm/stack/roster.hpp"
#include "adaptarm/nodes/ros2_joint_states.hpp"
#include "adaptarm/nodes/arm_node.hpp"
#include "adaptarm/nodes/sim_arm.hpp"
#include "adaptarm/nodes/supervisor_node.hpp"
#include "adaptarm/sim/safety.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::nodes {
namespace {

using namespace std::chrono_literals;
const std::string kDir = ADAPTARM_CONFIG_DIR;

std::unique_ptr<transport::Participant> memory(int domain) {
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = domain;
  return transport::make_participant(t);
}

config::RunConfig paper(const std::string& scenario, double duration) {
  auto run = config::make_run_config(kDir + "/robots/two_link_paper.yaml", kDir + "/controllers/rbf_smc.yaml",
                                     kDir + "/scenarios/" + scenario + ".yaml");
  run.scenario.duration = duration;
  return run;
}

// A plant + controller (+ supervisor) stack in threads on one in-memory domain.
class Stack {
 public:
  Stack(int domain, const config::RunConfig& run, bool with_supervisor)
      : plant_p_(memory(domain)), controller_p_(memory(domain)), supervisor_p_(memory(domain)), test_p_(memory(domain)) {
    stack::StackSettings stack;
    ControllerNodeConfig cc{run.robot, run.controller, run.scenario.trajectory, stack, "controller"};
    controller_ = std::make_unique<ControllerNode>(cc, *controller_p_);
    SimArmConfig arm;
    arm.robot = run.robot;
    arm.initial_q = run.scenario.initial_q;
    arm.initial_qd = run.scenario.initial_qd;
    arm.control_period = stack.control_period;
    ArmNodeConfig pc;
    pc.stack = stack;
    if (with_supervisor) {
      pc.wait_for_supervisor = true;
      pc.wait_for_readers = 2;
      SupervisorNodeConfig sc;
      sc.scenario = run.scenario;
      sc.limits = sim::safety_limits_for(run.robot);
      sc.stack = stack;
      sc.expect_event_readers = 2;
      supervisor_ = std::make_unique<SupervisorNode>(sc, *supervisor_p_);
    } else {
      pc.scenario = run.scenario;
    }
    plant_ = std::make_unique<ArmNode>(pc, std::make_unique<SimArm>(arm), *plant_p_);
    events = test_p_->create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack));
    transport::QosProfile every_answer = stack::stack_qos(transport::topics::kParamEvent, stack);
    every_answer.history = transport::QosProfile::History::kKeepAll;  // the test reads them all at the end
    param_events = test_p_->create_subscriber<msg::ParamEvent>(every_answer);
    states = test_p_->create_subscriber<msg::JointState>(stack::stack_qos(transport::topics::kJointState, stack));
    requests = test_p_->create_publisher<msg::ParamRequest>(stack::stack_qos(transport::topics::kParamRequest, stack));
  }
  void start() {
    threads_.emplace_back([this] { controller_->run(stop_); });
    if (supervisor_) threads_.emplace_back([this] { supervisor_->run(stop_); });
    threads_.emplace_back([this] {
      plant_->run(stop_);
      plant_done_.set_value();
    });
  }
  // Until the plant ends the run (bounded: a hung stack fails the test instead of hanging it).
  void join() {
    EXPECT_EQ(plant_done_future_.wait_for(120s), std::future_status::ready) << "the run did not end";
    stop_ = true;
    for (auto& t : threads_) t.join();
    threads_.clear();
  }
  ~Stack() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  const ArmNodeStats& plant_stats() const { return plant_->stats(); }

  std::unique_ptr<transport::Subscriber<msg::Event>> events;
  std::unique_ptr<transport::Subscriber<msg::ParamEvent>> param_events;
  std::unique_ptr<transport::Subscriber<msg::JointState>> states;
  std::unique_ptr<transport::Publisher<msg::ParamRequest>> requests;

 private:
  std::unique_ptr<transport::Participant> plant_p_, controller_p_, supervisor_p_, test_p_;
  std::unique_ptr<ControllerNode> controller_;
  std::unique_ptr<ArmNode> plant_;
  std::unique_ptr<SupervisorNode> supervisor_;
  std::atomic<bool> stop_{false};
  std::promise<void> plant_done_;
  std::future<void> plant_done_future_ = plant_done_.get_future();
  std::vector<std::thread> threads_;
};

// rt/joint_states: ROS 2's publisher defaults in realtime; in lockstep the recorded topics' QoS
// (a transient-local reader that matched late still gets step 0, and a lost sample can be
// repaired at lockstep speed), offered to any ROS 2 subscriber since reliable/transient-local
// satisfy every request.
TEST(Nodes, Ros2JointStatesKeepEveryLockstepStepForLateReaders) {
  using Q = transport::QosProfile;
  stack::StackSettings lockstep;
  lockstep.mode = transport::ClockMode::kLockstep;
  const Q l = stack::ros2_joint_states_qos(lockstep);
  const Q recorded = stack::recorded_qos(transport::topics::kJointState, lockstep);
  EXPECT_EQ(l.reliability, Q::Reliability::kReliable);
  EXPECT_EQ(l.durability, Q::Durability::kTransientLocal);
  EXPECT_EQ(l.durability, recorded.durability);
  EXPECT_EQ(l.history, Q::History::kKeepLast);
  EXPECT_EQ(l.depth, stack::kLockstepHistoryDepth);
  EXPECT_EQ(l.depth, recorded.depth);

  stack::StackSettings realtime;
  realtime.mode = transport::ClockMode::kRealtime;
  const Q r = stack::ros2_joint_states_qos(realtime);
  const Q ros = stack::ros2_default_qos();
  EXPECT_EQ(r.reliability, ros.reliability);
  EXPECT_EQ(r.durability, Q::Durability::kVolatile);
  EXPECT_EQ(r.depth, 10);
}

TEST(Nodes, SupervisedLockstepEqualsSimForPayloadAndDisturbance) {
  int domain = 201;
  for (const char* scenario : {"paper_payload", "paper_disturbance"}) {
    const auto run = paper(scenario, 6.0);  // past the 5 s disturbance onset
    Stack stack(domain++, run, true);
    stack.start();
    stack.join();
    const auto states = stack.states->take_all();  // keep-last 1 per the stack QoS: the final state
    ASSERT_FALSE(states.empty());
    const sim::RunResult ref = sim::run_closed_loop(run);
    EXPECT_EQ(states.back().seq, 6000u) << scenario;
    // Bitwise: same code path, scenario events delivered over the (in-memory) transport.
    EXPECT_EQ(states.back().q, (std::vector<double>{ref.final_q[0], ref.final_q[1]})) << scenario;
    EXPECT_EQ(stack.plant_stats().deadline_misses, 0u);
  }
}

// Runs the nominal case for 1 s and returns every command; `during` runs in the test thread while
// the stack runs (it may send parameter requests).
template <class F>
std::vector<msg::JointCommand> commands_of_run(int domain, F&& during, std::vector<msg::ParamEvent>* answers) {
  Stack stack(domain, paper("paper_nominal", 1.0), false);
  // Keep-all copy of the commands: the stack QoS is keep-last 1, so collect in the callback way:
  // a dedicated reliable keep-all subscriber.
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = domain;
  auto p = transport::make_participant(t);
  transport::QosProfile all = stack::stack_qos(transport::topics::kJointCommand, stack::StackSettings{});
  all.history = transport::QosProfile::History::kKeepAll;
  all.deadline_s.reset();
  std::vector<msg::JointCommand> got;
  std::mutex m;
  transport::SubscriberCallbacks<msg::JointCommand> cb;
  cb.on_data = [&](const msg::JointCommand& c) {
    std::lock_guard<std::mutex> lock(m);
    got.push_back(c);
  };
  auto sub = p->create_subscriber<msg::JointCommand>(all, cb);
  stack.start();
  during(stack);
  stack.join();
  if (answers) {
    for (auto& e : stack.param_events->take_all()) answers->push_back(e);
  }
  // The nodes run on their own threads: a plant whose answer came later than its re-send timer
  // re-sends the state and the controller re-sends its command. One command per state, the
  // repeats identical. The last state (the run's end) needs no answer: whether one is sent
  // before the controller sees run_end is a race of two topics.
  std::lock_guard<std::mutex> lock(m);
  const std::uint64_t last_state = 1000;  // 1 s at 1 ms
  std::vector<msg::JointCommand> once;
  for (auto& c : got) {
    if (c.state_seq >= last_state) continue;
    if (!once.empty() && c.state_seq == once.back().state_seq) {
      EXPECT_EQ(c, once.back()) << "a re-sent command differs from the first, state " << c.state_seq;
      continue;
    }
    once.push_back(std::move(c));
  }
  return once;
}

void wait_for_step(Stack& stack, std::uint64_t seq) {
  for (int i = 0; i < 10000; ++i) {
    stack.states->wait_for_data(10ms);
    if (auto s = stack.states->take_latest(); s && s->seq >= seq) return;
  }
  FAIL() << "stack never reached step " << seq;
}

TEST(Nodes, GainChangeAtStepKChangesCommandsFromKOnAndNotBefore) {
  const auto reference = commands_of_run(211, [](Stack&) {}, nullptr);
  std::vector<msg::ParamEvent> answers;
  const auto changed = commands_of_run(212, [](Stack& s) {
    wait_for_step(s, 300);
    msg::ParamRequest r{42, "controller", "K", {40.0, 40.0}};
    ASSERT_TRUE(s.requests->publish(r));
  }, &answers);
  ASSERT_GE(reference.size(), 1000u);
  ASSERT_EQ(changed.size(), reference.size());
  std::optional<msg::ParamEvent> answer;
  for (const auto& a : answers) {
    if (a.request_id == 42) answer = a;
  }
  ASSERT_TRUE(answer) << "the request was acknowledged";
  ASSERT_TRUE(answer->accepted) << answer->reason;
  const std::uint64_t k = answer->applied_at_seq;
  ASSERT_GE(k, 300u);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    ASSERT_EQ(changed[i].state_seq, reference[i].state_seq);
    if (changed[i].state_seq < k) {
      EXPECT_EQ(changed[i].tau, reference[i].tau) << "step " << changed[i].state_seq << " is before the change";
    }
  }
  // At step k the state is still identical (commands before k were), so only K explains a change.
  EXPECT_NE(changed[k].tau, reference[k].tau);
  bool k_listed = false;
  for (const auto& p : answer->parameters) k_listed |= p.name == "K" && p.values == std::vector<double>{40.0, 40.0};
  EXPECT_TRUE(k_listed) << "the answer carries the new full parameter set";
}

TEST(Nodes, RefusedRequestsLeaveTheRunningParametersUntouched) {
  const auto reference = commands_of_run(213, [](Stack&) {}, nullptr);
  std::vector<msg::ParamEvent> answers;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<msg::ParamRequest> bad = {
      {1, "controller", "K", {-5.0}},              // K must be > 0
      {2, "controller", "lambda", {nan, 5.0}},     // non-finite
      {3, "controller", "gain_magic", {1.0}},      // unknown name
      {4, "controller", "K", {10.0, 10.0, 10.0}},  // 3 values for 2 joints
      {5, "controller", "freeze_adaptation", {0.5}},
  };
  const auto changed = commands_of_run(214, [&](Stack& s) {
    wait_for_step(s, 200);
    for (const auto& r : bad) ASSERT_TRUE(s.requests->publish(r));
  }, &answers);
  ASSERT_EQ(changed.size(), reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) ASSERT_EQ(changed[i].tau, reference[i].tau) << "step " << i;
  for (const auto& r : bad) {
    const auto a = std::find_if(answers.begin(), answers.end(), [&](const auto& e) { return e.request_id == r.request_id; });
    ASSERT_NE(a, answers.end()) << "request " << r.request_id << " acknowledged";
    EXPECT_FALSE(a->accepted);
    EXPECT_NE(a->reason.find(r.name), std::string::npos) << a->reason;
  }
}

// The plant's live parameters come from one registry: deadline_grace is set, listed in the
// answer, and a bad value or name is refused naming it while the running value stays.
TEST(Nodes, PlantDeadlineGraceIsALiveParameterAndBadValuesAreRefused) {
  std::vector<msg::ParamEvent> answers;
  (void)commands_of_run(215, [](Stack& s) {
    wait_for_step(s, 200);
    ASSERT_TRUE(s.requests->publish(msg::ParamRequest{31, "plant", "deadline_grace", {0.02}}));
    ASSERT_TRUE(s.requests->publish(msg::ParamRequest{32, "plant", "deadline_grace", {-0.5}}));
    ASSERT_TRUE(s.requests->publish(msg::ParamRequest{33, "plant", "grace", {0.1}}));
  }, &answers);
  const auto answer = [&](std::uint64_t id) {
    const auto a = std::find_if(answers.begin(), answers.end(), [&](const auto& e) { return e.request_id == id; });
    EXPECT_NE(a, answers.end()) << "request " << id << " acknowledged";
    return a == answers.end() ? msg::ParamEvent{} : *a;
  };
  const auto grace_in = [](const msg::ParamEvent& e) {
    for (const auto& p : e.parameters) {
      if (p.name == "deadline_grace") return p.values;
    }
    return std::vector<double>{};
  };
  const msg::ParamEvent set = answer(31);
  EXPECT_TRUE(set.accepted) << set.reason;
  EXPECT_EQ(grace_in(set), std::vector<double>{0.02});
  const msg::ParamEvent negative = answer(32);
  EXPECT_FALSE(negative.accepted);
  EXPECT_NE(negative.reason.find("deadline_grace = [-0.5]: must be >= 0 (s)"), std::string::npos) << negative.reason;
  EXPECT_EQ(grace_in(negative), std::vector<double>{0.02}) << "the running value stays";
  const msg::ParamEvent unknown = answer(33);
  EXPECT_FALSE(unknown.accepted);
  EXPECT_NE(unknown.reason.find("unknown parameter for plant (it has damping, safe_mode, deadline_grace)"),
            std::string::npos)
      << unknown.reason;
}

// The supervisor's limits are typed per-joint entries of the same registry: one value is
// broadcast to every joint, a bad one is refused naming the limit, the value and its units.
// Sent before the start: the supervisor answers them in its first loop pass, before any state.
TEST(Nodes, SupervisorLimitsAreLiveParametersWithUnits) {
  const auto run = paper("paper_nominal", 0.2);
  const Eigen::VectorXd tracking_limit = sim::safety_limits_for(run.robot).tracking_error;
  Stack stack(216, run, true);
  ASSERT_TRUE(stack.requests->publish(msg::ParamRequest{51, "supervisor", "velocity_limit", {50.0}}));
  ASSERT_TRUE(stack.requests->publish(msg::ParamRequest{52, "supervisor", "tracking_error_limit", {-1.0}}));
  stack.start();
  stack.join();
  std::map<std::uint64_t, msg::ParamEvent> answers;
  for (auto& e : stack.param_events->take_all()) {
    if (e.target == "supervisor") answers[e.request_id] = e;
  }
  ASSERT_EQ(answers.count(51), 1u);
  ASSERT_EQ(answers.count(52), 1u);
  EXPECT_TRUE(answers[51].accepted) << answers[51].reason;
  const auto value_of = [](const msg::ParamEvent& e, const std::string& name) {
    for (const auto& p : e.parameters) {
      if (p.name == name) return p.values;
    }
    return std::vector<double>{};
  };
  EXPECT_EQ(value_of(answers[51], "velocity_limit"), (std::vector<double>{50.0, 50.0}));
  EXPECT_FALSE(answers[52].accepted);
  EXPECT_EQ(answers[52].reason, "tracking_error_limit = [-1]: must be > 0 (rad)");
  EXPECT_EQ(value_of(answers[52], "tracking_error_limit"), to_std(tracking_limit)) << "the running limit stays";
}

// The supervisor checks what its queues hold, oldest first; what a full queue refused was never
// checked, so the monitor failed: counted per topic, an e-stop naming it, and the newest refused
// state still ends the run. Deterministic: every sample goes in before run(), so none is taken
// until the queues are full.
TEST(Nodes, SamplesBeyondTheSupervisorsQueuesAreCountedAndEstopTheRun) {
  auto supervisor_p = memory(231), test_p = memory(231);
  const stack::StackSettings stack;
  constexpr std::uint64_t kStatesOver = 5, kStatusesOver = 3;
  constexpr std::uint64_t kLast = kSupervisorQueueCapacity + kStatesOver - 1;  // states 0 … kLast
  SupervisorNodeConfig sc;
  sc.scenario = paper("paper_nominal", 1.0).scenario;
  sc.scenario.duration = static_cast<double>(kLast) * stack.control_period;  // its last step: kLast
  sc.limits = supervisor::SafetyLimits::unbounded(2);
  sc.stack = stack;
  sc.expect_event_readers = 1;
  SupervisorNode node(sc, *supervisor_p);
  auto events = test_p->create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack));
  auto states = test_p->create_publisher<msg::JointState>(stack::stack_qos(transport::topics::kJointState, stack));
  auto statuses =
      test_p->create_publisher<msg::ControllerStatus>(stack::stack_qos(transport::topics::kControllerStatus, stack));
  msg::JointState state;
  state.q = state.qd = state.tau = {0.0, 0.0};
  for (std::uint64_t seq = 0; seq <= kLast; ++seq) {
    state.seq = seq;
    ASSERT_TRUE(states->publish(state));
  }
  msg::ControllerStatus status;
  status.error = {0.0, 0.0};
  for (std::uint64_t seq = 0; seq < kSupervisorQueueCapacity + kStatusesOver; ++seq) {
    status.state_seq = seq;
    ASSERT_TRUE(statuses->publish(status));
  }
  const std::atomic<bool> stop{false};
  EXPECT_EQ(node.run(stop), 0);  // by itself: the run's last state was among the refused
  const SupervisorNodeStats& stats = node.stats();
  EXPECT_EQ(stats.states, kSupervisorQueueCapacity);
  EXPECT_EQ(stats.states_unchecked, kStatesOver);
  EXPECT_EQ(stats.tracking_unchecked, kStatusesOver);
  EXPECT_EQ(stats.last_seq, kLast);
  EXPECT_EQ(stats.estops, 1u) << "latched: the statuses' overflow is counted, not a second e-stop";
  std::vector<msg::Event> estops;
  for (msg::Event& e : events->take_all()) {
    if (e.kind == msg::EventKind::kEstop) estops.push_back(std::move(e));
  }
  ASSERT_EQ(estops.size(), 1u);
  EXPECT_EQ(estops[0].detail, "safety monitor overflow: 5 joint_state samples never checked (its queue of " +
                                  std::to_string(kSupervisorQueueCapacity) + " was full)");
  EXPECT_EQ(estops[0].joint, -1);
  EXPECT_EQ(estops[0].value, static_cast<double>(kStatesOver));
  EXPECT_EQ(estops[0].limit, static_cast<double>(kSupervisorQueueCapacity));
}

TEST(Nodes, TrackingErrorLimitTripsTheEstopAndThePlantSafeMode) {
  // The supervisor's verdict arrives whenever its thread gets to state 0, while the lockstep
  // loop runs on: 60 s of steps (≥ 0.3 s of wall time in memory) leave it the time.
  auto run = paper("paper_nominal", 60.0);
  run.robot.safety.tracking_error = {0.05};  // q(0) is 0.1 rad off the reference: trips at once
  run.controller.frame.start_blend = 0;      // (the shipped file's reference would start at q(0))
  Stack stack(221, run, true);
  stack.start();
  stack.join();
  bool estop = false, safe = false;
  std::string detail;
  for (const auto& e : stack.events->take_all()) {
    if (e.kind == msg::EventKind::kEstop) {
      estop = true;
      detail = e.detail;
      EXPECT_EQ(e.joint, 0);
      EXPECT_DOUBLE_EQ(e.limit, 0.05);
      EXPECT_GT(e.value, 0.05);
    }
    if (e.kind == msg::EventKind::kSafeModeEnter) safe = true;
  }
  EXPECT_TRUE(estop);
  EXPECT_NE(detail.find("tracking_error limit on joint 1"), std::string::npos) << detail;
  EXPECT_TRUE(safe);
  EXPECT_GE(stack.plant_stats().safe_mode_entries, 1u);
}

TEST(Nodes, DroppedCommandsFaultTripsTheDeadlineSafeModeAndRecovers) {
  auto run = paper("paper_nominal", 0.5);
  run.scenario.faults.push_back({config::FaultEvent::Kind::DropCommands, 0.2, 0.05, 0.0});
  Stack stack(222, run, false);
  stack.start();
  stack.join();
  // 50 periods of dropped commands: one safe-mode entry, left when commands come through again.
  EXPECT_EQ(stack.plant_stats().commands_dropped, 50u);
  EXPECT_EQ(stack.plant_stats().safe_mode_entries, 1u);
  int enter = 0, exit = 0;
  for (const auto& e : stack.events->take_all()) {
    if (e.kind == msg::EventKind::kSafeModeEnter) {
      ++enter;
      EXPECT_NE(e.detail.find("fault injection"), std::string::npos) << e.detail;
      EXPECT_EQ(e.stamp_ns, 200000000u);  // at t = 0.2 s exactly
    }
    if (e.kind == msg::EventKind::kSafeModeExit) ++exit;
  }
  EXPECT_EQ(enter, 1);
  EXPECT_EQ(exit, 1);
}

// A delay fault applies, in its window, the command that answered the state `lag` steps earlier
// (a transport delay), and the on-time command again after it.
// A realtime plant that falls silent now and then (jitter on a loaded host) while the run goes
// on: the controller logs the first silence, summarises later ones at most every 5 s, and counts
// them all in its closing line, instead of one warning per silence.
TEST(Nodes, ARepeatedlySilentPlantIsLoggedOnceThenSummarised) {
  std::ostringstream log_text;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text);
  spdlog::default_logger()->sinks().push_back(sink);  // the node's logger is a clone: it shares them
  const auto run = paper("paper_nominal", 1.0);
  stack::StackSettings stack;
  stack.mode = transport::ClockMode::kRealtime;  // joint_state deadline: 2 periods
  auto controller_p = memory(95), test_p = memory(95);
  ControllerNodeConfig cc{run.robot, run.controller, run.scenario.trajectory, stack, "controller"};
  auto controller = std::make_unique<ControllerNode>(cc, *controller_p);
  auto states = test_p->create_publisher<msg::JointState>(stack::stack_qos(transport::topics::kJointState, stack));
  auto commands = test_p->create_subscriber<msg::JointCommand>(stack::stack_qos(transport::topics::kJointCommand, stack));
  std::atomic<bool> stop{false};
  const auto started = std::chrono::steady_clock::now();
  std::thread node([&] { controller->run(stop); });
  constexpr int kSilences = 20;
  int answered = 0;
  for (std::uint64_t seq = 0; seq <= kSilences; ++seq) {
    msg::JointState s;
    s.seq = seq;
    s.q = {0.1, -0.1};
    s.qd = {0.0, 0.0};
    s.tau = {0.0, 0.0};
    // Re-sent until answered: the controller answers only once its loop runs.
    bool got = false;
    for (int tries = 0; tries < 200 && !got; ++tries) {
      ASSERT_TRUE(states->publish(s));
      got = commands->wait_for_data(10ms) && commands->take_latest().has_value();
    }
    answered += got ? 1 : 0;
    std::this_thread::sleep_for(40ms);  // silent for 20 deadlines, past the node's 20 ms poll
  }
  stop = true;
  node.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink), sinks.end());
  const std::string text = log_text.str();
  std::size_t warnings = 0;
  for (std::size_t at = text.find("joint_state deadline missed"); at != std::string::npos;
       at = text.find("joint_state deadline missed", at + 1)) {
    ++warnings;
  }
  EXPECT_EQ(answered, kSilences + 1);
  EXPECT_GE(warnings, 1u) << text;
  EXPECT_LE(warnings, 1u + static_cast<std::size_t>(elapsed / 5.0)) << text;
  const auto closing = text.find(" plant silences (");
  ASSERT_NE(closing, std::string::npos) << text;
  const auto number_at = text.rfind(", ", closing) + 2;
  EXPECT_GE(std::stoi(text.substr(number_at, closing - number_at)), kSilences / 2) << text;
}

TEST(Nodes, DelayCommandsFaultAppliesTheCommandOfLagStepsBefore) {
  auto run = paper("paper_nominal", 0.4);
  run.scenario.faults.push_back({config::FaultEvent::Kind::DelayCommands, 0.2, 0.05, 0.01});
  Stack stack(223, run, false);
  auto p = memory(223);
  std::mutex m;
  std::map<std::uint64_t, std::vector<double>> command_for_state, applied_after;
  transport::SubscriberCallbacks<msg::JointCommand> commands;
  commands.on_data = [&](const msg::JointCommand& c) {
    std::lock_guard<std::mutex> lock(m);
    command_for_state[c.state_seq] = c.tau;
  };
  transport::SubscriberCallbacks<msg::JointState> states;
  states.on_data = [&](const msg::JointState& s) {
    std::lock_guard<std::mutex> lock(m);
    if (s.seq > 0) applied_after[s.seq - 1] = s.tau;  // the torque of the period that ended at s
  };
  transport::QosProfile all = stack::stack_qos(transport::topics::kJointCommand, stack::StackSettings{});
  all.history = transport::QosProfile::History::kKeepAll;
  all.deadline_s.reset();
  auto command_sub = p->create_subscriber<msg::JointCommand>(all, commands);
  auto state_sub = p->create_subscriber<msg::JointState>(all, states);
  stack.start();
  stack.join();
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(applied_after.size(), 400u);
  for (std::uint64_t k = 12; k < 400; ++k) {
    const bool delayed = k >= 200 && k < 250;
    const std::uint64_t source = delayed ? k - 10 : k;
    ASSERT_TRUE(command_for_state.count(source)) << source;
    EXPECT_EQ(applied_after[k], command_for_state[source]) << "period " << k << (delayed ? " (delayed)" : "");
  }
}

TEST(Roster, ReaderCountsDeriveFromTheRoles) {
  const stack::Roster roster = stack::Roster::parse("recorder, supervisor,plant,controller");
  EXPECT_EQ(roster.readers_of(transport::topics::kJointState), 3);  // controller, supervisor, recorder
  EXPECT_EQ(roster.readers_of(transport::topics::kPlantTruth), 1);
  EXPECT_EQ(roster.readers_of(transport::topics::kJointCommand), 2);      // plant, recorder
  EXPECT_EQ(roster.readers_of(transport::topics::kControllerStatus), 2);  // supervisor, recorder
  EXPECT_EQ(roster.readers_of(transport::topics::kEvent), 3);             // not the supervisor itself
  EXPECT_EQ(roster.reader_roles(transport::topics::kJointState), "controller, supervisor, recorder");
  EXPECT_EQ(roster.to_string(), "plant,controller,supervisor,recorder");
  EXPECT_EQ(stack::Roster::parse(roster.to_string()).to_string(), roster.to_string());

  // Without a recorder nobody reads plant_truth; two recorders are two readers.
  const stack::Roster lean = stack::Roster::parse("plant,controller,supervisor");
  EXPECT_EQ(lean.readers_of(transport::topics::kPlantTruth), 0);
  EXPECT_EQ(lean.reader_roles(transport::topics::kPlantTruth), "none");
  EXPECT_EQ(stack::Roster::parse("record,recorder,plant").readers_of(transport::topics::kJointState), 2);
  EXPECT_TRUE(stack::Roster::parse("").empty());
}

TEST(Roster, AnUnknownRoleIsRefusedByName) {
  try {
    (void)stack::Roster::parse("plant,robot");
    FAIL() << "parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'robot' is no role"), std::string::npos) << e.what();
  }
}

TEST(ChannelMetadata, OfferedQosRoundTripsAndABadNumberIsRefusedByKey) {
  transport::QosProfile offered;
  offered.reliability = transport::QosProfile::Reliability::kReliable;
  offered.depth = 16384;
  offered.deadline_s = 0.002;
  recorder::KeyValueMap m = recorder::channel_metadata(offered, "adaptarm::msg::JointState");
  const std::optional<transport::QosProfile> read = recorder::offered_qos_of(m);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->depth, 16384);
  ASSERT_TRUE(read->deadline_s.has_value());
  EXPECT_DOUBLE_EQ(*read->deadline_s, 0.002);

  auto refusal = [&](const char* key, const std::string& value) {
    recorder::KeyValueMap bad = m;
    bad[key] = value;
    try {
      (void)recorder::offered_qos_of(bad);
      return std::string("accepted");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
  };
  // Only a number from its first to its last character, in range.
  for (const std::string v : {"12x", "", "0", "-3", "99999999999"}) {
    EXPECT_EQ(refusal(recorder::kQosDepthKey, v), "channel metadata 'qos.depth' = '" + v + "': expected an integer >= 1");
  }
  for (const std::string v : {"0.5s", "0", "nan", "inf", "-1"}) {
    EXPECT_EQ(refusal(recorder::kQosDeadlineKey, v), "channel metadata 'qos.deadline_s' = '" + v + "': expected seconds > 0");
  }
}

}  // namespace
}  // namespace adaptarm::nodes
