#pragma once
// The arm's state as ROS 2's /joint_states (opt-in, --ros2-joint-states): DDS topic
// rt/joint_states, type sensor_msgs::msg::dds_::JointState_, so ros2 topic echo / rviz2 on the
// same domain see the arm (QoS: stack::ros2_joint_states_qos). Separate from the stack's own
// joint_state, which keeps its name, type and QoS.
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/ros2_joint_state.hpp"

namespace adaptarm::nodes {

class Ros2JointStatePublisher {
 public:
  /// `joint_names`: ArmModel::joint_names() (the URDF's). Throws std::invalid_argument for more
  /// than 16 joints or a name the ROS 2 cap refuses.
  Ros2JointStatePublisher(transport::Participant& participant, std::vector<std::string> joint_names,
                          const stack::StackSettings& stack, std::string frame_id = "base_link");
  /// header.stamp = stamp_ns (the stack clock), position q, velocity q̇, effort τ.
  transport::Status publish(std::uint64_t stamp_ns, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                            const Eigen::VectorXd& tau);
  int matched_count() const { return writer_->matched_count(); }
  /// Flush before exit: unacknowledged samples (the run's last states) die with the writer.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return writer_->wait_for_acknowledgments(timeout); }

 private:
  ros2::JointState message_;
  std::vector<std::uint8_t> bytes_;
  std::unique_ptr<transport::RawPublisher> writer_;
};

}  // namespace adaptarm::nodes
