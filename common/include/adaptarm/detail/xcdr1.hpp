#pragma once
/// @file
/// Classic CDR (XCDR1) little endian, by hand, for the few messages whose bytes we write without
/// a vendor's type support (ROS 2's sensor_msgs/JointState, Foxglove's FrameTransforms and
/// robot description): a 4-byte encapsulation header 00 01 00 00, then each field aligned to its
/// size relative to the first body byte; a string is a uint32 length (its NUL included), the
/// bytes and the NUL; a sequence is a uint32 count and the elements. Not installed.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace adaptarm::detail::xcdr1 {

inline constexpr std::size_t kHeader = 4;

/// True when `data` starts with the CDR_LE encapsulation header.
inline bool little_endian_cdr(const std::uint8_t* data, std::size_t size) {
  return size >= kHeader && data[0] == 0x00 && data[1] == 0x01;
}

class Writer {
 public:
  /// Replaces `out` with the header; each put appends (no allocation once `out` has the capacity).
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) { out_.assign({0x00, 0x01, 0x00, 0x00}); }
  template <class S>
  void put(S value) {
    while ((out_.size() - kHeader) % sizeof(S) != 0) out_.push_back(0);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(S));
    std::memcpy(out_.data() + at, &value, sizeof(S));
  }
  void string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  void doubles(const std::vector<double>& v) {
    put(static_cast<std::uint32_t>(v.size()));
    for (double x : v) put(x);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

/// Each read returns false, and reads no further, at the end of the bytes or on a malformed field.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class S>
  bool get(S& value) {
    while ((pos_ - kHeader) % sizeof(S) != 0) ++pos_;
    if (pos_ + sizeof(S) > size_) return false;
    std::memcpy(&value, data_ + pos_, sizeof(S));
    pos_ += sizeof(S);
    return true;
  }
  /// At most `cap` characters, NUL-terminated with no NUL inside (what Writer::string writes); a
  /// length of 0 (some writers' empty string) reads as "".
  bool string(std::string& s, std::size_t cap = std::numeric_limits<std::uint32_t>::max()) {
    std::uint32_t length = 0;  // includes the NUL
    if (!get(length)) return false;
    if (length == 0) {
      s.clear();
      return true;
    }
    if (length - 1 > cap || pos_ + length > size_ || data_[pos_ + length - 1] != 0) return false;
    if (std::memchr(data_ + pos_, 0, length - 1) != nullptr) return false;
    s.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
    return true;
  }
  /// A sequence of at most `max_count` doubles.
  bool doubles(std::vector<double>& v, std::size_t max_count) {
    std::uint32_t n = 0;
    if (!get(n) || n > max_count) return false;
    v.resize(n);
    for (double& x : v) {
      if (!get(x)) return false;
    }
    return true;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = kHeader;
};

}  // namespace adaptarm::detail::xcdr1
