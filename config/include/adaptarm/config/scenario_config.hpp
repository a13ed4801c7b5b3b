#pragma once
// An experiment as a timeline: config/scenarios/*.yaml. The same file drives `adaptarm sim` and
// the supervisor of a distributed run, so both see the same events at the same step.
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/controller/trajectory.hpp"
#include "adaptarm/plant/disturbance.hpp"

namespace adaptarm::config {

struct TrajectoryConfig {
  std::string type = "sine";                       ///< "sine" | "minimum_jerk"
  std::vector<double> amplitude{0.5}, omega{1.0}, phase{0.0}, offset{0.0};  ///< sine, size 1 or n
  std::vector<std::vector<double>> waypoints;      ///< minimum_jerk, each size n
  std::vector<double> durations;                   ///< minimum_jerk, one per segment [s]
};

/// Extra point mass on a link from time `at` on (0-based link index, SPEC "link 2" = index 1).
struct PayloadEvent {
  double at = 0;
  int link = 0;
  double mass_kg = 0;
};

/// Fault injection (supervisor, SPEC §8) on [at, at + duration).
struct FaultEvent {
  enum class Kind { DropCommands, DelayCommands, FreezeState };
  Kind kind = Kind::DropCommands;
  double at = 0;
  double duration = 0;
  double delay_s = 0;  ///< DelayCommands only
};

struct ScenarioConfig {
  std::string name;
  std::string source_file;
  double duration = 10.0;             ///< run end [s]
  std::vector<double> initial_q;      ///< empty: zeros
  std::vector<double> initial_qd;     ///< empty: zeros
  TrajectoryConfig trajectory;
  std::vector<plant::DisturbanceProfile> disturbances;  ///< active on [start, end)
  std::vector<PayloadEvent> payloads;
  std::vector<FaultEvent> faults;
  double metrics_window_start = 5.0;  ///< the "after t0" window of the metrics table [s]
};

ScenarioConfig load_scenario_config(const std::string& path);
/// The scenario for an arm of `dof` joints: size-1 amplitudes and initial states broadcast, every
/// size and link index checked; throws ConfigError naming the scenario file and key.
ScenarioConfig bind_scenario(const ScenarioConfig& scenario, int dof);
std::unique_ptr<controller::Trajectory> make_trajectory(const TrajectoryConfig& config, int dof);

}  // namespace adaptarm::config
