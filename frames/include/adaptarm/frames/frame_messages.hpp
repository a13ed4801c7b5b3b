#pragma once
// The viewer channels' wire format: foxglove.FrameTransforms (idl/foxglove_frame_transforms.idl)
// and the robot description as std_msgs/msg/String (idl/robot_description.idl), classic CDR
// little endian with the 4-byte encapsulation header, as the stack's own samples travel.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "adaptarm/frames/arm_frames.hpp"

namespace adaptarm::frames {

/// Channel topic suffixes (after the stack's prefix: "adaptarm/tf").
inline constexpr char kFrameTransformsTopic[] = "tf";
inline constexpr char kRobotDescriptionTopic[] = "robot_description";
inline constexpr char kFrameTransformsSchemaName[] = "foxglove::FrameTransforms";
inline constexpr char kRobotDescriptionSchemaName[] = "std_msgs::msg::String";

/// The schema texts (omgidl), embedded at build time from idl/.
std::string_view frame_transforms_idl();
std::string_view robot_description_idl();

/// Every transform stamped `stamp_ns` (sec + nsec of Foxglove's Time). Replaces `out`.
void encode_frame_transforms(std::uint64_t stamp_ns, const std::vector<FrameTransform>& transforms,
                             std::vector<std::uint8_t>& out);
/// The inverse; false on bytes that are not a FrameTransforms sample. `stamp_ns`: the first's.
bool decode_frame_transforms(const std::uint8_t* data, std::size_t size, std::uint64_t& stamp_ns,
                             std::vector<FrameTransform>& out);
void encode_robot_description(const std::string& urdf, std::vector<std::uint8_t>& out);

}  // namespace adaptarm::frames
