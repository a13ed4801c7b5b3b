// XCDR1 little endian (adaptarm/detail/xcdr1.hpp) for sensor_msgs/JointState: int32 sec, uint32
// nanosec, string frame_id, sequence<string> name, then three sequence<double>.

#include "adaptarm/transport/ros2_joint_state.hpp"

#include "adaptarm/detail/xcdr1.hpp"

namespace adaptarm::ros2 {
namespace {
using adaptarm::detail::xcdr1::Reader;
using adaptarm::detail::xcdr1::Writer;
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
  if (!adaptarm::detail::xcdr1::little_endian_cdr(data, size)) return Status::error("JointState: not CDR_LE (00 01 header)");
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
  if (!r.doubles(out.position, kMaxJoints) || !r.doubles(out.velocity, kMaxJoints) || !r.doubles(out.effort, kMaxJoints)) {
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
