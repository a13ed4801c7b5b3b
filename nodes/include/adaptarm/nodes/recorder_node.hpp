#pragma once
// The recorder process (SPEC §6): every topic through raw-bytes subscriptions into MCAP, no
// decode/re-encode; publish and receive times; per-topic sequence gaps; stops after run_end.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/frames/arm_frames.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"
#include "adaptarm/recorder/recording.hpp"

namespace adaptarm::nodes {

struct RecorderNodeConfig {
  std::string path;                 ///< the .mcap file to write
  std::vector<std::string> topics;  ///< suffixes to record; empty = all eight
  recorder::RecordingOptions options;
  stack::StackSettings stack;
  /// Attached and written as the "adaptarm.run" metadata when the file is created.
  recorder::RunDescription run;
  /// The arm (the run's robot): also records `<prefix>robot_description` (its URDF, once) and
  /// `<prefix>tf` (foxglove.FrameTransforms of each recorded joint_state), for Foxglove's 3D panel.
  std::shared_ptr<const frames::ArmFrames> frames;
  /// tf for a state at most this often in stack time [s]; 0: every state (a lockstep re-send of
  /// a state gets none: it is the same state).
  double frames_period_s = 0;
  bool stop_on_run_end = true;
  std::string name = "recorder";
};

class RecorderNode {
 public:
  RecorderNode(RecorderNodeConfig config, transport::Participant& participant);
  ~RecorderNode();
  int run(const std::atomic<bool>& stop);
  recorder::RecordingStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::nodes
