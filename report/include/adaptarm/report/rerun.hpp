#pragma once
// `adaptarm sim --from REC.mcap [--controller C.yaml]`: the recorded run's configuration, rebuilt
// from the recording's attachments and run metadata, re-run in process; compared with the
// recording step by step (a lockstep recording must be reproduced bit for bit) and in a metrics
// table beside the recorded one (re-run or what-if with another controller).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/metrics/run_metrics.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::report {

struct RecordedRun {
  config::RunConfig run;           ///< loaded from the extracted files
  recorder::KeyValueMap metadata;  ///< the "adaptarm.run" record
  std::string mode;                ///< "lockstep" | "realtime" (metadata "mode")
  std::string recorded_controller_file;  ///< attachment name of the recorded controller
  /// The run's `extends:` chain as re-run: attachment names (the run file first), and files taken
  /// from the run directory for levels an older recording lacks ("<name> (from --run-dir)").
  std::vector<std::string> run_chain;
  /// Those of run_chain whose controller_overrides the re-run applied, base first.
  std::vector<std::string> controller_overrides_from;
};

/// Writes the recording's run attachments under `dir` (created; attachment names are relative
/// paths, one that leaves `dir` is refused) and loads the run from them as the processes loaded
/// it: the run file's `extends:` chain (its controller_overrides, applied to any controller),
/// robot, controller and scenario, with the recorded control period and plant substep. A
/// non-empty `controller_file` replaces the recorded controller (a what-if, under the same
/// overrides). A level of the chain the recording lacks (recorded before chains were attached)
/// is taken from `run_dir` by file name; without it, throws ReportError naming the missing file
/// and how to supply it rather than re-running something else. Throws ReportError naming
/// `source` and what is missing (a recording made without the run files, by an older recorder or
/// without --run).
RecordedRun load_recorded_run(const recorder::McapReader& reader, const std::string& source, const std::string& dir,
                              const std::string& controller_file = "", const std::string& run_dir = "");

/// What an in-process run computed at one step (what the processes would have published).
struct RerunStep {
  std::vector<double> q, qd;                       ///< the state answered (JointState)
  std::vector<double> e, s, robust, weight_norms;  ///< ControllerStatus
  double lyapunov = 0;
  std::vector<double> tau;                         ///< JointCommand
};

/// run_closed_loop() of `run`, keeping every step (and showing each to `observe`, if given).
sim::RunResult rerun(const config::RunConfig& run, std::vector<RerunStep>& steps,
                     const std::function<void(const sim::StepView&)>& observe = {});

/// A recording against a re-run, step by step, every value compared bit for bit.
struct RerunComparison {
  std::uint64_t rerun_steps = 0;     ///< steps of the re-run (round(duration / period))
  std::uint64_t recorded_steps = 0;  ///< of those, steps with a recorded state, status and command
  std::uint64_t identical = 0;       ///< of those, steps equal in q, q̇, e, s, robust, ‖Ŵ‖, V and τ
  /// Recorded steps at or past the run's end: the plant's final state is answered, never applied.
  std::uint64_t past_end = 0;
  std::string first_difference;      ///< "step 123: tau[1] recorded … re-run …"; empty if none
  /// Every step of the re-run recorded and equal.
  bool bit_identical() const { return rerun_steps > 0 && identical == rerun_steps; }
};

RerunComparison compare_with_recording(const DecodedRecording& recording, const std::vector<RerunStep>& steps);

/// A markdown table, a row per metric and joint: recorded | re-run (or what-if) | difference.
std::string side_by_side(const metrics::RunMetrics& recorded, const metrics::RunMetrics& rerun,
                         const std::string& rerun_label);

}  // namespace adaptarm::report
