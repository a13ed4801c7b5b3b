#pragma once
// Held-out campaign files (config/campaign/*.yaml, `adaptarm campaign`): arms nobody tuned on,
// friction levels, random trajectories and start states (fixed seed), plant backends, the
// controller files to compare. The format:
//
//   seed: 19                        # the random cases depend only on it (and the arm's index)
//   cases_per_arm: 20
//   duration: 7.0                   # simulated seconds per run
//   window_start: 5.0               # metrics over t >= this [s]
//   control_period: 0.001
//   plant_substep: 0.0001
//   plants: [rk4, mujoco]           # plant backends (robot file `plant: backend`), each case on every one
//   arms: [../robots/public/kuka_iiwa14.yaml, ...]          # robot files (friction replaced)
//   controllers: [../controllers/rbf_smc.yaml, ...]
//   friction:                       # levels: each case draws the plant's per joint in [low, high]
//     - { name: low, coulomb: [0.01, 0.03], viscous: [0.005, 0.05] }
//     - { name: uniform, coulomb: [0.2, 0.3], viscous: [0.1, 0.5] }
//   nominal_friction_error: [-0.5, 0.5]  # optional: the controllers' nominal friction (the robot
//                                   # file's) = the plant's × (1 + u), u in [low, high] per joint and
//                                   # component (Coulomb, viscous), low > -1; absent: the plant's exactly
//   trajectory:                     # per joint: q_d = offset + A sin(ω t + phase)
//     amplitude: [0.1, 0.3]         # [rad]
//     omega: [0.5, 1.5]             # [rad/s], lowered where A ω exceeds velocity_fraction × limit
//     velocity_fraction: 0.25
//     offset_fraction: 0.3          # offset within the joint's mid ± this × half range (±0.5 rad unbounded)
//     start_error: [0.01, 0.05]     # |q(0) − q_d(0)| per joint [rad], random sign; q̇(0) = 0,
//     start_error_time: 0.016       # ... and ≤ this × the joint's velocity limit [s]
//   pass: { worst_rms: 0.05 }       # a run passes when it completes with worst-joint RMS e ≤ this
#include <cstdint>
#include <string>
#include <vector>

namespace adaptarm::config {

struct CampaignRange {
  double low = 0, high = 0;
};

struct CampaignFriction {
  std::string name;
  CampaignRange coulomb, viscous;  ///< [N·m], [N·m·s/rad]
};

struct CampaignConfig {
  std::string source_file;
  std::uint64_t seed = 19;
  int cases_per_arm = 20;
  double duration = 7.0, window_start = 5.0;
  double control_period = 1e-3, plant_substep = 1e-4;
  std::vector<std::string> plants{"rk4"};
  std::vector<std::string> arms;         ///< robot files, absolute
  std::vector<std::string> controllers;  ///< controller files, absolute
  std::vector<CampaignFriction> friction;
  /// The controllers' nominal friction = the plant's × (1 + u), u ~ U(low, high) per joint and per
  /// component, from its own random stream (the plant's draws do not move); {0, 0}: the plant's.
  CampaignRange nominal_friction_error;
  CampaignRange amplitude{0.1, 0.3}, omega{0.5, 1.5}, start_error{0.01, 0.05};
  /// |e(0)| ≤ start_error_time × the joint's velocity limit: the frame turns a start error into
  /// |ė| ≈ Λ|e(0)| (Λ = 25 1/s derived at 1 kHz), so 0.016 s keeps that at 40 % of the limit.
  double start_error_time = 0.016;
  double velocity_fraction = 0.25, offset_fraction = 0.3;
  double pass_worst_rms = 0.05;  ///< [rad]
};

/// Loads and checks a campaign file (paths relative to it); ConfigError names file, key, value.
CampaignConfig load_campaign_config(const std::string& path);

/// The plant backends a campaign can name: "rk4" (the model through KDL, RK4) and "mujoco".
const std::vector<std::string>& campaign_plants();

}  // namespace adaptarm::config
