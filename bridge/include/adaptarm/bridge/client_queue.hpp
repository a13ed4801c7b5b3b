#pragma once
// A client's outgoing message frames: bounded, and when full the oldest frame is dropped and
// counted. The stack never waits for a slow viewer; the viewer sees the newest data.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace adaptarm::bridge {

class ClientQueue {
 public:
  explicit ClientQueue(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

  /// Takes the frame (swapped out of `frame`, which receives a recycled buffer).
  void push(std::vector<std::uint8_t>& frame) {
    if (frames_.size() >= capacity_) {
      spare_ = std::move(frames_.front());
      frames_.pop_front();
      ++dropped_;
    }
    frames_.push_back(std::move(frame));
    frame = std::move(spare_);
    spare_.clear();
    ++pushed_;
  }
  bool empty() const { return frames_.empty(); }
  std::size_t size() const { return frames_.size(); }
  std::vector<std::uint8_t> pop() {
    std::vector<std::uint8_t> f = std::move(frames_.front());
    frames_.pop_front();
    return f;
  }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t pushed() const { return pushed_; }

 private:
  std::size_t capacity_;
  std::deque<std::vector<std::uint8_t>> frames_;
  std::vector<std::uint8_t> spare_;
  std::uint64_t dropped_ = 0, pushed_ = 0;
};

}  // namespace adaptarm::bridge
