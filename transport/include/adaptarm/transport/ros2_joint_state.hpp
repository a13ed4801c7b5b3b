#pragma once
// ROS 2's sensor_msgs/msg/JointState on the wire (idl/ros2_joint_state.idl): the opt-in topic
// `rt/joint_states` that ROS 2 tools on the same domain read (ros2 topic echo, rviz2).
// Not an adaptarm topic type: no TopicTraits, written and read as raw bytes with this codec.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "adaptarm/transport/status.hpp"

namespace adaptarm::ros2 {

using transport::Status;

/// The DDS names ROS 2 gives /joint_states (leading '/' dropped, "rt/" prefixed) and its type.
/// As a topic suffix for Participant (see Participant::topic_name) the name is absolute.
inline constexpr std::string_view kJointStatesTopic = "/rt/joint_states";
inline constexpr std::string_view kJointStateTypeName = "sensor_msgs::msg::dds_::JointState_";

/// sensor_msgs/JointState with its header flattened (XCDR1 lays a @final nested struct out as
/// its fields in order, so the bytes are the same).
struct JointState {
  std::int32_t sec = 0;        ///< header.stamp.sec
  std::uint32_t nanosec = 0;   ///< header.stamp.nanosec
  std::string frame_id;        ///< header.frame_id
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;
};

/// The IDL's sequences and strings are unbounded; adaptarm caps what it writes and accepts at
/// these (the CDR bytes are those of the unbounded type).
inline constexpr std::size_t kMaxJoints = 16;
inline constexpr std::size_t kMaxNameLength = 64;
inline constexpr std::size_t kMaxFrameIdLength = 256;

/// Header 00 01 00 00 + XCDR1 body. Refuses (naming the field) what exceeds the caps above.
Status encode(const JointState& msg, std::vector<std::uint8_t>& out);
Status decode(const std::uint8_t* data, std::size_t size, JointState& out);
/// Largest encoded sample within the caps.
std::size_t max_encoded_size();

}  // namespace adaptarm::ros2
