#pragma once
// A typed reader for a node's loop thread (SPEC §11: callbacks only deposit): the middleware
// thread decodes each sample straight into a preallocated slot of a SampleQueue, and the loop
// thread takes them in arrival order, in place, blocking on the queue between steps.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/sample_queue.hpp"

namespace adaptarm::transport {

/// One sample as a loop thread takes it from a QueuedSubscriber.
template <class T>
struct Queued {
  T sample;
  /// steady_clock ns when the middleware thread deposited it (the realtime loop's latency).
  std::int64_t received_ns = 0;
};

/// Hears, on the middleware thread, each sample a full queue refused (decoded into a sample of its
/// own), so a reader whose every sample matters can still learn what it missed (its seq).
template <class T>
using OnRefused = std::function<void(const T&)>;

/// Typed reader for a node's loop thread: the middleware thread only decodes each sample into a
/// preallocated slot of a SampleQueue and deposits it (no lock, no allocation); the loop thread
/// takes them in arrival order, in place, and blocks on the queue between steps.
template <class T>
class QueuedSubscriber {
 public:
  /// Use make_queued_subscriber.
  template <class MakeRaw>
  QueuedSubscriber(std::size_t capacity, ReaderStatusCallbacks callbacks, MakeRaw&& make_raw,
                   OnRefused<T> on_refused = {})
      : queue_(capacity, [](Queued<T>& slot) { reserve_to_bounds(slot.sample); }), on_refused_(std::move(on_refused)) {
    if (on_refused_) reserve_to_bounds(refused_);
    RawCallbacks raw_callbacks;
    static_cast<ReaderStatusCallbacks&>(raw_callbacks) = std::move(callbacks);
    raw_callbacks.on_sample = [this](const RawSample& sample) { deposit(sample); };
    raw_ = make_raw(std::move(raw_callbacks));
  }
  QueuedSubscriber(const QueuedSubscriber&) = delete;
  QueuedSubscriber& operator=(const QueuedSubscriber&) = delete;

  /// The oldest sample not taken yet, or null. Valid until pop(). Loop thread only.
  Queued<T>* front() { return queue_.front(); }
  void pop() { queue_.pop(); }
  /// Blocks until a sample is queued, `timeout` passes or wake(); true if one is queued.
  bool wait_for_data(std::chrono::nanoseconds timeout) { return queue_.wait_for(timeout); }
  /// Ends the loop thread's wait_for_data() now (any thread).
  void wake() { queue_.wake(); }
  /// wait_for_data() polls up to `limit` before it sleeps, while samples come within it
  /// (SampleQueue::set_spin_limit). Loop thread only.
  void set_spin_limit(std::chrono::nanoseconds limit) { queue_.set_spin_limit(limit); }

  int matched_count() const { return raw_->matched_count(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return raw_->wait_for_matched(count, timeout);
  }
  std::uint64_t deadline_missed_count() const { return raw_->deadline_missed_count(); }
  /// Samples dropped because they did not decode (a foreign writer with another layout).
  std::uint64_t decode_error_count() const { return decode_errors_.load(std::memory_order_relaxed); }
  /// Samples dropped because the loop had not taken the queue's capacity of earlier ones.
  std::uint64_t overflow_count() const { return queue_.refused_count(); }
  std::size_t capacity() const { return queue_.capacity(); }
  const std::string& topic_name() const { return raw_->topic_name(); }

 private:
  // Middleware thread (one at a time: a subscriber's callbacks never run concurrently).
  void deposit(const RawSample& sample) {
    Queued<T>* slot = queue_.producer_slot();
    if (!slot) {
      if (on_refused_ && cdr_decode(sample.data, sample.size, refused_)) on_refused_(refused_);
      return;
    }
    if (!cdr_decode(sample.data, sample.size, slot->sample)) {
      decode_errors_.fetch_add(1, std::memory_order_relaxed);
      return;  // the slot is not committed: the next sample overwrites it
    }
    slot->received_ns = steady_ns();
    queue_.commit(slot->received_ns);
  }

  SampleQueue<Queued<T>> queue_;
  OnRefused<T> on_refused_;
  T refused_;  // middleware thread's: a refused sample, decoded for on_refused_
  std::atomic<std::uint64_t> decode_errors_{0};
  std::unique_ptr<RawSubscriber> raw_;  // last: destroyed first, so no callback outlives queue_
};

/// A QueuedSubscriber of `capacity` preallocated samples on TopicTraits<T>'s topic. Same errors
/// as Participant::create_subscriber.
template <class T>
std::unique_ptr<QueuedSubscriber<T>> make_queued_subscriber(Participant& participant, const QosProfile& qos,
                                                            std::size_t capacity, ReaderStatusCallbacks callbacks = {},
                                                            OnRefused<T> on_refused = {}) {
  return std::make_unique<QueuedSubscriber<T>>(
      capacity, std::move(callbacks),
      [&](RawCallbacks raw) {
        return participant.create_raw_subscriber(std::string(TopicTraits<T>::kTopic),
                                                 std::string(TopicTraits<T>::kTypeName), qos, std::move(raw));
      },
      std::move(on_refused));
}

}  // namespace adaptarm::transport
