#pragma once
// The arm's state as ROS 2's /joint_states (opt-in, --ros2-joint-states): DDS topic
// rt/joint_states, type sensor_msgs::msg::dds_::JointState_, so ros2 topic echo / rviz2 on the
// same domain see the arm (QoS: ros2_joint_states_qos). Separate from the stack's own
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
                          const StackSettings& stack, std::string frame_id = "base_link");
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

/// ROS 2's default publisher QoS (reliable, volatile, keep-last 10).
transport::QosProfile ros2_default_qos();

/// The rt/joint_states writer's QoS. Realtime: ROS 2's defaults (joint_state_broadcaster's).
/// Lockstep: like the stack's recorded per-step topics (reliable, transient-local, keep-last
/// kLockstepHistoryDepth): steps come faster than real time, so keep-last 10 could not repair a
/// sample a reader lost, and a reader whose side of discovery completed a moment after the
/// writer's (the plant starts on the writer's match) would miss the first steps. A
/// transient-local reader (`adaptarm bridge --reliable`, `ros2 bag record` with a durability
/// override) gets every step from step 0; a default (volatile) ROS 2 subscriber matches as well
/// and sees the run from when its side matched.
transport::QosProfile ros2_joint_states_qos(const StackSettings& stack);

}  // namespace adaptarm::nodes
