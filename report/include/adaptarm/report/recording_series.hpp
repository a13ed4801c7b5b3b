#pragma once
// A recording decoded into the time series of one run, on stack time: what `adaptarm report`
// computes its metrics and draws its figures from.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "adaptarm/metrics/run_metrics.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/transport/messages.hpp"

namespace adaptarm::report {

/// A recording that cannot be turned into a report; the message names the file and the problem.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Every message of the report's topics, decoded, in log-time order. Channels are recognised by
/// their schema name (adaptarm::msg::<Type>), so any topic prefix works.
struct DecodedRecording {
  std::string source;  ///< the file path (for errors and names)
  /// Empty for an indexed read; for a recovered file how far it was readable and why not further.
  std::string recovery_note;
  std::vector<msg::JointState> joint_states;
  std::vector<msg::JointCommand> joint_commands;
  std::vector<msg::ControllerStatus> controller_statuses;
  std::vector<msg::PlantTruth> plant_truths;
  std::vector<msg::ParamEvent> param_events;
  std::vector<msg::Disturbance> disturbances;
  std::vector<msg::Event> events;
};

/// Decodes the recording; throws ReportError naming the file, topic and log time of a message
/// that does not decode, or the McapError of a corrupt chunk.
DecodedRecording decode_recording(const recorder::McapReader& reader, const std::string& source);
/// Opens `path` (indexed, else recovered) and decodes it; throws ReportError naming the path.
DecodedRecording load_recording(const std::string& path);

/// One control step: the state the controller answered, its status and its command.
struct StepSample {
  double t = 0;            ///< stack time of the state [s]
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;   ///< JointState.seq (= ControllerStatus/JointCommand.state_seq)
  std::vector<double> q;   ///< measured [rad]; NaN when the state was not recorded
  std::vector<double> q_desired, error;  ///< [rad]
  std::vector<double> tau;               ///< commanded [N·m]
  double m_hat_norm = 0, c_hat_norm = 0, g_hat_norm = 0;  ///< NaN when the method has none
  std::vector<double> s, robust;      ///< sliding variable [rad/s], robust term [N·m] (ControllerStatus)
  std::vector<double> weight_norms;   ///< ‖Ŵ_i‖_F per weight set; empty for PD / computed torque
  double lyapunov = 0;                ///< V of paper eq 20
};

struct TruthSample {
  double t = 0;
  double m_norm = 0, c_norm = 0, g_norm = 0;
};

enum class MarkerKind { kParamChange, kDisturbance, kEstop, kEstopClear, kSafeModeEnter, kSafeModeExit, kDeadlineMissed, kInvalidState };

/// A vertical line with a label on the figures.
struct Marker {
  double t = 0;  ///< stack time [s]
  MarkerKind kind = MarkerKind::kParamChange;
  std::string label;
};

/// Periods the arm was not under control, shaded on the figures: states no command answered
/// (realtime: the controller or the link missed them), and periods the plant was in safe mode.
enum class IntervalKind { kUnanswered, kSafeMode };
struct Interval {
  double from = 0, to = 0;  ///< stack time [s], to ≥ from + one period
  IntervalKind kind = IntervalKind::kUnanswered;
  std::uint64_t periods = 0;
};

/// How the stamps of a recording run: simulated time (lockstep, stamp = seq · period) or
/// CLOCK_MONOTONIC (realtime), counted from the stamp step 0 had.
enum class StackClock { kSimulated, kMonotonic };

struct RunSeries {
  std::string name;        ///< file stem: names the figures
  std::string controller;  ///< ControllerStatus.controller
  std::string scenario;    ///< the run_start Event's detail, else the file stem
  int dof = 0;
  double sample_period = 0;  ///< s, from the state stamps; 0 when fewer than two steps tell it
  /// s; the run_start Event's value (the scenario duration), 0 if not recorded. Steps at or past
  /// it are left out: the plant's final state is answered but that command is never applied,
  /// and `adaptarm sim` runs round(duration / period) steps.
  double duration = 0;
  std::vector<StepSample> steps;   ///< by seq; one per state that has both status and command
  std::vector<TruthSample> truth;  ///< by stamp
  std::vector<Marker> markers;     ///< by time
  /// Statuses without a command of the same state_seq (not in `steps`); 0 for a complete lockstep recording.
  std::uint64_t unmatched_statuses = 0;
  StackClock clock = StackClock::kSimulated;
  /// The stamp of step 0 [ns] (realtime: extrapolated when it was not recorded); t = (stamp − it) / 1e9.
  std::int64_t origin_ns = 0;
  /// Distinct joint_state seqs recorded before the run's end, and those no command answered.
  std::uint64_t states = 0, unanswered_states = 0;
  /// Seqs missing between the first and last recorded state (the recorder or the link lost them).
  std::uint64_t state_gaps = 0;
  std::uint64_t safe_mode_periods = 0;  ///< PlantTruth.safe_mode set
  std::vector<Interval> intervals;      ///< by time
  /// Why the run failed (SPEC §11), from its first e-stop or invalid-state Event; empty if neither.
  /// A run of fewer than two steps has failed too (it has no sample period, so no metrics).
  std::string failure;
  bool has_sample_period() const { return sample_period > 0; }
};

/// Pairs statuses and commands by state_seq (first of each, so re-sent commands count once),
/// adds q from the JointState of that seq, the truth, the markers and the intervals. Time is
/// stack time either way: a realtime recording's CLOCK_MONOTONIC stamps are counted from step 0.
/// Throws ReportError if the recording has no controller_status/joint_command pair or joint
/// counts disagree. A recording of fewer than two steps with distinct stamps (an e-stop at the
/// first step) is a failed run without a sample period: its steps and failure only, no
/// truth, markers or intervals.
RunSeries build_series(const DecodedRecording& recording);

/// Accepted ParamEvents with request_id ≠ 0 (at the stamp of applied_at_seq), scheduled
/// disturbances, payloads and faults (at their start_s), and the estop,
/// safe-mode, deadline-missed and invalid-state Events. Deadline misses repeat once per deadline
/// while a peer is silent: a run of them within 1 s is one marker "deadline missed ×N".
/// Stamps are taken relative to `origin_ns` (RunSeries::origin_ns).
std::vector<Marker> extract_markers(const DecodedRecording& recording, double sample_period, std::int64_t origin_ns = 0);

/// "realtime recording: 10001 states, 3 unanswered (2 runs), 0 in safe mode, 0 lost" — the
/// summary `adaptarm report` prints per run; empty for a complete lockstep recording.
std::string describe_control_gaps(const RunSeries& series);

/// The metrics `adaptarm sim` computes (metrics::MetricsAccumulator), from e = status.error and
/// τ = command.tau per step, at series.sample_period; window_start in s. failure = series.failure.
/// Without a sample period every figure (and sample_period) is NaN: the failed row is still listed.
metrics::RunMetrics compute_metrics(const RunSeries& series, double window_start);

}  // namespace adaptarm::report
