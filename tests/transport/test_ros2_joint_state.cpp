// ROS 2's sensor_msgs/JointState codec (rt/joint_states): the XCDR1 layout of ROS 2's field
// list, and its caps. The bytes are also decoded by Foxglove's OMG IDL reader in tests/bridge.
#include <gtest/gtest.h>

#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/ros2_joint_state.hpp"

namespace adaptarm {
namespace {

TEST(Ros2JointState, LayoutIsHeaderThenNamesThenThreeDoubleSequences) {
  ros2::JointState m;
  m.sec = 2;
  m.nanosec = 5;
  m.frame_id = "b";
  m.name = {"q1"};
  m.position = {1.0};
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(ros2::encode(m, bytes));
  const std::vector<std::uint8_t> expected = {
      0, 1, 0, 0,                 // CDR_LE
      2, 0, 0, 0, 5, 0, 0, 0,     // stamp.sec, stamp.nanosec
      2, 0, 0, 0, 'b', 0, 0, 0,   // frame_id "b" (+ pad to 4)
      1, 0, 0, 0,                 // name: 1 string
      3, 0, 0, 0, 'q', '1', 0, 0, // "q1" (+ pad to 4)
      1, 0, 0, 0,                 // position: 1 double, 8-aligned
      0, 0, 0, 0, 0, 0, 0xf0, 0x3f,
      0, 0, 0, 0,                 // velocity: empty
      0, 0, 0, 0};                // effort: empty
  EXPECT_EQ(bytes, expected);
  ros2::JointState back;
  ASSERT_TRUE(ros2::decode(bytes.data(), bytes.size(), back));
  EXPECT_EQ(back.sec, 2);
  EXPECT_EQ(back.nanosec, 5u);
  EXPECT_EQ(back.frame_id, "b");
  EXPECT_EQ(back.name, std::vector<std::string>{"q1"});
  EXPECT_EQ(back.position, std::vector<double>{1.0});
  EXPECT_TRUE(back.velocity.empty());
  // A NUL inside a name, its length and terminator intact: refused, as encode refuses it.
  bytes[28] = 0;  // "q1" becomes NUL, "1"
  EXPECT_FALSE(ros2::decode(bytes.data(), bytes.size(), back));
}

TEST(Ros2JointState, RefusesWhatExceedsTheCapsNamingTheField) {
  ros2::JointState m;
  m.name.assign(17, "j");
  std::vector<std::uint8_t> bytes;
  EXPECT_EQ(ros2::encode(m, bytes).message(), "JointState.name: 17 names exceed 16");
  m.name = {std::string(65, 'x')};
  EXPECT_NE(ros2::encode(m, bytes).message().find("longer than 64"), std::string::npos);
  const std::uint8_t truncated[] = {0, 1, 0, 0, 2, 0};
  ros2::JointState out;
  EXPECT_EQ(ros2::decode(truncated, sizeof truncated, out).message(), "JointState.header: truncated or too long at byte 4");
}

TEST(Ros2JointState, TopicNameIsAbsoluteWhateverThePrefix) {
  transport::TransportConfig config;
  config.topic_prefix = "lab7/";
  auto participant = transport::make_participant(config);
  EXPECT_EQ(participant->topic_name(ros2::kJointStatesTopic), "rt/joint_states");
  EXPECT_EQ(participant->topic_name("joint_state"), "lab7/joint_state");
}

}  // namespace
}  // namespace adaptarm
