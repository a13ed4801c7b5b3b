#pragma once
// The held-out campaign (`adaptarm campaign`, docs/control-law.md): every controller file on arms,
// friction levels, random trajectories and start states and plant backends nobody tuned on. Pure:
// a campaign configuration in, run configurations, scores and tables out; the CLI does the files.
#include <string>
#include <vector>

#include "adaptarm/config/campaign_config.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/tune.hpp"

namespace adaptarm::sim {

/// One case: an arm (index into CampaignConfig::arms), a friction level, a random draw, a plant.
/// The trajectory and start state of (arm, draw) are the same at every friction level and plant,
/// the friction of (arm, level, draw) — the plant's and the controllers' nominal — the same on every plant.
struct CampaignCase {
  int arm = 0;
  int friction = 0;
  int draw = 0;
  int plant = 0;
  std::string name;  ///< "kuka_iiwa14/uniform/07/rk4"
};

/// Every case, arm by arm, then friction level, draw and plant.
std::vector<CampaignCase> campaign_cases(const config::CampaignConfig& campaign);

/// The run of `c` with `controller_file`: the arm's robot file with the level's friction drawn per
/// joint (with nominal_friction_error: the plant's, robot.plant.friction, while robot.friction —
/// what the controllers are told — is it × (1 + u) per joint and component), a random sine per joint (amplitude, frequency within the velocity fraction of the joint's
/// limit, phase, offset around the middle of its range) and a start state off the reference, the
/// campaign's timing. Deterministic: depends on the seed and the case only (splitmix64 draws).
config::RunConfig campaign_run(const config::CampaignConfig& campaign, const CampaignCase& c,
                               const std::string& controller_file);

/// The runs' scores: results[k].cases[i] is controller k on case i.
struct CampaignResult {
  std::vector<CampaignCase> cases;
  std::vector<std::string> controller_names;  ///< the controller files' stems
  std::vector<TunePoint> results;
};

/// Builds and runs every controller on every case on `jobs` threads (results independent of jobs).
CampaignResult run_campaign(const config::CampaignConfig& campaign, int jobs, const TuneProgress& progress = {});

/// A run passes when it completed (no divergence, no e-stop) with worst-joint RMS e ≤ the pass bound.
bool campaign_pass(const config::CampaignConfig& campaign, const TuneScore& score);

/// One row per run: controller, arm, friction, draw, plant, worst-joint RMS e, its joint, peak |τ|, failure.
std::string campaign_csv(const config::CampaignConfig& campaign, const CampaignResult& result);
/// Per controller: runs, failures (did not complete or above the pass bound), median and max of the
/// worst-joint RMS e; then per arm × friction × plant: each controller's max worst-joint RMS e over
/// the draws and its largest peak |τ|.
std::string campaign_markdown(const config::CampaignConfig& campaign, const CampaignResult& result);

}  // namespace adaptarm::sim
