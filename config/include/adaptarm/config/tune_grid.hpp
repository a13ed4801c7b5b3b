#pragma once
// Grid files for `adaptarm tune` (config/tune/*.yaml): which controller-file keys to search and on
// which values, plus optional held-out cases. The format:
//
//   params:                        # controller-file key (dotted path) → the values to try
//     rbf_smc.gain_mass: [1, 10, 100]
//     rbf_smc.leakage: [0, 0.01]
//   same_as:                       # optional: keys that take another param's value at every point
//     rbf_smc.gain_coriolis: rbf_smc.gain_mass
//   held_out:                      # optional: cases reported beside the tuning score, never ranked on
//     - { run: ../runs/paper_payload.yaml }                # another run file (its arm, scenario, timing)
//     - { scenario: ../scenarios/paper_heldout.yaml }      # another scenario on the tuning run's arm
//     - { name: start_off, initial: { q: [0.3, -0.2] } }   # the tuning scenario from another start state
//     - { name: uniform_friction, friction: { coulomb: 0.25, viscous: 0.3 } }  # every joint's friction replaced
//     - { name: underestimated, friction: { coulomb: 0.25, viscous: 0.3 }, nominal_friction_scale: 0.5 }
//                                  # ... and the controllers told it × 0.5 (the plant keeps it)
//   robustness:                    # optional: the pass a point must survive to be the winner
//     held_out_limit: 0.05         # a held-out case passes when it completes with worst RMS e ≤ this [rad]
//     margin: [rbf_smc.gain_mass]  # ... and the next larger value of each of these params passes too
//
// The grid is the Cartesian product of `params` in file order (the last key varies fastest).
#include <string>
#include <vector>

#include "adaptarm/config/run_config.hpp"


namespace adaptarm::config {

/// One searched key and its values, each value as YAML flow text ("500", "[20, 20, 10]").
struct TuneParam {
  std::string key;
  std::vector<std::string> values;
};

/// A key that copies another param's value at every point.
struct TuneTie {
  std::string key;
  std::string same_as;
};

/// A held-out case: `run` or `scenario` (absolute paths; both empty = the tuning scenario), with
/// an optional start state replacing the scenario's.
struct HeldOutCase {
  std::string name;
  std::string run_file, scenario_file;
  std::vector<double> initial_q, initial_qd;
  std::vector<plant::JointFriction> friction;  ///< empty: the robot's; else one for every joint
  /// The controllers' nominal friction = the plant's × this (a real arm's friction is an
  /// estimate; the campaign's nominal_friction_error, fixed here); 1: told exactly.
  double nominal_friction_scale = 1;
};

/// The robustness pass (SPEC protocol: no default next to its divergence point). A point passes
/// when every case completes and every held-out case's worst RMS e is ≤ held_out_limit; it is
/// robust when it passes and so does the point with the next larger value of each margin param
/// (a point at the top of such a list has no known margin: not robust). Robust points rank first.
struct TuneRobustness {
  bool enabled = false;
  double held_out_limit = 0;           ///< [rad]
  std::vector<std::string> margin;     ///< keys under params, numeric lists
};

struct TuneGrid {
  std::string source_file;
  std::vector<TuneParam> params;
  std::vector<TuneTie> ties;
  std::vector<HeldOutCase> held_out;
  TuneRobustness robustness;
};

/// A controller-file key set to a YAML value (flow text).
struct ControllerSetting {
  std::string key;
  std::string value;
};

/// One case every grid point runs on: a run file's arm, scenario and timing, optionally with
/// another scenario or start state. The first case of a tuning is the one it ranks on.
struct TuneCase {
  std::string name;
  std::string run_file;
  std::string scenario_file;                  ///< empty: the run's
  std::vector<double> initial_q, initial_qd;  ///< empty: the scenario's
  std::vector<plant::JointFriction> friction;  ///< empty: the robot's; else one for every joint
  double nominal_friction_scale = 1;          ///< HeldOutCase::nominal_friction_scale
};

/// The cases of tuning `run_file` on `grid`: the run itself (named after the file), the grid's
/// held-out cases, then `extra_runs`. Names are unique (ConfigError otherwise).
std::vector<TuneCase> tune_cases(const TuneGrid& grid, const std::string& run_file,
                                 const std::vector<std::string>& extra_runs);

/// The run of `tuning_case` with `point_controller_file` (a file controller_yaml_with wrote) as
/// its controller: what `adaptarm sim` runs for that case with `--controller` that file.
RunConfig load_tune_run(const TuneCase& tuning_case, const std::string& point_controller_file);

/// Loads and checks the grid's form (every list non-empty, no key twice, ties name a param);
/// errors name the file, the key and the value. Whether a key exists in the controller file's
/// schema and a value is allowed is the strict controller loader's verdict on each point's file.
TuneGrid load_tune_grid(const std::string& path);

/// The settings of point `index` (0 ≤ index < grid_size) in the order documented above, ties included.
std::vector<ControllerSetting> grid_point(const TuneGrid& grid, std::size_t index);
std::size_t grid_size(const TuneGrid& grid);

/// The YAML text of `controller_file` with `settings` applied (each dotted key created or
/// replaced). The result is what the strict loader then checks.
std::string controller_yaml_with(const std::string& controller_file, const std::vector<ControllerSetting>& settings);

}  // namespace adaptarm::config
