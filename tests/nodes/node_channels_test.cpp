// What the plant, controller and supervisor nodes share: NodeChannels, their events and parameter
// channel, over the in-memory transport (delivery is synchronous on the writing thread, and an
// event is written once EventPublisher::flush returned, so every check here is lockstep); and
// StartWait, their bounded start-up wait, on time points the test gives.
#include <gtest/gtest.h>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <optional>
#include <sstream>

#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<transport::Participant> memory(int domain) {
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kInMemory;
  t.domain_id = domain;
  return transport::make_participant(t);
}

// A logger whose lines the test reads.
struct CapturedLog {
  std::ostringstream lines;
  spdlog::logger log{"node", std::make_shared<spdlog::sinks::ostream_sink_mt>(lines)};
  std::size_t count(const std::string& text) const {
    const std::string all = lines.str();
    std::size_t n = 0;
    for (std::size_t at = all.find(text); at != std::string::npos; at = all.find(text, at + 1)) ++n;
    return n;
  }
};

// The other processes' run_end and e-stops reach the node's flags, its own events do not, and
// every other event is handed on in arrival order (the plant reads run_start from it).
TEST(NodeChannels, KeepsTheRunEndAndTheEstopLatchOfTheOtherProcessesEventsAndSkipsItsOwn) {
  auto node_p = memory(61), other_p = memory(61);
  const stack::StackSettings stack;
  NodeChannels channels(*node_p, "plant", stack, NodeChannels::EventInput::kRead);
  EventPublisher supervisor(*other_p, "supervisor", stack);
  CapturedLog captured;
  std::vector<msg::EventKind> handed_on;
  auto take = [&] { channels.take_events(captured.log, [&](const msg::Event& e) { handed_on.push_back(e.kind); }); };

  channels.events().publish(msg::EventKind::kEstop, channels.stamp(1), "the node's own e-stop");
  channels.events().publish(msg::EventKind::kRunEnd, channels.stamp(1), "the node's own run_end");
  ASSERT_TRUE(channels.events().flush(10s));
  take();
  EXPECT_FALSE(channels.estop());
  EXPECT_FALSE(channels.run_ended());
  EXPECT_TRUE(handed_on.empty());

  supervisor.publish(msg::EventKind::kRunStart, 0, "paper");
  supervisor.publish(msg::EventKind::kEstop, 0, "velocity limit");
  supervisor.publish(msg::EventKind::kEstop, 0, "velocity limit");  // latched: logged once
  ASSERT_TRUE(supervisor.flush(10s));
  take();
  EXPECT_TRUE(channels.estop());
  EXPECT_FALSE(channels.run_ended());
  EXPECT_EQ(captured.count("e-stop from supervisor: velocity limit"), 1u) << captured.lines.str();

  supervisor.publish(msg::EventKind::kEstopClear, 0, "operator");
  supervisor.publish(msg::EventKind::kRunEnd, 0, "paper");
  ASSERT_TRUE(supervisor.flush(10s));
  take();
  EXPECT_FALSE(channels.estop());
  EXPECT_TRUE(channels.run_ended());
  EXPECT_EQ(captured.count("e-stop cleared by supervisor"), 1u) << captured.lines.str();
  EXPECT_EQ(handed_on, (std::vector<msg::EventKind>{msg::EventKind::kRunStart, msg::EventKind::kEstop, msg::EventKind::kEstop,
                                                    msg::EventKind::kEstopClear, msg::EventKind::kRunEnd}));
}

// The supervisor starts once its expected event readers matched: with EventInput::kNone its
// own channels add none, so each one counted is another process.
TEST(NodeChannels, WithoutEventInputTheNodesOwnChannelsAreNotAnEventReader) {
  auto node_p = memory(62), other_p = memory(62);
  const stack::StackSettings stack;
  NodeChannels supervisor(*node_p, "supervisor", stack, NodeChannels::EventInput::kNone);
  EXPECT_EQ(supervisor.events().matched_count(), 0);
  EXPECT_FALSE(supervisor.wait_for_events(0ms));
  NodeChannels plant(*other_p, "plant", stack, NodeChannels::EventInput::kRead);
  EXPECT_EQ(supervisor.events().matched_count(), 1);   // the plant's reader
  EXPECT_EQ(plant.events().matched_count(), 1);        // its own reader only
}

TEST(NodeChannels, StampsEventsWithTheStepsStackTimeInLockstep) {
  auto node_p = memory(63);
  stack::StackSettings stack;
  stack.control_period = 2e-3;
  NodeChannels channels(*node_p, "controller", stack, NodeChannels::EventInput::kRead);
  EXPECT_EQ(channels.stamp(0), 0u);
  EXPECT_EQ(channels.stamp(1500), stack::step_stamp_ns(1500, 2e-3));
  EXPECT_EQ(channels.stamp(1500), 3'000'000'000u);
}

// The plant's and the supervisor's parameters: a request for this node is applied at once and
// answered once (a client re-sends until answered) with the node's full set as of the step; a
// refusal changes nothing and names the value; another node's request is not this one's.
TEST(NodeChannels, AppliesEachRequestForTheNodeOnceAndAnswersWithItsFullSetAtTheStep) {
  auto node_p = memory(64), client_p = memory(64);
  const stack::StackSettings stack;
  NodeChannels channels(*node_p, "plant", stack, NodeChannels::EventInput::kRead);
  transport::QosProfile every_answer = stack::stack_qos(transport::topics::kParamEvent, stack);
  every_answer.history = transport::QosProfile::History::kKeepAll;
  auto answers = client_p->create_subscriber<msg::ParamEvent>(every_answer);
  auto requests = client_p->create_publisher<msg::ParamRequest>(stack::stack_qos(transport::topics::kParamRequest, stack));
  double damping = 5;
  common::ParameterRegistry registry("plant", 2);
  registry.add_number("damping", common::Constraint::Positive, "N·m·s/rad", damping);
  CapturedLog captured;

  ASSERT_TRUE(requests->publish({7, "plant", "damping", {8}}));
  ASSERT_TRUE(requests->publish({7, "plant", "damping", {8}}));  // the client's re-send
  ASSERT_TRUE(requests->publish({8, "controller", "damping", {9}}));
  ASSERT_TRUE(requests->publish({9, "plant", "damping", {-1}}));
  channels.params().apply_requests(registry, 42, captured.log);

  EXPECT_EQ(damping, 8);
  const std::vector<msg::ParamEvent> got = answers->take_all();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].request_id, 7u);
  EXPECT_EQ(got[0].target, "plant");
  EXPECT_TRUE(got[0].accepted);
  EXPECT_EQ(got[0].applied_at_seq, 42u);
  ASSERT_EQ(got[0].parameters.size(), 1u);
  EXPECT_EQ(got[0].parameters[0].name, "damping");
  EXPECT_EQ(got[0].parameters[0].values, std::vector<double>{8});
  EXPECT_EQ(got[0].parameters[0].units, "N·m·s/rad");
  EXPECT_EQ(got[1].request_id, 9u);
  EXPECT_FALSE(got[1].accepted);
  EXPECT_NE(got[1].reason.find("damping = [-1]"), std::string::npos) << got[1].reason;
  EXPECT_EQ(got[1].parameters[0].values, std::vector<double>{8});
  EXPECT_EQ(captured.count("parameter damping = [8] applied at step 42"), 1u) << captured.lines.str();
  EXPECT_EQ(captured.count("parameter request 9 refused: damping = [-1]"), 1u) << captured.lines.str();
}

// The start-up wait's bounds, on the test's clock: who is missing every 5 s, a new participant
// after rediscover_after_s while peers are missing (not while only run_start is), and the start
// timeout, less what earlier attempts spent, as an error naming the whole timeout.
TEST(StartWait, ReportsWhoIsMissingThenRecreatesTheParticipantThenGivesUpAtTheStartTimeout) {
  stack::StackSettings stack;
  stack.start_timeout_s = 20;
  stack.start_spent_s = 5;  // an earlier attempt's
  stack.rediscover_after_s = 10;
  CapturedLog captured;
  const StartWait::Clock::time_point t0{};
  StartWait wait(stack, captured.log, t0);
  int asked = 0;
  auto missing = [&] {
    ++asked;
    return std::string("joint_state 0 of 1 readers");
  };
  EXPECT_EQ(wait.check(missing, true, t0 + 4s), std::nullopt);
  EXPECT_EQ(asked, 0);  // nothing to say yet: not built
  EXPECT_EQ(wait.check(missing, true, t0 + 6s), std::nullopt);
  EXPECT_EQ(wait.check(missing, true, t0 + 7s), std::nullopt);
  EXPECT_EQ(captured.count("waiting: joint_state 0 of 1 readers"), 1u) << captured.lines.str();
  EXPECT_EQ(wait.check(missing, false, t0 + 11s), std::nullopt);  // only run_start missing
  EXPECT_EQ(wait.check(missing, true, t0 + 11s), stack::kRecreateParticipant);
  EXPECT_EQ(captured.count("secure discovery incomplete after 10 s: joint_state 0 of 1 readers"), 1u)
      << captured.lines.str();
  EXPECT_EQ(wait.check(missing, false, t0 + 14s), std::nullopt);
  EXPECT_EQ(wait.check(missing, false, t0 + 16s), stack::kStartTimeoutExitCode);
  EXPECT_EQ(captured.count("the stack did not assemble within 20 s (--start-timeout): joint_state 0 of 1 readers"), 1u)
      << captured.lines.str();

  stack.start_timeout_s = 0;  // wait forever
  stack.rediscover_after_s = 0;
  StartWait forever(stack, captured.log, t0);
  EXPECT_EQ(forever.check(missing, true, t0 + 24h), std::nullopt);
}

}  // namespace
}  // namespace adaptarm::nodes
