#include "adaptarm/config/campaign_config.hpp"

#include <set>

#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

// [low, high] with 0 ≤ low ≤ high.
CampaignRange read_range(MapReader& r, const std::string& key, CampaignRange fallback) {
  if (!r.has(key)) return fallback;
  const std::vector<double> v = r.numbers(key, Bound::NonNegative, {2});
  if (v[0] > v[1]) r.fail_value(key, "expected [low, high] with low <= high", std::to_string(v[0]) + ", " + std::to_string(v[1]));
  return {v[0], v[1]};
}

std::vector<std::string> read_paths(MapReader& r, const std::string& key) {
  const YAML::Node list = r.raw(key);
  if (!list.IsSequence() || list.size() == 0) r.fail(key, "expected a non-empty list of files");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& item : list) {
    if (!item.IsScalar()) r.fail(key, "expected file names");
    const std::string path = r.resolve_path(item.Scalar());
    if (!seen.insert(path).second) r.fail_value(key, "a file is listed twice", item.Scalar());
    out.push_back(path);
  }
  return out;
}

}  // namespace

const std::vector<std::string>& campaign_plants() {
  static const std::vector<std::string> plants{"rk4", "mujoco"};  // select_plant_backend
  return plants;
}

CampaignConfig load_campaign_config(const std::string& path) {
  MapReader r(detail::load_yaml_file(path), path, "");
  CampaignConfig c;
  c.source_file = path;
  c.seed = static_cast<std::uint64_t>(r.integer_or("seed", static_cast<int>(c.seed), 0));
  c.cases_per_arm = r.integer_or("cases_per_arm", c.cases_per_arm, 1);
  c.duration = r.number_or("duration", c.duration, Bound::Positive);
  c.window_start = r.number_or("window_start", c.window_start, Bound::NonNegative);
  if (c.window_start >= c.duration)
    r.fail_value("window_start", "must be below duration " + std::to_string(c.duration), std::to_string(c.window_start));
  c.control_period = r.number_or("control_period", c.control_period, Bound::Positive);
  c.plant_substep = r.number_or("plant_substep", c.plant_substep, Bound::Positive);
  if (r.has("plants")) {
    c.plants.clear();
    for (const auto& p : r.raw("plants")) {
      const std::string name = p.IsScalar() ? p.Scalar() : "";
      bool known = false;
      for (const auto& k : campaign_plants()) known = known || k == name;
      std::string list;
      for (const auto& k : campaign_plants()) list += (list.empty() ? "" : ", ") + k;
      if (!known) r.fail_value("plants", "expected plant backends of this build (" + list + ")", name);
      c.plants.push_back(name);
    }
    if (c.plants.empty()) r.fail("plants", "expected at least one plant backend");
  }
  c.arms = read_paths(r, "arms");
  c.controllers = read_paths(r, "controllers");
  std::set<std::string> names;
  for (auto& f : r.list("friction")) {
    CampaignFriction level;
    level.name = f.string("name");
    if (!names.insert(level.name).second) f.fail_value("name", "two friction levels have the same name", level.name);
    level.coulomb = read_range(f, "coulomb", {});
    level.viscous = read_range(f, "viscous", {});
    f.finish();
    c.friction.push_back(level);
  }
  if (c.friction.empty()) r.fail("friction", "expected at least one friction level");
  if (r.has("nominal_friction_error")) {  // relative: (1 + u) > 0 keeps every nominal a friction
    const std::vector<double> e = r.numbers("nominal_friction_error", Bound::Any, {2});
    const std::string value = std::to_string(e[0]) + ", " + std::to_string(e[1]);
    if (!(e[0] > -1)) r.fail_value("nominal_friction_error", "expected [low, high] with low > -1", value);
    if (e[0] > e[1]) r.fail_value("nominal_friction_error", "expected [low, high] with low <= high", value);
    c.nominal_friction_error = {e[0], e[1]};
  }
  if (auto t = r.optional_map("trajectory")) {
    c.amplitude = read_range(*t, "amplitude", c.amplitude);
    c.omega = read_range(*t, "omega", c.omega);
    if (!(c.omega.low > 0)) t->fail_value("omega", "expected frequencies > 0", std::to_string(c.omega.low));
    c.velocity_fraction = t->number_or("velocity_fraction", c.velocity_fraction, Bound::Positive);
    c.offset_fraction = t->number_or("offset_fraction", c.offset_fraction, Bound::NonNegative);
    c.start_error = read_range(*t, "start_error", c.start_error);
    c.start_error_time = t->number_or("start_error_time", c.start_error_time, Bound::Positive);
    t->finish();
  }
  if (auto p = r.optional_map("pass")) {
    c.pass_worst_rms = p->number("worst_rms", Bound::Positive);
    p->finish();
  }
  r.allow("description");
  r.finish();
  return c;
}

}  // namespace adaptarm::config
