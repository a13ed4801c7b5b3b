#pragma once
// A typed writer for a node's loop thread (SPEC §11), the counterpart of QueuedSubscriber: the
// loop fills a preallocated slot of a SampleQueue and goes on; a sender thread of the publisher's
// own writes the samples in order. A reliable write may block: Cyclone holds dds_write for up to
// the writer's max_blocking_time while a matched reader has not acknowledged enough — and a
// reader whose process was killed stays matched until its lease expires (10 s). The plant's loop
// blocked so in every event it published after a SIGKILLed controller and crawled at a third of
// real time; that wait is the sender thread's now.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/sample_queue.hpp"

namespace adaptarm::transport {

template <class T>
class QueuedPublisher {
 public:
  /// `capacity` samples may wait for the sender, the one it is writing included; each slot grown
  /// to the IDL bounds first.
  QueuedPublisher(std::unique_ptr<Publisher<T>> writer, std::size_t capacity)
      : writer_(std::move(writer)), queue_(capacity, [](T& slot) { reserve_to_bounds(slot); }) {
    sender_ = std::thread([this] { send_all(); });
  }
  /// Sends what is still queued (for at most kDrainBound), then stops the sender.
  ~QueuedPublisher() {
    stop_at_ns_.store(steady_ns() + std::chrono::duration_cast<std::chrono::nanoseconds>(kDrainBound).count());
    queue_.wake();
    sender_.join();
  }
  QueuedPublisher(const QueuedPublisher&) = delete;
  QueuedPublisher& operator=(const QueuedPublisher&) = delete;

  /// Lets `fill(T&)` write the next sample in place (its buffers reused: no allocation within the
  /// bounds) and queues it; any thread, serialised here. False when the queue is full: the sample
  /// is dropped and counted (refused_count), the caller is never blocked.
  template <class Fill>
  bool publish_with(Fill&& fill) {
    std::lock_guard<std::mutex> lock(producer_mutex_);
    T* slot = queue_.producer_slot();
    if (!slot) return false;
    fill(*slot);
    queued_.fetch_add(1, std::memory_order_relaxed);
    queue_.commit();
    return true;
  }
  bool publish(const T& sample) {
    return publish_with([&](T& slot) { slot = sample; });
  }

  /// Until every sample queued so far was written and every reader acknowledged it, or `timeout`.
  bool flush(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    const std::uint64_t target = queued_.load();
    while (written_.load() < target) {  // shutdown path only: a short poll is fine
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    return writer_->wait_for_acknowledgments(std::max(left, std::chrono::milliseconds(0)));
  }

  int matched_count() const { return writer_->matched_count(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return writer_->wait_for_matched(count, timeout);
  }
  /// Samples dropped because the queue was full.
  std::uint64_t refused_count() const { return queue_.refused_count(); }
  /// Samples the middleware refused (a broken bound or a failed write).
  std::uint64_t failed_count() const { return failed_.load(); }

 private:
  static constexpr std::chrono::seconds kDrainBound{2};
  void send_all() {
    for (;;) {
      const std::int64_t stop_at = stop_at_ns_.load();
      if (stop_at != 0 && (queue_.empty() || steady_ns() >= stop_at)) return;
      T* sample = queue_.front();
      if (!sample) {
        // Woken by each commit and by the destructor's wake(): no periodic wake-up (with
        // --rt-priority this thread is SCHED_FIFO beside the middleware's).
        queue_.wait_for(std::chrono::hours(1));
        continue;
      }
      if (!writer_->publish(*sample)) failed_.fetch_add(1);
      queue_.pop();
      written_.fetch_add(1);
    }
  }

  std::unique_ptr<Publisher<T>> writer_;
  SampleQueue<T> queue_;
  std::mutex producer_mutex_;  // SampleQueue has one producer; held only to fill a slot
  std::atomic<std::uint64_t> queued_{0};
  std::atomic<std::uint64_t> written_{0};  // taken off the queue (sent or failed)
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::int64_t> stop_at_ns_{0};  // 0: running
  std::thread sender_;
};

}  // namespace adaptarm::transport
