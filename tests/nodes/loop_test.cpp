// The per-step path of the plant, controller and supervisor nodes (SPEC §11): it runs on the node's own loop
// thread — the thread that called run(), which --rt-priority and --loop-cpu apply to — and,
// after start-up, allocates nothing there: take, decode, law (or the arm's step), encode, write.
// The test thread plays the other node over the in-memory transport, whose delivery is
// synchronous: a node that stepped inside a middleware callback would step on the test's thread.
// Allocations are every malloc (allocation_counter.hpp) on the node's thread; the in-memory
// backend allocates nothing per sample either, so a count > 0 is the node's own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/nodes/arm_node.hpp"
#include "adaptarm/nodes/controller_node.hpp"
#include "adaptarm/nodes/sim_arm.hpp"
#include "adaptarm/nodes/supervisor_node.hpp"
#include "adaptarm/transport/queued_subscriber.hpp"
#include "allocation_counter.hpp"

namespace adaptarm::nodes {
namespace {

using namespace std::chrono_literals;
using testing::count_allocations_on_this_thread;
using testing::counted_allocations;
const std::string kDir = ADAPTARM_CONFIG_DIR;

// Start-up: the first samples grow the buffers; and every transient-local writer (lockstep's
// per-step topics, keep-last stack::kLockstepHistoryDepth) stores each sample in a buffer of its own
// until its history is full, then reuses the oldest — the in-memory backend as the DDS vendors do.
constexpr std::uint64_t kWarmUp = stack::kLockstepHistoryDepth + 200;
constexpr std::uint64_t kMeasured = 2000;

std::unique_ptr<transport::Participant> memory(int domain) {
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = domain;
  t.topic_prefix = "loop_test_" + std::to_string(::getpid()) + "/";
  return transport::make_participant(t);
}

config::RunConfig paper() {
  return config::make_run_config(kDir + "/robots/two_link_paper.yaml", kDir + "/controllers/rbf_smc.yaml",
                                 kDir + "/scenarios/paper_disturbance.yaml");
}

/// The paper run's controller on `stack`.
ControllerNodeConfig paper_controller_config(const stack::StackSettings& stack) {
  const config::RunConfig run = paper();
  return {run.robot, run.controller, run.scenario.trajectory, stack, "controller"};
}
/// The paper run's plant: its simulated arm from the scenario's start, on `stack`, running
/// longer than any test here (the test ends it by stopping the loop).
ArmNodeConfig paper_plant_config(const stack::StackSettings& stack) {
  ArmNodeConfig config;
  config.stack = stack;
  config.duration = 1000;
  return config;
}
std::unique_ptr<SimArm> paper_arm(const stack::StackSettings& stack) {
  const config::RunConfig run = paper();
  SimArmConfig arm;
  arm.robot = run.robot;
  arm.initial_q = run.scenario.initial_q;
  arm.initial_qd = run.scenario.initial_qd;
  arm.control_period = stack.control_period;
  return std::make_unique<SimArm>(arm);
}

/// Runs a node's run() on a thread of its own (its loop thread), counting that thread's allocations.
class LoopThread {
 public:
  template <class Node>
  explicit LoopThread(Node& node) {
    thread_ = std::thread([this, &node] {
      id_.store(std::this_thread::get_id());
      count_allocations_on_this_thread();
      rc_ = node.run(stop_);
    });
  }
  ~LoopThread() { join(); }
  int join() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return rc_;
  }
  std::thread::id id() const { return id_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::thread::id> id_{};
  int rc_ = -100;
  std::thread thread_;
};

/// Which threads delivered a topic's samples (the in-memory backend delivers on the writer's).
class WriterThreads {
 public:
  WriterThreads(transport::Participant& p, std::string_view topic, const char* type, const transport::QosProfile& qos) {
    transport::RawCallbacks callbacks;
    callbacks.on_sample = [this](const transport::RawSample&) {
      const std::thread::id self = std::this_thread::get_id();
      std::thread::id none{};
      if (!first_.compare_exchange_strong(none, self) && none != self) mixed_ = true;
    };
    raw_ = p.create_raw_subscriber(std::string(topic), type, qos, std::move(callbacks));
  }
  std::thread::id first() const { return first_.load(); }
  bool mixed() const { return mixed_.load(); }

 private:
  std::atomic<std::thread::id> first_{};
  std::atomic<bool> mixed_{false};
  std::unique_ptr<transport::RawSubscriber> raw_;
};

/// Takes `queue`'s samples (each popped) until `wanted` says one is the awaited one; false after
/// 10 s without it (the test fails instead of hanging).
template <class M, class Wanted>
bool take_until(transport::QueuedSubscriber<M>& queue, Wanted wanted) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until) {
    queue.wait_for_data(100ms);
    while (transport::Queued<M>* queued = queue.front()) {
      const bool found = wanted(queued->sample);
      queue.pop();
      if (found) return true;
    }
  }
  return false;
}

/// The test thread as the plant: sends state k, waits for the command answering it.
class FakePlant {
 public:
  FakePlant(transport::Participant& p, const stack::StackSettings& stack)
      : states_(p.create_publisher<msg::JointState>(stack::stack_qos(transport::topics::kJointState, stack))),
        commands_(transport::make_queued_subscriber<msg::JointCommand>(
            p, stack::stack_qos(transport::topics::kJointCommand, stack), 16)),
        status_(transport::make_queued_subscriber<msg::ControllerStatus>(
            p, stack::stack_qos(transport::topics::kControllerStatus, stack), 16)) {
    state_.q.resize(2);
    state_.qd.resize(2);
    state_.tau.resize(2);
  }
  /// False when no answer came within a bound (the test fails instead of hanging). The state is
  /// sent once; `lose_first_answer`: the first command answering it is discarded, as if lost.
  bool step(std::uint64_t seq, bool lose_first_answer = false) {
    state_.seq = seq;
    state_.stamp_ns = seq * 1'000'000;
    const double t = static_cast<double>(seq) * 1e-3;
    state_.q = {0.5 * std::sin(t), 0.5 * std::cos(t)};
    state_.qd = {0.5 * std::cos(t), -0.5 * std::sin(t)};
    if (!states_->publish(state_)) return false;
    const bool answered = take_until(*commands_, [&](const msg::JointCommand& c) {
      return c.state_seq == seq && !std::exchange(lose_first_answer, false);
    });
    while (status_->front()) status_->pop();
    return answered;
  }

 private:
  std::unique_ptr<transport::Publisher<msg::JointState>> states_;
  std::unique_ptr<transport::QueuedSubscriber<msg::JointCommand>> commands_;
  std::unique_ptr<transport::QueuedSubscriber<msg::ControllerStatus>> status_;
  msg::JointState state_;
};

/// The test thread as the controller: waits for state k, answers it.
class FakeController {
 public:
  FakeController(transport::Participant& p, const stack::StackSettings& stack)
      : commands_(p.create_publisher<msg::JointCommand>(stack::stack_qos(transport::topics::kJointCommand, stack))),
        states_(transport::make_queued_subscriber<msg::JointState>(p, stack::stack_qos(transport::topics::kJointState, stack), 16)),
        truth_(transport::make_queued_subscriber<msg::PlantTruth>(p, stack::stack_qos(transport::topics::kPlantTruth, stack), 16)) {
    command_.tau = {0.1, -0.1};
  }
  /// `lose_first_copy`: the first copy of state `seq` is discarded, as if lost on the way.
  bool answer(std::uint64_t seq, bool lose_first_copy = false) {
    const bool received = take_until(*states_, [&](const msg::JointState& state) {
      return state.seq == seq && !std::exchange(lose_first_copy, false);
    });
    if (!received) return false;
    while (truth_->front()) truth_->pop();
    command_.seq = seq + 1;
    command_.state_seq = seq;
    command_.stamp_ns = seq * 1'000'000;
    return static_cast<bool>(commands_->publish(command_));
  }

 private:
  std::unique_ptr<transport::Publisher<msg::JointCommand>> commands_;
  std::unique_ptr<transport::QueuedSubscriber<msg::JointState>> states_;
  std::unique_ptr<transport::QueuedSubscriber<msg::PlantTruth>> truth_;
  msg::JointCommand command_;
};

/// The node's loop-thread allocations over kMeasured steps after kWarmUp; `step(k)` plays the
/// other node's side of step k and says whether it was answered (nullopt, and a failure, if not).
template <class Step>
std::optional<std::uint64_t> steady_state_allocations(Step step) {
  std::uint64_t before = 0;
  for (std::uint64_t k = 0; k < kWarmUp + kMeasured; ++k) {
    if (k == kWarmUp) before = counted_allocations();
    if (!step(k)) {
      ADD_FAILURE() << "step " << k << " was not answered";
      return std::nullopt;
    }
  }
  return counted_allocations() - before;
}
void expect_no_allocations_per_step(std::uint64_t allocations) {
  const double per_step = static_cast<double>(allocations) / kMeasured;
  ::testing::Test::RecordProperty("allocations_per_step", std::to_string(per_step));
  EXPECT_EQ(allocations, 0u) << per_step << " allocations per step";
}

TEST(NodeLoop, TheCounterSeesAnAllocationOnACountingThread) {
  std::uint64_t counted = 0;
  std::thread([&] {
    count_allocations_on_this_thread();
    const std::uint64_t before = counted_allocations();
    {
      std::vector<double> v(100);
      asm volatile("" : : "g"(v.data()) : "memory");  // used: the allocation cannot be elided
    }
    counted = counted_allocations() - before;
  }).join();
  EXPECT_EQ(counted, 1u);  // a count of 0 below means none, not blindness
}

// The codec of the per-step path: encode into a reused buffer, decode into a sample whose buffers
// have their bounds (what the nodes' queues hold). Counted on the test's own thread.
template <class M>
std::uint64_t codec_allocations(const M& sample) {
  std::vector<std::uint8_t> bytes;
  M decoded;
  transport::reserve_to_bounds(decoded);
  EXPECT_TRUE(transport::cdr_encode(sample, bytes));  // start-up: the buffer grows once
  std::uint64_t allocations = 0;
  std::thread([&] {
    count_allocations_on_this_thread();
    const std::uint64_t before = counted_allocations();
    for (int i = 0; i < 1000; ++i) {
      if (!transport::cdr_encode(sample, bytes) || !transport::cdr_decode(bytes, decoded)) break;
    }
    allocations = counted_allocations() - before;
  }).join();
  EXPECT_EQ(decoded, sample);
  return allocations;
}

TEST(NodeLoop, TheCodecAllocatesNothingPerSample) {
  msg::JointState state;
  state.seq = 7;
  state.q = {0.1, 0.2};
  state.qd = {0.3, 0.4};
  state.tau = {0.5, 0.6};
  EXPECT_EQ(codec_allocations(state), 0u);
  msg::JointCommand command;
  command.seq = 8;
  command.state_seq = 7;
  command.tau = {1.0, -1.0};
  EXPECT_EQ(codec_allocations(command), 0u);
}

TEST(NodeLoop, TheControllersLawRunsOnItsLoopThreadAndAllocatesNothingPerStep) {
  auto node_p = memory(41), test_p = memory(41);
  stack::StackSettings stack;
  ControllerNode node(paper_controller_config(stack), *node_p);
  FakePlant plant(*test_p, stack);
  WriterThreads command_writers(*test_p, transport::topics::kJointCommand, "adaptarm::msg::JointCommand",
                                stack::stack_qos(transport::topics::kJointCommand, stack));
  LoopThread loop(node);
  const std::optional<std::uint64_t> allocations = steady_state_allocations([&](std::uint64_t k) { return plant.step(k); });
  ASSERT_TRUE(allocations);
  // Every command was written by the thread that called run(), never by the test's (middleware) thread.
  EXPECT_EQ(command_writers.first(), loop.id());
  EXPECT_NE(command_writers.first(), std::this_thread::get_id());
  EXPECT_FALSE(command_writers.mixed());
  EXPECT_EQ(loop.join(), 0);
  EXPECT_EQ(node.stats().commands, kWarmUp + kMeasured);
  expect_no_allocations_per_step(*allocations);
}

TEST(NodeLoop, ThePlantStepsOnItsLoopThreadAndAllocatesNothingPerStep) {
  auto node_p = memory(42), test_p = memory(42);
  stack::StackSettings stack;
  ArmNodeConfig config = paper_plant_config(stack);
  config.wait_for_truth_readers = 1;  // the recorder's plant_truth path too
  ArmNode node(config, paper_arm(stack), *node_p);
  FakeController controller(*test_p, stack);
  WriterThreads state_writers(*test_p, transport::topics::kJointState, "adaptarm::msg::JointState",
                              stack::stack_qos(transport::topics::kJointState, stack));
  LoopThread loop(node);
  const std::optional<std::uint64_t> allocations =
      steady_state_allocations([&](std::uint64_t k) { return controller.answer(k); });
  ASSERT_TRUE(allocations);
  EXPECT_EQ(state_writers.first(), loop.id());
  EXPECT_FALSE(state_writers.mixed());
  loop.join();
  EXPECT_EQ(node.stats().commands_applied, node.stats().steps);
  expect_no_allocations_per_step(*allocations);
}

/// The test thread as the plant and controller of a supervised run: sends state k and the
/// controller's status for it, waits until the supervisor has checked it.
class FakeSupervised {
 public:
  FakeSupervised(transport::Participant& p, const stack::StackSettings& stack, const SupervisorNode& supervisor)
      : supervisor_(supervisor),
        events_(p.create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack))),
        states_(p.create_publisher<msg::JointState>(stack::stack_qos(transport::topics::kJointState, stack))),
        statuses_(p.create_publisher<msg::ControllerStatus>(stack::stack_qos(transport::topics::kControllerStatus, stack))) {
    state_.tau = {0.1, -0.1};
    status_.error = {0.01, -0.01};
  }
  /// False when the supervisor did not check state `seq` within a bound (the test fails instead of hanging).
  bool step(std::uint64_t seq) {
    const double t = static_cast<double>(seq) * 1e-3;
    state_.seq = seq;
    state_.stamp_ns = seq * 1'000'000;
    state_.q = {0.5 * std::sin(t), 0.5 * std::cos(t)};
    state_.qd = {0.5 * std::cos(t), -0.5 * std::sin(t)};
    status_.state_seq = seq;
    status_.seq = seq + 1;
    // The status first: states_checked() counts a state once its batch, statuses included, is done.
    if (!statuses_->publish(status_) || !states_->publish(state_)) return false;
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (supervisor_.states_checked() <= seq) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::yield();
    }
    return true;
  }

 private:
  const SupervisorNode& supervisor_;
  std::unique_ptr<transport::Subscriber<msg::Event>> events_;  // the event reader the supervisor waits for
  std::unique_ptr<transport::Publisher<msg::JointState>> states_;
  std::unique_ptr<transport::Publisher<msg::ControllerStatus>> statuses_;
  msg::JointState state_;
  msg::ControllerStatus status_;
};

TEST(NodeLoop, TheSupervisorChecksEveryStateAndAllocatesNothingPerState) {
  auto node_p = memory(43), test_p = memory(43);
  stack::StackSettings stack;
  SupervisorNodeConfig config;
  config.scenario = paper().scenario;
  config.scenario.duration = 1000;  // longer than the test: it ends the run by stopping the loop
  config.limits = supervisor::SafetyLimits::unbounded(2);
  config.limits.velocity.setConstant(10);  // finite limits: every check runs, none trips
  config.limits.torque.setConstant(10);
  config.limits.tracking_error.setConstant(1);
  config.stack = stack;
  config.expect_event_readers = 1;
  SupervisorNode node(config, *node_p);
  FakeSupervised supervised(*test_p, stack, node);
  LoopThread loop(node);
  const std::optional<std::uint64_t> allocations = steady_state_allocations([&](std::uint64_t k) { return supervised.step(k); });
  ASSERT_TRUE(allocations);
  EXPECT_EQ(loop.join(), 0);
  EXPECT_EQ(node.stats().states, kWarmUp + kMeasured);
  EXPECT_EQ(node.stats().estops, 0u);
  EXPECT_EQ(node.stats().states_unchecked + node.stats().tracking_unchecked, 0u);
  expect_no_allocations_per_step(*allocations);
}

/// Steps 0 … steps − 1, the sample of every 20th (k % 20 == 7) lost once on its way; `step(k, lose)`
/// says whether step k completed all the same. How many were lost (nullopt, and a failure, if a step did not complete).
template <class Step>
std::optional<std::uint64_t> steps_with_losses(std::uint64_t steps, Step step) {
  std::uint64_t lost = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const bool lose = k % 20 == 7;
    lost += lose ? 1 : 0;
    if (!step(k, lose)) {
      ADD_FAILURE() << "step " << k << (lose ? " (its sample lost once)" : "") << " did not complete";
      return std::nullopt;
    }
  }
  return lost;
}

// Lockstep never brakes for a lost sample (SPEC §11): each side repairs the other's loss. A state
// lost on its way to the controller: the plant re-sends it (ResendTimer) and the run goes on
// without a deadline miss.
TEST(NodeLoop, AStateLostOnTheWayIsResentByThePlantWithoutADeadlineMiss) {
  auto node_p = memory(43), test_p = memory(43);
  stack::StackSettings stack;
  ArmNode node(paper_plant_config(stack), paper_arm(stack), *node_p);
  FakeController controller(*test_p, stack);
  LoopThread loop(node);
  const std::optional<std::uint64_t> lost =
      steps_with_losses(200, [&](std::uint64_t k, bool lose) { return controller.answer(k, lose); });
  ASSERT_TRUE(lost);
  loop.join();
  EXPECT_EQ(node.stats().deadline_misses, 0u);
  EXPECT_EQ(node.stats().safe_mode_entries, 0u);
  EXPECT_GE(node.stats().states_resent, *lost);
}

// A command lost on its way to a plant that does not re-send (or whose re-sends are lost too):
// the controller sends its answer again when no new state follows it.
TEST(NodeLoop, ACommandLostOnTheWayIsResentByTheControllerWhenThePlantStaysQuiet) {
  auto node_p = memory(44), test_p = memory(44);
  stack::StackSettings stack;
  ControllerNode node(paper_controller_config(stack), *node_p);
  FakePlant plant(*test_p, stack);
  LoopThread loop(node);
  const std::optional<std::uint64_t> lost =
      steps_with_losses(100, [&](std::uint64_t k, bool lose) { return plant.step(k, lose); });
  ASSERT_TRUE(lost);
  EXPECT_EQ(loop.join(), 0);
  EXPECT_EQ(node.stats().commands, 100u);  // one law step per state: the repeat is the cached answer
  EXPECT_GE(node.stats().resent_on_silence, *lost);
}

// A node's events are written by the EventPublisher's own thread, never by the loop thread
// that publishes them (a reliable keep-all writer blocks while a reader stops acknowledging), in
// the order published, each with its sequence number; flush() returns once they are written.
TEST(NodeLoop, EventsAreWrittenByTheirOwnThreadInOrder) {
  auto node_p = memory(45), test_p = memory(45);
  const stack::StackSettings stack;
  std::mutex mutex;
  std::vector<std::uint64_t> seqs;
  std::vector<std::thread::id> writers;
  transport::SubscriberCallbacks<msg::Event> callbacks;
  callbacks.on_data = [&](const msg::Event& e) {  // the in-memory transport delivers on the writing thread
    std::lock_guard<std::mutex> lock(mutex);
    seqs.push_back(e.seq);
    writers.push_back(std::this_thread::get_id());
  };
  auto sub = test_p->create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack), std::move(callbacks));
  {
    EventPublisher events(*node_p, "plant", stack);
    ASSERT_TRUE(events.wait_for_matched(1, 5s));
    for (int i = 0; i < 20; ++i) events.publish(msg::EventKind::kInfo, static_cast<std::uint64_t>(i), "event");
    EXPECT_TRUE(events.flush(10s));
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(seqs.size(), 20u);  // flushed: all written before flush() returned
    EXPECT_EQ(events.dropped_count(), 0u);
  }
  for (std::size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i + 1);
  for (const std::thread::id& writer : writers) EXPECT_NE(writer, std::this_thread::get_id());
}

}  // namespace
}  // namespace adaptarm::nodes
