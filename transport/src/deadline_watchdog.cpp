#include "deadline_watchdog.hpp"

#include <algorithm>

namespace adaptarm::transport::detail {

DeadlineWatchdog::DeadlineWatchdog(std::chrono::nanoseconds period, std::function<void()> on_missed)
    : period_ns_(period.count()), on_missed_(std::move(on_missed)), thread_([this] { run(); }) {}

DeadlineWatchdog::~DeadlineWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  stop_requested_.notify_all();
  thread_.join();
}

void DeadlineWatchdog::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  std::int64_t last_miss_ns = 0;
  while (!stop_) {
    const std::int64_t fed = last_feed_ns_.load(std::memory_order_relaxed);
    // feed() does not wake this thread (it must stay cheap): while unarmed, look again one
    // period later; the deadline counts from the feed time, so nothing is reported late.
    std::int64_t wait_ns = period_ns_;
    if (fed != 0) {
      const std::int64_t due = std::max(fed, last_miss_ns) + period_ns_;
      const std::int64_t now = now_ns();
      if (now >= due) {
        last_miss_ns = now;
        lock.unlock();
        on_missed_();
        lock.lock();
        continue;
      }
      wait_ns = due - now;
    }
    stop_requested_.wait_for(lock, std::chrono::nanoseconds(wait_ns), [this] { return stop_; });
  }
}

}  // namespace adaptarm::transport::detail
