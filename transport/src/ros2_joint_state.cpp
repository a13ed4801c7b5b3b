// XCDR1 little endian for sensor_msgs/JointState: int32 sec, uint32 nanosec, string frame_id,
// sequence<string> name, then three sequence<double> (uint32 length, 8-aligned doubles).
// Alignment is relative to the first byte after the encapsulation header, as in cdr.cpp.

#include "adaptarm/transport/ros2_joint_state.hpp"

#include <cstring>

namespace adaptarm::ros2 {
namespace {

constexpr std::size_t kHeader = 4;

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) { out_.assign({0x00, 0x01, 0x00, 0x00}); }
  template <class S>
  void put(S value) {
    align(sizeof(S));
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
  void align(std::size_t n) {
    while ((out_.size() - kHeader) % n != 0) out_.push_back(0);
  }
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size), pos_(kHeader) {}
  template <class S>
  bool get(S& value) {
    while ((pos_ - kHeader) % sizeof(S) != 0) ++pos_;
    if (pos_ + sizeof(S) > size_) return false;
    std::memcpy(&value, data_ + pos_, sizeof(S));
    pos_ += sizeof(S);
    return true;
  }
  bool string(std::string& s, std::size_t cap) {
    std::uint32_t length = 0;  // includes the NUL
    if (!get(length)) return false;
    if (length == 0) {
      s.clear();
      return true;
    }
    if (length - 1 > cap || pos_ + length > size_ || data_[pos_ + length - 1] != 0) return false;
    if (std::memchr(data_ + pos_, 0, length - 1) != nullptr) return false;  // encode refuses it too
    s.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
    return true;
  }
  bool doubles(std::vector<double>& v) {
    std::uint32_t n = 0;
    if (!get(n) || n > kMaxJoints) return false;
    v.resize(n);
    for (double& x : v) {
      if (!get(x)) return false;
    }
    return true;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_;
};

}  // namespace

Status encode(const JointState& msg, std::vector<std::uint8_t>& out) {
  if (msg.frame_id.size() > kMaxFrameIdLength) {
    return Status::error("JointState.header.frame_id: length " + std::to_string(msg.frame_id.size()) + " exceeds " +
                         std::to_string(kMaxFrameIdLength));
  }
  for (const auto* v : {&msg.position, &msg.velocity, &msg.effort}) {
    if (v->size() > kMaxJoints) return Status::error("JointState: " + std::to_string(v->size()) + " joints exceed 16");
  }
  if (msg.name.size() > kMaxJoints) return Status::error("JointState.name: " + std::to_string(msg.name.size()) + " names exceed 16");
  for (const std::string& n : msg.name) {
    if (n.size() > kMaxNameLength || n.find('\0') != std::string::npos) {
      return Status::error("JointState.name: '" + n + "' is longer than " + std::to_string(kMaxNameLength) +
                           " characters or contains a NUL");
    }
  }
  Writer w(out);
  w.put(msg.sec);
  w.put(msg.nanosec);
  w.string(msg.frame_id);
  w.put(static_cast<std::uint32_t>(msg.name.size()));
  for (const std::string& n : msg.name) w.string(n);
  w.doubles(msg.position);
  w.doubles(msg.velocity);
  w.doubles(msg.effort);
  return Status::success();
}

Status decode(const std::uint8_t* data, std::size_t size, JointState& out) {
  if (size < kHeader || data[0] != 0x00 || data[1] != 0x01) return Status::error("JointState: not CDR_LE (00 01 header)");
  Reader r(data, size);
  std::uint32_t names = 0;
  if (!r.get(out.sec) || !r.get(out.nanosec) || !r.string(out.frame_id, kMaxFrameIdLength)) {
    return Status::error("JointState.header: truncated or too long at byte " + std::to_string(r.pos()));
  }
  if (!r.get(names) || names > kMaxJoints) return Status::error("JointState.name: bad length at byte " + std::to_string(r.pos()));
  out.name.resize(names);
  for (std::string& n : out.name) {
    if (!r.string(n, kMaxNameLength)) return Status::error("JointState.name: truncated or too long at byte " + std::to_string(r.pos()));
  }
  if (!r.doubles(out.position) || !r.doubles(out.velocity) || !r.doubles(out.effort)) {
    return Status::error("JointState: position/velocity/effort truncated or longer than 16 at byte " + std::to_string(r.pos()));
  }
  return Status::success();
}

std::size_t max_encoded_size() {
  JointState m;
  m.frame_id.assign(kMaxFrameIdLength, 'x');
  m.name.assign(kMaxJoints, std::string(kMaxNameLength, 'x'));
  m.position.assign(kMaxJoints, 0.0);
  m.velocity = m.effort = m.position;
  std::vector<std::uint8_t> bytes;
  (void)encode(m, bytes);
  return bytes.size();
}

}  // namespace adaptarm::ros2
