#pragma once
// Internal: the steady-clock deadline supervision behind QosProfile::deadline_s, identical for
// every backend (docs/dds-interop.md, "Deadline"). One thread per supervised reader.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace adaptarm::transport::detail {

class DeadlineWatchdog {
 public:
  /// Calls `on_missed` (from the watchdog thread) when `period` passes without feed(), then once
  /// per `period` while the silence lasts. Not armed until the first feed().
  DeadlineWatchdog(std::chrono::nanoseconds period, std::function<void()> on_missed);
  /// Stops and joins the thread; waits for an on_missed call in progress.
  ~DeadlineWatchdog();
  DeadlineWatchdog(const DeadlineWatchdog&) = delete;
  DeadlineWatchdog& operator=(const DeadlineWatchdog&) = delete;

  /// Records a sample arrival. Lock-free (one atomic store): it is on the receive path.
  void feed() { last_feed_ns_.store(now_ns(), std::memory_order_relaxed); }

 private:
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void run();

  const std::int64_t period_ns_;
  const std::function<void()> on_missed_;
  std::atomic<std::int64_t> last_feed_ns_{0};  // 0: never fed
  std::mutex mutex_;
  std::condition_variable stop_requested_;
  bool stop_ = false;
  std::thread thread_;  // last: started after everything it uses
};

}  // namespace adaptarm::transport::detail
