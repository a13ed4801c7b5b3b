#pragma once
// A small, fully known recording of a 2-joint run, written through recorder::Recording exactly
// as the recorder process writes one.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/transport/messages.hpp"
#include "adaptarm/transport/qos.hpp"

namespace adaptarm::report::testing {

struct SyntheticRun {
  int steps = 200;
  double period = 0.01;                       ///< s, stack time per step
  std::uint64_t log_start_ns = 1'000'000'000;  ///< log time of step 0
  std::uint64_t log_step_ns = 2'000'000;       ///< log-time spacing of the steps (≠ period: wall time)
  std::string controller = "rbf_smc";
  int weight_sets = 3;  ///< ControllerStatus.weight_norms entries (0: a method without weights)
  std::string scenario = "synthetic";
  bool with_run_start = true;
  double announced_duration = 0;  ///< run_start Event value [s]; 0: none announced
  /// Realtime: stamps are CLOCK_MONOTONIC, origin + k · period ± jitter (step 0 exactly the
  /// origin); 0: lockstep stamps (k · period).
  std::uint64_t clock_origin_ns = 0;
  std::int64_t jitter_ns = 0;
  std::vector<int> unanswered;  ///< steps whose state no command/status answered
  int safe_from = -1, safe_to = -1;  ///< PlantTruth.safe_mode for steps [from, to)
  recorder::Compression compression = recorder::Compression::Zstd;
  std::uint64_t chunk_size = 1024 * 1024;
  /// Set: the channels carry the QoS a stack of this mode offers (as the recorder writes it);
  /// unset: no channel metadata (a file of an older recorder).
  std::optional<transport::ClockMode> recorded_mode;
  /// A recording of a build before Parameter.units: its schema (the IDL) lacks the field and its
  /// ParamEvents were written without it.
  bool before_parameter_units = false;
};

/// e_j(k) and τ_j(k) of the synthetic run (known closed forms, so tests can recompute metrics).
double synthetic_error(int joint, int step);
double synthetic_torque(int joint, int step);
/// The recorded s_j(k), robust term, ‖Ŵ_i‖(k) and V(k) (V > 0).
double synthetic_sliding(int joint, int step);
double synthetic_robust(int joint, int step);
double synthetic_weight_norm(int set, int step);
double synthetic_lyapunov(int step);
/// Stamp of step k: round(k · period · 1e9), plus origin and jitter in realtime.
std::uint64_t synthetic_stamp(const SyntheticRun& run, int step);

/// Writes `path`: per step a JointState, JointCommand, ControllerStatus, PlantTruth; a run_start
/// Event; the unsolicited ParamEvent (request 0), an accepted change at step 50, a refused one
/// at step 60; a sine disturbance (id d1) from step 80; an estop at step 100; deadline misses at steps 120, 130, 140 (one marker ×3); a
/// safe_mode_enter at step 150. Topics are "adaptarm/<suffix>".
void write_synthetic_recording(const std::string& path, const SyntheticRun& run = {});

/// A fresh empty directory under the test temp dir, named after the running test.
std::string fresh_test_dir();

}  // namespace adaptarm::report::testing
