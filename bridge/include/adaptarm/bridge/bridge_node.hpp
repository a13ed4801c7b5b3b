#pragma once
// adaptarm bridge (SPEC §12): the running stack served over the Foxglove WebSocket protocol.
// Every stack topic is advertised with its omgidl schema and cdr encoding; a topic's DDS reader
// exists only while some client subscribes to it, and its samples go to the clients as received
// (raw CDR, encapsulation header included) through per-client queues that drop the oldest frame
// when a client falls behind. Parameters (get/set/subscribe) go to the stack's targets over
// param_request/param_event (ParameterBridge). With the arm's frames, also `<prefix>tf`
// (foxglove.FrameTransforms of each joint_state, KDL forward kinematics of the URDF) and
// `<prefix>robot_description` (the URDF, sent once on subscription), and the URDF's meshes
// through the assets capability. Plain HTTP GETs on the same port get the live page (web/).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "adaptarm/frames/arm_frames.hpp"
#include "adaptarm/stack/settings.hpp"
#include "adaptarm/transport/participant.hpp"

namespace adaptarm::bridge {

struct BridgeNodeConfig {
  std::string address = "127.0.0.1";  ///< loopback unless asked: the bridge can retune the arm
  std::uint16_t port = 8765;          ///< 0: any free port (logged, and port())
  std::size_t client_queue = 4096;    ///< frames per client before the oldest is dropped
  double param_timeout_s = 10;        ///< a set nobody answered within this gets an error status
  /// Read the topics reliably (every sample, as the recorder does: in lockstep also
  /// transient-local, so a client subscribing mid-run first gets the writer's kept history)
  /// instead of best-effort. A reliable reader that falls behind makes the stack's writers repair
  /// for it, which slows a lockstep loop; best-effort never does, and a viewer misses a sample
  /// now and then.
  bool reliable = false;
  /// Also advertise ROS 2's rt/joint_states (the plant's --ros2-joint-states), with the
  /// sensor_msgs/JointState IDL of idl/ros2_joint_state.idl as its schema.
  bool ros2_joint_states = false;
  /// The arm (from --run/--robot): advertises tf and robot_description; none without it.
  std::shared_ptr<const frames::ArmFrames> frames;
  std::string urdf_dir;  ///< where the description's relative mesh paths are (fetchAsset)
  /// The live page's files (index.html, app.js, app.css), served to plain HTTP GETs on the same
  /// port; empty: none (a GET is answered 404, saying so).
  std::string web_root;
  stack::StackSettings stack;
  std::string name = "bridge";
};

struct BridgeStats {
  std::uint64_t clients = 0;    ///< connections accepted so far
  std::uint64_t received = 0;   ///< DDS samples taken in for subscribed channels
  std::uint64_t forwarded = 0;  ///< frames handed to a client's socket
  std::uint64_t dropped = 0;    ///< frames dropped from full client queues
};

class BridgeNode {
 public:
  /// Listens at once; throws std::runtime_error if the address/port cannot be bound.
  BridgeNode(BridgeNodeConfig config, transport::Participant& participant);
  ~BridgeNode();
  std::uint16_t port() const;
  /// Serves until `stop`; returns the exit code.
  int run(const std::atomic<bool>& stop);
  BridgeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::bridge
