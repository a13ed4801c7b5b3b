#include "adaptarm/nodes/ros2_joint_states.hpp"

#include <stdexcept>

namespace adaptarm::nodes {

Ros2JointStatePublisher::Ros2JointStatePublisher(transport::Participant& participant,
                                                 std::vector<std::string> joint_names, const stack::StackSettings& stack,
                                                 std::string frame_id) {
  message_.name = std::move(joint_names);
  message_.frame_id = std::move(frame_id);
  message_.position.assign(message_.name.size(), 0.0);
  message_.velocity = message_.effort = message_.position;
  if (auto s = ros2::encode(message_, bytes_); !s) throw std::invalid_argument("--ros2-joint-states: " + s.message());
  writer_ = participant.create_raw_publisher(std::string(ros2::kJointStatesTopic), std::string(ros2::kJointStateTypeName),
                                             stack::ros2_joint_states_qos(stack));
}

transport::Status Ros2JointStatePublisher::publish(std::uint64_t stamp_ns, const Eigen::VectorXd& q,
                                                   const Eigen::VectorXd& qd, const Eigen::VectorXd& tau) {
  message_.sec = static_cast<std::int32_t>(stamp_ns / 1000000000u);
  message_.nanosec = static_cast<std::uint32_t>(stamp_ns % 1000000000u);
  message_.position.assign(q.data(), q.data() + q.size());
  message_.velocity.assign(qd.data(), qd.data() + qd.size());
  message_.effort.assign(tau.data(), tau.data() + tau.size());
  if (auto s = ros2::encode(message_, bytes_); !s) return s;
  return writer_->publish(bytes_.data(), bytes_.size());
}

}  // namespace adaptarm::nodes
