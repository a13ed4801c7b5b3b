#pragma once
// The QoS of each stack topic in a stack's clock mode: SPEC §4's defaults with the stack's
// overlays (lockstep deadline and depth, what the recorder and the loop's own readers use).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adaptarm/stack/settings.hpp"
#include "adaptarm/transport/qos.hpp"

namespace adaptarm::stack {

/// History depth of the per-step topics' writers in lockstep: a few seconds of lockstep steps
/// of slack for a descheduled recorder (a reliable keep-last writer can repair only what it keeps).
inline constexpr int kLockstepHistoryDepth = 16384;

/// The QoS of `topic` in this stack: SPEC §4 defaults, with the lockstep deadline on the loop
/// topics and the telemetry topics reliable in lockstep, so a recording of a deterministic run
/// is complete.
transport::QosProfile stack_qos(std::string_view topic, const StackSettings& stack);

/// For the writers of the four per-step topics (joint_state, joint_command, controller_status,
/// plant_truth) and the recorder's readers of them: in lockstep also transient-local, so a
/// recorder whose reader matched a moment after the writer still gets the run from step 0
/// (volatile readers — controller, plant, supervisor — never get old samples).
transport::QosProfile recorded_qos(std::string_view topic, const StackSettings& stack);

/// For the loop's own readers of joint_state (controller) and joint_command (plant): in lockstep
/// best-effort (matching the reliable writers), because the loop repairs a lost sample itself —
/// the plant re-sends an unanswered state, the controller answers it with its cached command,
/// both deduplicated by seq — in about a millisecond, where a reliable reader would hold every
/// later sample back until the middleware's heartbeat/NACK cycle repaired the gap (tens to
/// hundreds of ms per lost packet on a lossy link). Recorder and supervisor stay reliable.
transport::QosProfile loop_reader_qos(std::string_view topic, const StackSettings& stack);

/// The topic suffixes of SPEC §4 with their IDL type names ("joint_state" → "JointState"): what
/// a recorder records, a replayer replays and the bridge offers.
const std::vector<std::pair<std::string, std::string>>& recordable_topics();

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

}  // namespace adaptarm::stack
