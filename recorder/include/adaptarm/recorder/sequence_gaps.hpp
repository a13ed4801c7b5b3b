#pragma once
// Per-topic sample loss accounting from sequence numbers.

#include <cstdint>

namespace adaptarm::recorder {

/// Counts gaps in one topic's sequence numbers, in arrival order. A number more than one past the
/// highest seen counts the skipped numbers as missing; a number not above the highest seen (late
/// or repeated) counts as reordered and leaves `missing` as it was, so a late sample that fills a
/// gap is counted in both.
class SequenceGapCounter {
 public:
  void add(uint64_t sequence) {
    if (count_++ == 0) {
      highest_ = sequence;
    } else if (sequence > highest_) {
      missing_ += sequence - highest_ - 1;
      highest_ = sequence;
    } else {
      ++reordered_;
    }
  }
  uint64_t count() const { return count_; }
  uint64_t missing() const { return missing_; }
  uint64_t reordered() const { return reordered_; }

 private:
  uint64_t count_ = 0;
  uint64_t highest_ = 0;
  uint64_t missing_ = 0;
  uint64_t reordered_ = 0;
};

}  // namespace adaptarm::recorder
