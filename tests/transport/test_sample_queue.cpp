// The loop threads' queue (sample_queue.hpp) and the reader built on it: order, refusal when
// full, buffers reused, a wait that returns on a commit and on its timeout, a producer thread
// racing a consumer thread loses and reorders nothing (sleeping or polling), when polling
// stops and resumes, and what a full reader's refusal handler hears.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "adaptarm/transport/queued_subscriber.hpp"
#include "adaptarm/transport/sample_queue.hpp"

namespace adaptarm::transport {
namespace {

using namespace std::chrono_literals;

TEST(SampleQueue, KeepsArrivalOrderAndRefusesWhenFull) {
  SampleQueue<int> queue(3);
  EXPECT_EQ(queue.capacity(), 3u);
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.front(), nullptr);
  EXPECT_TRUE(queue.push(1));
  EXPECT_TRUE(queue.push(2));
  EXPECT_TRUE(queue.push(3));
  EXPECT_FALSE(queue.push(4));  // full: the samples not read yet come first
  EXPECT_EQ(queue.refused_count(), 1u);
  for (int expected : {1, 2, 3}) {
    ASSERT_NE(queue.front(), nullptr);
    EXPECT_EQ(*queue.front(), expected);
    queue.pop();
  }
  EXPECT_TRUE(queue.empty());
  EXPECT_TRUE(queue.push(5));  // the ring wraps
  EXPECT_EQ(*queue.front(), 5);
}

TEST(SampleQueue, ZeroCapacityIsRefusedNamingIt) {
  try {
    SampleQueue<int> queue(0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("capacity must be at least 1, got 0"), std::string::npos) << e.what();
  }
}

TEST(SampleQueue, SlotsKeepTheirBuffersAcrossSamples) {
  SampleQueue<msg::JointState> queue(2, [](msg::JointState& s) { reserve_to_bounds(s); });
  msg::JointState s;
  s.q = {1, 2};
  for (int round = 0; round < 5; ++round) {
    msg::JointState* slot = queue.producer_slot();
    ASSERT_NE(slot, nullptr);
    EXPECT_GE(slot->q.capacity(), msg::kMaxJoints);  // reserved up front: decoding never grows it
    const double* buffer = slot->q.data();
    slot->q = s.q;
    EXPECT_EQ(slot->q.data(), buffer);
    queue.commit();
    queue.pop();
  }
}

TEST(SampleQueue, WaitReturnsOnACommitAndOnItsTimeout) {
  SampleQueue<int> queue(4);
  const auto before = std::chrono::steady_clock::now();
  EXPECT_FALSE(queue.wait_for(20ms));
  EXPECT_GE(std::chrono::steady_clock::now() - before, 20ms);
  std::thread producer([&] {
    std::this_thread::sleep_for(10ms);
    queue.push(7);
  });
  EXPECT_TRUE(queue.wait_for(60s));  // returns on the commit, not the bound
  producer.join();
  EXPECT_EQ(*queue.front(), 7);
  // wake() ends a wait without a sample.
  queue.pop();
  std::thread waker([&] {
    std::this_thread::sleep_for(10ms);
    queue.wake();
  });
  EXPECT_FALSE(queue.wait_for(60s));
  waker.join();
}

// A producer thread pushes 0, 1, …, count − 1 (a full queue: it tries again, it may not drop);
// this thread takes what comes until it has `count` or the queue stays empty for 10 s.
struct Passed {
  std::uint64_t taken = 0, out_of_order = 0;  // out of order: not the value its position expects
};
Passed pass_through(SampleQueue<std::uint64_t>& queue, std::uint64_t count) {
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < count;) {
      if (queue.push(i)) ++i;
    }
  });
  Passed passed;
  while (passed.taken < count && queue.wait_for(10s)) {
    while (const std::uint64_t* v = queue.front()) {
      passed.out_of_order += *v != passed.taken ? 1 : 0;
      ++passed.taken;
      queue.pop();
    }
  }
  producer.join();
  return passed;
}

TEST(SampleQueue, AProducerThreadAndAConsumerThreadLoseNothing) {
  constexpr std::uint64_t kCount = 200000;
  SampleQueue<std::uint64_t> queue(8);
  const Passed passed = pass_through(queue, kCount);
  EXPECT_EQ(passed.taken, kCount);
  EXPECT_EQ(passed.out_of_order, 0u);
}

TEST(SampleQueue, APollingConsumerLosesNothingEither) {
  // The producer skips the futex wake while the consumer polls: every sample must still be seen.
  constexpr std::uint64_t kCount = 200000;
  SampleQueue<std::uint64_t> queue(8);
  queue.set_spin_limit(1s);
  const Passed passed = pass_through(queue, kCount);
  EXPECT_EQ(passed.taken, kCount);
  EXPECT_EQ(passed.out_of_order, 0u);
  EXPECT_TRUE(queue.spinning());  // every sample came well within the second
}

TEST(SampleQueue, ThePollIsJudgedByWhenEachSampleWasDeposited) {
  // A consumer that slept sees a sample a wake-up after its deposit; judging by that moment kept
  // the poll off where it would have caught the samples. The stamps given to commit() decide.
  SampleQueue<int> queue(4);
  queue.set_spin_limit(50us);
  const auto deposit_then = [&](std::int64_t at_ns) {
    int* slot = queue.producer_slot();
    ASSERT_NE(slot, nullptr);
    *slot = 1;
    queue.commit(at_ns);
    ASSERT_TRUE(queue.wait_for(0s));  // queued already: the wait returns at once
    queue.pop();
  };
  const std::int64_t in_an_hour =
      std::chrono::duration_cast<std::chrono::nanoseconds>((std::chrono::steady_clock::now() + 1h).time_since_epoch())
          .count();
  for (int i = 0; i < 8; ++i) deposit_then(0);  // deposited long before the wait began: prompt
  for (int late = 0; late < 5; ++late) {
    EXPECT_TRUE(queue.spinning()) << "stopped after " << late << " late deposits";
    deposit_then(in_an_hour);  // seen at once, deposited (by its stamp) an hour after the wait began
  }
  EXPECT_FALSE(queue.spinning());
  for (int i = 0; i < 8; ++i) deposit_then(in_an_hour);
  for (int prompt = 0; prompt < 8; ++prompt) {
    EXPECT_FALSE(queue.spinning()) << "resumed after " << prompt << " prompt deposits";
    deposit_then(0);
  }
  EXPECT_TRUE(queue.spinning());
}

TEST(SampleQueue, WakeEndsAPoll) {
  SampleQueue<int> queue(4);
  queue.set_spin_limit(60s);
  std::thread waker([&] {
    std::this_thread::sleep_for(10ms);
    queue.wake();
  });
  EXPECT_FALSE(queue.wait_for(120s));  // neither the poll's limit nor the bound
  waker.join();
}

TEST(SpinAdaptation, StopsAfterLateSamplesAndResumesAfterPromptOnes) {
  SpinAdaptation spin;
  EXPECT_TRUE(spin.polling());  // a new loop polls until its samples say otherwise
  for (int i = 0; i < 20; ++i) spin.on_arrival(true);
  for (int late = 1; late <= 5; ++late) {
    EXPECT_TRUE(spin.polling()) << "stopped after " << late - 1 << " late samples";
    spin.on_arrival(false);
  }
  EXPECT_FALSE(spin.polling());
  for (int i = 0; i < 20; ++i) spin.on_arrival(false);
  for (int prompt = 1; prompt <= 8; ++prompt) {
    EXPECT_FALSE(spin.polling()) << "resumed after " << prompt - 1 << " prompt samples";
    spin.on_arrival(true);
  }
  EXPECT_TRUE(spin.polling());
  // One late sample in three keeps it polling; one in two does not.
  for (int i = 0; i < 30; ++i) spin.on_arrival(i % 3 != 0);
  EXPECT_TRUE(spin.polling());
  for (int i = 0; i < 30; ++i) spin.on_arrival(i % 2 != 0);
  EXPECT_FALSE(spin.polling());
  spin.reset();
  EXPECT_TRUE(spin.polling());
}

// An in-memory participant of this process's own topics (worktrees run the suite side by side).
std::unique_ptr<Participant> in_memory_participant(int domain) {
  TransportConfig config;
  config.vendor = Vendor::kInMemory;
  config.domain_id = domain;
  config.topic_prefix = "queued_subscriber_test_" + std::to_string(::getpid()) + "/";
  return make_participant(config);
}

QosProfile reliable() {
  QosProfile qos;
  qos.reliability = QosProfile::Reliability::kReliable;
  return qos;
}

TEST(QueuedSubscriber, DepositsDecodedSamplesForTheLoopThread) {
  auto p = in_memory_participant(11);
  const QosProfile qos = reliable();
  auto reader = make_queued_subscriber<msg::JointCommand>(*p, qos, 2);
  auto writer = p->create_publisher<msg::JointCommand>(qos);
  ASSERT_TRUE(writer->wait_for_matched(1, 1000ms));
  msg::JointCommand c;
  c.tau = {0.5, -0.5};
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    c.seq = seq;
    ASSERT_TRUE(writer->publish(c));
  }
  EXPECT_EQ(reader->overflow_count(), 1u);  // capacity 2: the third was refused
  for (std::uint64_t seq = 1; seq <= 2; ++seq) {
    ASSERT_TRUE(reader->wait_for_data(0ms));
    Queued<msg::JointCommand>* q = reader->front();
    ASSERT_NE(q, nullptr);
    EXPECT_EQ(q->sample.seq, seq);
    EXPECT_EQ(q->sample.tau, c.tau);
    EXPECT_GT(q->received_ns, 0);
    reader->pop();
  }
  EXPECT_EQ(reader->front(), nullptr);
}

// A reader whose every sample matters learns what its full queue refused: each refused sample,
// decoded, on the middleware thread (here the writer's: in-memory delivery is synchronous).
TEST(QueuedSubscriber, HandsEachRefusedSampleDecodedToItsHandler) {
  auto p = in_memory_participant(12);
  const QosProfile qos = reliable();
  std::vector<std::uint64_t> refused;
  auto reader = make_queued_subscriber<msg::JointCommand>(
      *p, qos, 1, {}, [&](const msg::JointCommand& c) { refused.push_back(c.seq); });
  auto writer = p->create_publisher<msg::JointCommand>(qos);
  ASSERT_TRUE(writer->wait_for_matched(1, 1000ms));
  msg::JointCommand c;
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    c.seq = seq;
    ASSERT_TRUE(writer->publish(c));
  }
  EXPECT_EQ(refused, (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(reader->overflow_count(), 2u);
  EXPECT_EQ(reader->capacity(), 1u);
  ASSERT_NE(reader->front(), nullptr);
  EXPECT_EQ(reader->front()->sample.seq, 1u);
}

}  // namespace
}  // namespace adaptarm::transport
