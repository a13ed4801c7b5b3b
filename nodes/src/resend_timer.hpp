#pragma once
// Internal: how long the lockstep arm node waits for the answer to a state before it re-sends
// it: TCP's retransmission timer (RFC 6298) on the measured state→command round trip, RTO =
// SRTT + 4·RTTVAR within [floor, kCap], doubled on each re-send of the same state. A fixed 1 ms
// waited ~15 round trips per lost sample on a 70 µs link. The floor is short (kFloor) only while
// the link lost something in the last kLossMemory states: each expiry wakes the loop thread, and
// on a lossless link a 200 µs floor cost ~10 % of a step's CPU for nothing (docs/performance.md).
#include <algorithm>
#include <chrono>
#include <cstdint>

namespace adaptarm::nodes {

class ResendTimer {
 public:
  using Duration = std::chrono::nanoseconds;
  static constexpr Duration kFloor = std::chrono::microseconds(200);
  static constexpr Duration kQuietFloor = std::chrono::milliseconds(1);
  static constexpr Duration kCap = std::chrono::milliseconds(50);
  static constexpr std::uint32_t kLossMemory = 1000;

  /// A state answered without a re-send took `rtt`. Answers to re-sent states are not measured
  /// (Karn's rule: which copy was answered is unknown).
  void on_round_trip(Duration rtt) {
    if (!measured_) {
      srtt_ = rtt;
      rttvar_ = rtt / 2;
      measured_ = true;
    } else {
      const Duration error = srtt_ > rtt ? srtt_ - rtt : rtt - srtt_;
      rttvar_ = (3 * rttvar_ + error) / 4;
      srtt_ = (7 * srtt_ + rtt) / 8;
    }
    if (since_loss_ > 0) --since_loss_;
  }
  /// A state went unanswered for first_wait() or longer: the link may be losing samples.
  void on_resend() { since_loss_ = kLossMemory; }

  /// The wait before the first re-send of a new state.
  Duration first_wait() const {
    const Duration floor = since_loss_ > 0 ? kFloor : kQuietFloor;
    return measured_ ? std::clamp(srtt_ + 4 * rttvar_, floor, kCap) : kQuietFloor;
  }
  /// The wait before the next re-send after one that waited `previous`.
  static Duration backoff(Duration previous) { return std::min(2 * previous, kCap); }

 private:
  bool measured_ = false;
  Duration srtt_{}, rttvar_{};
  std::uint32_t since_loss_ = 0;  // states to go before the quiet floor applies again
};

}  // namespace adaptarm::nodes
