#pragma once
// A bounded single-producer single-consumer queue of preallocated samples, for a node's loop
// thread: the middleware thread (the one producer: a subscriber's callbacks never run
// concurrently) decodes each sample straight into a free slot and commits it; the loop thread (the
// one consumer) reads the oldest slot in place and releases it. No lock, no allocation once every
// slot's buffers have grown to their bound (reserve_to_bounds), and the consumer can block on it
// with a timeout (a Linux futex: the producer makes the system call only while the consumer waits).
//
// A full queue refuses the new sample (counted): the loop is behind, and the samples it has not
// read yet are the ones it must see first.
//
// Optionally the consumer polls before it sleeps (set_spin_limit): a sleep costs a futex wait and
// a futex wake (two system calls, one thread wake-up) per sample, which a lockstep round trip pays
// on both sides. The poll is bounded, yields the CPU between looks (on two cores the thread that
// deposits the sample may need this one), and adapts: it runs only while recent samples came
// within the limit (those the poll caught by when it saw them, the others by the producer's commit
// time: whether a poll would have caught them), so a loop whose samples come seldom or late (realtime periods, a loaded
// machine, a slower vendor) goes back to sleeping within a few samples.

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::transport {

/// steady_clock now in ns since its epoch: the one stamp the queues, their producers and the node
/// loops compare (SampleQueue::commit's deposit time, Queued::received_ns).
inline std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Grows every sequence and string of `msg` to its IDL bound, so decoding into it never allocates.
template <class M>
void reserve_to_bounds(M& msg) {
  msg::for_each_field<M>([&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::Type;
    if constexpr (std::is_same_v<T, std::string>) {
      (msg.*f.member).reserve(f.bound);
    } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::uint8_t>>) {
      (msg.*f.member).reserve(f.bound);
    }
  });
}

/// Whether a consumer polls before it sleeps, from when its recent samples were deposited: +1 for
/// a sample committed within the poll's limit of the wait's start (a poll got it, or would have),
/// -2 for a later one, so polling
/// goes on while about two thirds of them come within it. Bounded, so a change of pace is
/// followed within a few samples: from the top, 5 late ones in a row stop polling; from the
/// bottom, 8 in a row within the limit resume it.
class SpinAdaptation {
 public:
  bool polling() const { return score_ >= 0; }
  void on_arrival(bool within_limit) { score_ = std::clamp(score_ + (within_limit ? 1 : -2), kMin, kMax); }
  void reset() { score_ = 0; }

 private:
  static constexpr int kMin = -8;
  static constexpr int kMax = 8;
  int score_ = 0;
};

template <class T>
class SampleQueue {
 public:
  /// `capacity` ≥ 1 slots, each made ready by `prepare` (reserve_to_bounds: no allocation later).
  template <class Prepare>
  SampleQueue(std::size_t capacity, Prepare&& prepare) : slots_(capacity + 1), committed_ns_(capacity + 1, 0) {
    if (capacity == 0) throw std::invalid_argument("SampleQueue: capacity must be at least 1, got 0");
    for (T& slot : slots_) prepare(slot);
  }
  explicit SampleQueue(std::size_t capacity) : SampleQueue(capacity, [](T&) {}) {}
  SampleQueue(const SampleQueue&) = delete;
  SampleQueue& operator=(const SampleQueue&) = delete;

  std::size_t capacity() const { return slots_.size() - 1; }

  // --- producer (one thread at a time) ----------------------------------------------------------
  /// The slot the next sample goes into, or null when the queue is full (the refusal is counted).
  T* producer_slot() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (next(tail) == head_.load(std::memory_order_acquire)) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    return &slots_[tail];
  }
  /// Makes the slot of producer_slot() visible to the consumer and wakes it if it waits. `at_ns`:
  /// when it was deposited (steady_clock ns), for a producer that already read the clock.
  void commit(std::int64_t at_ns = steady_ns()) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    committed_ns_[tail] = at_ns;  // published to the consumer by the tail store below
    tail_.store(next(tail), std::memory_order_seq_cst);
    signal_.fetch_add(1, std::memory_order_seq_cst);
    if (waiting_.load(std::memory_order_seq_cst)) futex(FUTEX_WAKE_PRIVATE, INT32_MAX, nullptr);
  }
  /// Copies `sample` in (for tests and producers that already hold a decoded sample).
  bool push(const T& sample) {
    T* slot = producer_slot();
    if (!slot) return false;
    *slot = sample;  // assignment reuses the slot's buffers
    commit();
    return true;
  }

  // --- consumer (one thread at a time) ----------------------------------------------------------
  /// The oldest sample, or null when empty. Valid until pop().
  T* front() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head];
  }
  /// Releases front()'s slot to the producer.
  void pop() { head_.store(next(head_.load(std::memory_order_relaxed)), std::memory_order_release); }
  bool empty() const { return head_.load(std::memory_order_relaxed) == tail_.load(std::memory_order_acquire); }

  /// Blocks until a sample is queued, `timeout` passes or wake() is called; true if one is queued.
  bool wait_for(std::chrono::nanoseconds timeout) {
    const auto started = std::chrono::steady_clock::now();
    const auto until = started + timeout;
    bool polled = false;  // the poll looked at an empty queue at least once
    if (spinning()) {
      const auto spin_until = std::min(until, started + spin_limit_);
      while (empty() && !woken_.load(std::memory_order_relaxed)) {
        if (std::chrono::steady_clock::now() >= spin_until) break;
        polled = true;
        sched_yield();
      }
    }
    const bool caught_by_poll = polled && !empty();
    for (;;) {
      waiting_.store(true, std::memory_order_seq_cst);
      const std::uint32_t seen = signal_.load(std::memory_order_seq_cst);
      if (!empty() || woken_.exchange(false)) break;
      const auto left = until - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) break;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      const timespec relative{static_cast<std::time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
      // Returns at once when signal_ moved on since `seen` (a commit between the check and here).
      futex_wait(seen, &relative);
    }
    waiting_.store(false, std::memory_order_relaxed);
    const bool arrived = !empty();
    if (arrived && spin_limit_ > std::chrono::nanoseconds::zero()) {
      // A sample the poll caught counts by when the poll saw it: a yield that handed the CPU to
      // another process for its time slice makes the poll late, and then sleeping (woken at the
      // deposit) is better. Any other by when it was deposited: after a sleep, seeing it took a
      // futex wake-up more (10-20 µs on a VM), and judging by that kept a poll off that would have
      // caught the samples (docs/performance.md).
      const std::int64_t waited_ns = caught_by_poll ? to_ns(std::chrono::steady_clock::now()) - to_ns(started)
                                                    : committed_ns_[head_.load(std::memory_order_relaxed)] - to_ns(started);
      spin_.on_arrival(waited_ns <= spin_limit_.count());
    }
    return arrived;
  }

  /// Before sleeping, wait_for() polls for up to `limit` while samples keep being deposited within it
  /// (zero, the default: it sleeps at once). Consumer thread.
  void set_spin_limit(std::chrono::nanoseconds limit) {
    spin_limit_ = limit;
    spin_.reset();
  }
  /// Whether the next wait_for() polls first (the adaptation's state; for tests).
  bool spinning() const { return spin_limit_ > std::chrono::nanoseconds::zero() && spin_.polling(); }
  /// Ends a wait_for() now (another thread: stop, or a hand-over of work); a later wait_for()
  /// returns at once if no wait was under way.
  void wake() {
    woken_.store(true, std::memory_order_seq_cst);
    signal_.fetch_add(1, std::memory_order_seq_cst);
    futex(FUTEX_WAKE_PRIVATE, INT32_MAX, nullptr);
  }

  /// Samples refused because the queue was full.
  std::uint64_t refused_count() const { return refused_.load(std::memory_order_relaxed); }

 private:
  static std::int64_t to_ns(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  }
  std::size_t next(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }
  long futex(int op, std::uint32_t value, const timespec* timeout) {
    static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t), "futex word");
    return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&signal_), op, value, timeout, nullptr, 0);
  }
  void futex_wait(std::uint32_t seen, const timespec* timeout) { (void)futex(FUTEX_WAIT_PRIVATE, seen, timeout); }

  std::vector<T> slots_;  // one more than the capacity: head == tail means empty
  std::vector<std::int64_t> committed_ns_;  // per slot: when the producer committed it
  alignas(64) std::atomic<std::size_t> head_{0};  // consumer's
  alignas(64) std::atomic<std::size_t> tail_{0};  // producer's
  alignas(64) std::atomic<std::uint32_t> signal_{0};  // futex word: bumped on every commit and wake
  std::atomic<bool> waiting_{false};
  std::atomic<bool> woken_{false};
  std::atomic<std::uint64_t> refused_{0};
  // Consumer's: the poll's bound and whether recent samples came within it.
  std::chrono::nanoseconds spin_limit_{0};
  SpinAdaptation spin_;
};

}  // namespace adaptarm::transport
