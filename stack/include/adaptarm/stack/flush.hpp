#pragma once
/// @file
/// How long a process's last writes may take to reach their readers before it exits (stack
/// policy: every process of a stack ends within `launch`'s 5 s grace after a SIGTERM).
#include <algorithm>
#include <atomic>
#include <chrono>

namespace adaptarm::stack {

/// Waits until every matched reliable reader acknowledged everything each writer (null: skipped)
/// wrote, within one shared `bound`; a reader that left never acknowledges. True when every
/// writer was acknowledged.
template <class... Writers>
bool wait_for_writers(std::chrono::milliseconds bound, Writers*... writers) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + bound;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()));
  };
  bool all = true;
  ((all = (writers == nullptr || writers->wait_for_acknowledgments(left())) && all), ...);
  return all;
}

/// Before a node exits, what its readers have not acknowledged yet dies with its writers: a
/// recorder thousands of steps behind a lockstep loop on a loaded machine (a secure one decrypts
/// every sample), or one waiting for a repair. The bound is below `launch`'s 5 s grace. A node
/// stopped by a signal flushes for kStopFlush only: a reader that died (a SIGKILLed recorder)
/// stays matched until its lease ends and never acknowledges, and flush plus the bounded
/// middleware teardown (3 s) must end within the 5 s `launch` grants after SIGTERM.
inline constexpr std::chrono::milliseconds kEndOfRunFlush{4000};
inline constexpr std::chrono::milliseconds kStopFlush{1000};
/// wait_for_writers in 100 ms slices until all are acknowledged (true), kEndOfRunFlush has passed,
/// or `stop` is set and kStopFlush has passed (false).
template <class... Writers>
bool flush_writers(const std::atomic<bool>& stop, Writers*... writers) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  for (;;) {  // in slices, so a signal during the flush shortens it too
    if (wait_for_writers(std::chrono::milliseconds(100), writers...)) return true;
    const auto spent = Clock::now() - started;
    if (spent >= kEndOfRunFlush || (stop && spent >= kStopFlush)) return false;
  }
}

}  // namespace adaptarm::stack
