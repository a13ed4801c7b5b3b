#include "adaptarm/config/scenario_config.hpp"

#include <Eigen/Core>

#include "adaptarm/config/config_error.hpp"
#include "disturbance_reader.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

TrajectoryConfig read_trajectory(MapReader r) {
  TrajectoryConfig t;
  t.type = r.choice_or("type", "sine", {"sine", "minimum_jerk"});
  if (t.type == "sine") {
    t.amplitude = r.numbers_or("amplitude", t.amplitude);
    t.omega = r.numbers_or("omega", t.omega, Bound::NonNegative);
    t.phase = r.numbers_or("phase", t.phase);
    t.offset = r.numbers_or("offset", t.offset);
  } else {
    t.waypoints = r.matrix("waypoints");
    if (t.waypoints.size() < 2) r.fail("waypoints", "a minimum-jerk trajectory needs at least 2 waypoints");
    t.durations = r.numbers("durations", Bound::Positive, {t.waypoints.size() - 1});
  }
  r.finish();
  return t;
}

// Broadcast a size-1 list to n, or check it has n entries.
std::vector<double> sized(const std::vector<double>& v, int n, const std::string& file, const std::string& key) {
  if (v.size() == 1) return std::vector<double>(static_cast<size_t>(n), v[0]);
  if (v.size() != static_cast<size_t>(n)) {
    throw ConfigError(file + ": key '" + key + "': expected 1 or " + std::to_string(n) +
                      " values for this arm, got " + std::to_string(v.size()));
  }
  return v;
}

void read_scenario(MapReader& r, ScenarioConfig& s) {
  s.name = r.string("name");
  s.duration = r.number("duration", Bound::Positive);
  if (auto init = r.optional_map("initial")) {
    s.initial_q = init->numbers_or("q", {});
    s.initial_qd = init->numbers_or("qd", {});
    init->finish();
  }
  if (auto t = r.optional_map("trajectory")) s.trajectory = read_trajectory(std::move(*t));
  for (auto& d : r.list_or_empty("disturbances")) s.disturbances.push_back(detail::read_disturbance(d, 0));
  for (auto& p : r.list_or_empty("payloads")) {
    PayloadEvent e;
    e.at = p.number("at", Bound::NonNegative);
    e.link = p.integer("link", 0);
    e.mass_kg = p.number("mass", Bound::NonNegative);
    p.finish();
    s.payloads.push_back(e);
  }
  for (auto& f : r.list_or_empty("faults")) {
    FaultEvent e;
    const std::string kind = f.choice("kind", {"drop_commands", "delay_commands", "freeze_state"});
    e.kind = kind == "drop_commands"    ? FaultEvent::Kind::DropCommands
             : kind == "delay_commands" ? FaultEvent::Kind::DelayCommands
                                        : FaultEvent::Kind::FreezeState;
    e.at = f.number("at", Bound::NonNegative);
    e.duration = f.number("duration", Bound::Positive);
    e.delay_s = e.kind == FaultEvent::Kind::DelayCommands ? f.number("delay", Bound::Positive) : 0.0;
    f.finish();
    s.faults.push_back(e);
  }
  if (auto m = r.optional_map("metrics")) {
    s.metrics_window_start = m->number_or("window_start", s.metrics_window_start, Bound::NonNegative);
    m->finish();
  }
}

}  // namespace

ScenarioConfig load_scenario_config(const std::string& path) {
  return detail::read_config_file<ScenarioConfig>(path, read_scenario);
}

ScenarioConfig bind_scenario(const ScenarioConfig& in, int dof) {
  ScenarioConfig s = in;
  const std::string& f = s.source_file;
  s.initial_q = s.initial_q.empty() ? std::vector<double>(dof, 0.0) : sized(s.initial_q, dof, f, "initial.q");
  s.initial_qd = s.initial_qd.empty() ? std::vector<double>(dof, 0.0) : sized(s.initial_qd, dof, f, "initial.qd");
  if (s.trajectory.type == "sine") {
    s.trajectory.amplitude = sized(s.trajectory.amplitude, dof, f, "trajectory.amplitude");
    s.trajectory.omega = sized(s.trajectory.omega, dof, f, "trajectory.omega");
    s.trajectory.phase = sized(s.trajectory.phase, dof, f, "trajectory.phase");
    s.trajectory.offset = sized(s.trajectory.offset, dof, f, "trajectory.offset");
  } else {
    for (size_t i = 0; i < s.trajectory.waypoints.size(); ++i) {
      s.trajectory.waypoints[i] =
          sized(s.trajectory.waypoints[i], dof, f, "trajectory.waypoints[" + std::to_string(i) + "]");
    }
  }
  for (size_t i = 0; i < s.disturbances.size(); ++i) {
    auto& d = s.disturbances[i];
    const std::vector<double> a(d.amplitude.data(), d.amplitude.data() + d.amplitude.size());
    const auto b = sized(a, dof, f, "disturbances[" + std::to_string(i) + "].amplitude");
    d.amplitude = Eigen::Map<const Eigen::VectorXd>(b.data(), dof);
  }
  for (size_t i = 0; i < s.payloads.size(); ++i) {
    if (s.payloads[i].link >= dof) {
      throw ConfigError(f + ": key 'payloads[" + std::to_string(i) + "].link': expected a link index in [0, " +
                        std::to_string(dof - 1) + "], got '" + std::to_string(s.payloads[i].link) + "'");
    }
  }
  return s;
}

std::unique_ptr<controller::Trajectory> make_trajectory(const TrajectoryConfig& t, int dof) {
  auto vec = [dof](const std::vector<double>& v) {
    return v.size() == 1 ? Eigen::VectorXd::Constant(dof, v[0])
                         : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  if (t.type == "sine") {
    return std::make_unique<controller::SineTrajectory>(vec(t.amplitude), vec(t.omega), vec(t.phase), vec(t.offset));
  }
  std::vector<Eigen::VectorXd> waypoints;
  for (const auto& w : t.waypoints) waypoints.push_back(vec(w));
  return std::make_unique<controller::MinimumJerkTrajectory>(std::move(waypoints), t.durations);
}

}  // namespace adaptarm::config
