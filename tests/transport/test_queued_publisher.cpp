// The loop threads' writer (queued_publisher.hpp): a write that blocks in the middleware (a
// reliable writer waiting on a reader that died) never blocks the publishing thread; samples go
// out in order; a full queue drops and counts instead of waiting; flush waits for the sender.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/queued_publisher.hpp"

namespace adaptarm::transport {
namespace {

using namespace std::chrono_literals;

/// What a GatedWriter's writes wait on and record; outlives the writer (the publisher owns that).
class Gate {
 public:
  void open() {
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }
  /// Until a write is under way (blocked here while closed), or 10 s.
  bool wait_until_entered() {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, 10s, [this] { return entered_ > 0; });
  }
  std::vector<std::uint64_t> written() {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
  }
  void pass(std::uint64_t seq) {
    std::unique_lock<std::mutex> lock(mutex_);
    ++entered_;
    changed_.notify_all();
    changed_.wait(lock, [this] { return open_; });
    written_.push_back(seq);
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool open_ = false;
  int entered_ = 0;
  std::vector<std::uint64_t> written_;
};

/// A middleware writer whose writes wait while the gate is closed, as Cyclone's dds_write waits
/// at its history cache's high-water mark for a reader that does not acknowledge.
class GatedWriter final : public RawPublisher {
 public:
  explicit GatedWriter(Gate& gate) : RawPublisher("adaptarm/event", "adaptarm::msg::Event"), gate_(gate) {}
  Status publish(const std::uint8_t* data, std::size_t size) override {
    msg::Event e;
    if (Status decoded = cdr_decode(data, size, e); !decoded) return decoded;
    gate_.pass(e.seq);
    return Status::success();
  }
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }
  bool paces_to_slow_readers() const override { return true; }

 private:
  Gate& gate_;
};

msg::Event event(std::uint64_t seq) {
  msg::Event e;
  e.seq = seq;
  e.source = "plant";
  e.detail = "deadline missed";
  return e;
}

TEST(QueuedPublisher, ABlockedWriteNeverBlocksThePublisherAndOrderIsKept) {
  Gate gate;
  QueuedPublisher<msg::Event> pub(std::make_unique<Publisher<msg::Event>>(std::make_unique<GatedWriter>(gate)), 8);
  ASSERT_TRUE(pub.publish(event(1)));
  ASSERT_TRUE(gate.wait_until_entered());  // the sender is stuck in the middleware's write
  // Everything else is only queued meanwhile: each publish returns at once. The sample being
  // written keeps its slot until the write returns, so 7 more fit.
  for (std::uint64_t seq = 2; seq <= 8; ++seq) EXPECT_TRUE(pub.publish(event(seq))) << seq;
  EXPECT_FALSE(pub.publish(event(9)));  // full: dropped and counted, never waited for
  EXPECT_EQ(pub.refused_count(), 1u);
  EXPECT_FALSE(pub.flush(50ms));  // nothing has gone out yet
  gate.open();
  EXPECT_TRUE(pub.flush(10s));
  EXPECT_EQ(gate.written(), (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(pub.failed_count(), 0u);
}

TEST(QueuedPublisher, FillsTheSlotInPlaceAndSendsWhatIsQueuedBeforeStopping) {
  Gate gate;
  gate.open();
  {
    QueuedPublisher<msg::Event> pub(std::make_unique<Publisher<msg::Event>>(std::make_unique<GatedWriter>(gate)), 4);
    for (std::uint64_t seq = 1; seq <= 4; ++seq) {
      EXPECT_TRUE(pub.publish_with([&](msg::Event& e) {
        e.seq = seq;
        e.detail.assign("in place");
      }));
    }
  }  // the destructor drains the queue first
  EXPECT_EQ(gate.written(), (std::vector<std::uint64_t>{1, 2, 3, 4}));
}

}  // namespace
}  // namespace adaptarm::transport
