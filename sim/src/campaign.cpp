#include "adaptarm/sim/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/metrics/tables.hpp"

namespace adaptarm::sim {
namespace {

using metrics::csv_field;
using metrics::format_number;
using metrics::markdown_cell;

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// splitmix64: a stated, portable stream (std::uniform_real_distribution is implementation-defined).
class Draws {
 public:
  Draws(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t stream)
      : state_(seed ^ (a + 1) * 0x9E3779B97F4A7C15ull ^ (b + 1) * 0xC2B2AE3D27D4EB4Full ^ (stream + 1) * 0x165667B19E3779F9ull) {}
  double uniform(double low, double high) { return low + (high - low) * unit(); }
  double uniform(const config::CampaignRange& r) { return uniform(r.low, r.high); }
  double sign() { return unit() < 0.5 ? -1.0 : 1.0; }

 private:
  double unit() {  // [0, 1), 53 bits
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  std::uint64_t state_;
};

constexpr std::uint64_t kTrajectoryStream = 1, kFrictionStream = 2, kNominalFrictionStream = 3;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

std::vector<CampaignCase> campaign_cases(const config::CampaignConfig& campaign) {
  std::vector<CampaignCase> cases;
  for (int a = 0; a < static_cast<int>(campaign.arms.size()); ++a)
    for (int f = 0; f < static_cast<int>(campaign.friction.size()); ++f)
      for (int d = 0; d < campaign.cases_per_arm; ++d)
        for (int p = 0; p < static_cast<int>(campaign.plants.size()); ++p) {
          char draw[16];
          std::snprintf(draw, sizeof draw, "%02d", d + 1);
          cases.push_back({a, f, d, p,
                           stem(campaign.arms[a]) + "/" + campaign.friction[f].name + "/" + draw + "/" + campaign.plants[p]});
        }
  return cases;
}

config::RunConfig campaign_run(const config::CampaignConfig& campaign, const CampaignCase& c,
                               const std::string& controller_file) {
  config::RunConfig run;
  run.source_file = campaign.source_file;
  run.robot = config::load_robot_config(campaign.arms.at(c.arm));
  config::select_plant_backend(run.robot, campaign.plants.at(c.plant));
  const int n = run.robot.dof;
  const plant::JointLimits limits = config::make_arm_model(run.robot)->limits();

  const config::CampaignFriction& level = campaign.friction.at(c.friction);
  Draws friction(campaign.seed, c.arm, c.draw * 64 + c.friction, kFrictionStream);
  for (auto& joint : run.robot.friction) {
    joint = plant::JointFriction{};
    joint.coulomb = friction.uniform(level.coulomb);
    joint.viscous = friction.uniform(level.viscous);
  }
  // A real arm's friction is an estimate: the plant keeps the level's draw, the controllers are
  // told it off by a relative error, drawn from a stream of its own so the plant's draws stay.
  const config::CampaignRange& error = campaign.nominal_friction_error;
  if (error.low != 0 || error.high != 0) {
    std::vector<plant::JointFriction> stepped = run.robot.friction;
    Draws nominal(campaign.seed, c.arm, c.draw * 64 + c.friction, kNominalFrictionStream);
    for (auto& joint : run.robot.friction) {
      joint.coulomb *= 1 + nominal.uniform(error);
      joint.viscous *= 1 + nominal.uniform(error);
    }
    config::set_plant_friction(run.robot, std::move(stepped));
  }

  // A sine per joint around a posture inside the range, slow enough for the joint's velocity limit.
  config::ScenarioConfig s;
  s.name = c.name;
  s.source_file = campaign.source_file;
  s.duration = campaign.duration;
  s.metrics_window_start = campaign.window_start;
  s.trajectory.type = "sine";
  s.trajectory.amplitude.assign(n, 0);
  s.trajectory.omega.assign(n, 0);
  s.trajectory.phase.assign(n, 0);
  s.trajectory.offset.assign(n, 0);
  s.initial_q.assign(n, 0);
  s.initial_qd.assign(n, 0);
  Draws draw(campaign.seed, c.arm, c.draw, kTrajectoryStream);
  for (int j = 0; j < n; ++j) {
    const bool bounded = std::isfinite(limits.position_min[j]) && std::isfinite(limits.position_max[j]);
    const double mid = bounded ? 0.5 * (limits.position_min[j] + limits.position_max[j]) : 0.0;
    const double half = bounded ? 0.5 * (limits.position_max[j] - limits.position_min[j]) : 0.5 / campaign.offset_fraction;
    const double amplitude = std::min(draw.uniform(campaign.amplitude), 0.5 * half);
    double omega = draw.uniform(campaign.omega);
    const double speed = std::isfinite(limits.velocity[j]) ? campaign.velocity_fraction * limits.velocity[j] : INFINITY;
    if (amplitude * omega > speed) omega = speed / amplitude;
    const double phase = draw.uniform(0, 2 * M_PI);
    const double room = std::max(0.0, half - amplitude - campaign.start_error.high);
    const double offset = mid + std::min(campaign.offset_fraction * half, room) * draw.uniform(-1, 1);
    s.trajectory.amplitude[j] = amplitude;
    s.trajectory.omega[j] = omega;
    s.trajectory.phase[j] = phase;
    s.trajectory.offset[j] = offset;
    const double start_error = std::min(draw.uniform(campaign.start_error), campaign.start_error_time * limits.velocity[j]);
    s.initial_q[j] = offset + amplitude * std::sin(phase) + draw.sign() * start_error;
  }
  run.scenario = config::bind_scenario(s, n);
  run.control_period = campaign.control_period;
  run.plant_substep = campaign.plant_substep;
  run.controller_file = controller_file;
  run.controller = config::controller_for_robot(config::load_controller_config(controller_file, n), run.robot,
                                                campaign.control_period);
  return run;
}

CampaignResult run_campaign(const config::CampaignConfig& campaign, int jobs, const TuneProgress& progress) {
  CampaignResult out;
  out.cases = campaign_cases(campaign);
  std::vector<std::string> names;
  for (const auto& c : out.cases) names.push_back(c.name);
  std::vector<std::vector<config::RunConfig>> runs(campaign.controllers.size());
  for (std::size_t k = 0; k < campaign.controllers.size(); ++k) {
    out.controller_names.push_back(stem(campaign.controllers[k]));
    for (const auto& c : out.cases) runs[k].push_back(campaign_run(campaign, c, campaign.controllers[k]));
  }
  out.results = evaluate_grid(runs, names, jobs, progress);
  return out;
}

bool campaign_pass(const config::CampaignConfig& campaign, const TuneScore& score) {
  return !score.failed() && score.worst_rms_after <= campaign.pass_worst_rms;
}

std::string campaign_csv(const config::CampaignConfig& campaign, const CampaignResult& result) {
  std::ostringstream out;
  out << "controller,arm,friction,draw,plant,worst_rms_after_rad,worst_joint,peak_torque_nm,pass,failure\n";
  for (std::size_t k = 0; k < result.results.size(); ++k)
    for (std::size_t i = 0; i < result.cases.size(); ++i) {
      const CampaignCase& c = result.cases[i];
      const TuneScore& s = result.results[k].cases[i];
      out << csv_field(result.controller_names[k]) << ',' << csv_field(stem(campaign.arms[c.arm])) << ','
          << csv_field(campaign.friction[c.friction].name) << ',' << c.draw + 1 << ',' << campaign.plants[c.plant] << ','
          << (s.failed() ? "" : format_number(s.worst_rms_after)) << ',' << (s.failed() ? "" : std::to_string(s.worst_joint + 1))
          << ',' << (s.failed() ? "" : format_number(s.peak_torque)) << ',' << (campaign_pass(campaign, s) ? "yes" : "no")
          << ',' << csv_field(s.failure) << '\n';
    }
  return out.str();
}

std::string campaign_markdown(const config::CampaignConfig& campaign, const CampaignResult& result) {
  std::ostringstream out;
  out << "Worst-joint RMS e over t >= " << format_number(campaign.window_start) << " s of " << format_number(campaign.duration)
      << " s runs; a run fails when it diverges, is e-stopped or ends above " << format_number(campaign.pass_worst_rms)
      << " rad.\n\n| controller | runs | failed | did not complete | median [rad] | max [rad] |\n|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < result.results.size(); ++k) {
    std::vector<double> scores;
    int failed = 0, incomplete = 0;
    for (const TuneScore& s : result.results[k].cases) {
      failed += campaign_pass(campaign, s) ? 0 : 1;
      incomplete += s.failed() ? 1 : 0;
      if (!s.failed()) scores.push_back(s.worst_rms_after);
    }
    const double worst = scores.empty() ? NAN : *std::max_element(scores.begin(), scores.end());
    out << "| " << markdown_cell(result.controller_names[k]) << " | " << result.cases.size() << " | " << failed << " | "
        << incomplete << " | " << format_number(median(scores)) << " | " << format_number(worst) << " |\n";
  }
  // Per arm × friction × plant: each controller's max over the draws (worst-joint RMS e, peak |τ|).
  out << "\nPer arm, friction level and plant: max over the " << campaign.cases_per_arm
      << " draws of the worst-joint RMS e [mrad] / peak |τ| [N·m] (FAILED: a draw did not complete)\n\n| arm | friction | plant |";
  for (const auto& name : result.controller_names) out << ' ' << markdown_cell(name) << " |";
  out << "\n|---|---|---|";
  for (std::size_t k = 0; k < result.controller_names.size(); ++k) out << "---|";
  out << '\n';
  for (int a = 0; a < static_cast<int>(campaign.arms.size()); ++a)
    for (int f = 0; f < static_cast<int>(campaign.friction.size()); ++f)
      for (int p = 0; p < static_cast<int>(campaign.plants.size()); ++p) {
        out << "| " << stem(campaign.arms[a]) << " | " << campaign.friction[f].name << " | " << campaign.plants[p] << " |";
        for (std::size_t k = 0; k < result.results.size(); ++k) {
          double worst = 0, torque = 0;
          int incomplete = 0;
          for (std::size_t i = 0; i < result.cases.size(); ++i) {
            const CampaignCase& c = result.cases[i];
            if (c.arm != a || c.friction != f || c.plant != p) continue;
            const TuneScore& s = result.results[k].cases[i];
            if (s.failed()) {
              ++incomplete;
              continue;
            }
            worst = std::max(worst, s.worst_rms_after);
            torque = std::max(torque, s.peak_torque);
          }
          out << ' ' << (incomplete ? std::to_string(incomplete) + " FAILED, " : "") << format_number(1e3 * worst, "%.3g")
              << " / " << format_number(torque, "%.3g") << " |";
        }
        out << '\n';
      }
  return out.str();
}

}  // namespace adaptarm::sim
