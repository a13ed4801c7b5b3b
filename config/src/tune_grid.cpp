#include "adaptarm/config/tune_grid.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "adaptarm/config/config_error.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// A key is a dotted path of plain names: "frame.K", "rbf_smc.mass.widths".
bool valid_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos) return false;
  for (char c : key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  }
  return true;
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  return parts;
}

// A value of a param: a number, a list of numbers (a per-joint gain) or true/false (a flag such as
// frame.gravity_feedforward). Anything else the controller loader would refuse too, but later and
// without naming the grid.
void check_value(const MapReader& r, const std::string& key, const YAML::Node& v, std::size_t i) {
  const auto is_number = [](const YAML::Node& n) {
    if (!n.IsScalar()) return false;
    std::istringstream is(n.Scalar());
    double d;
    is >> d;
    return !is.fail() && is.eof();
  };
  bool ok = is_number(v) || (v.IsScalar() && (v.Scalar() == "true" || v.Scalar() == "false"));
  if (v.IsSequence() && v.size() > 0) {
    ok = true;
    for (const auto& e : v) ok = ok && is_number(e);
  }
  if (!ok) {
    r.fail_value(key, "value " + std::to_string(i + 1) + ": expected a number, a list of numbers or true/false", flow_text(v));
  }
}

// node[parts[i]]…[parts.back()] = value, creating mappings on the way. Fresh handles at every
// level: assigning one yaml-cpp handle to another rebinds the node it referred to.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
              const std::string& where) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  const YAML::Node child = node[parts[i]];
  if (!child.IsDefined() || child.IsNull()) {
    node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  } else if (!child.IsMap()) {
    throw ConfigError(where + ": '" + parts[i] + "' is not a mapping in the controller file");
  }
  set_path(node[parts[i]], parts, i + 1, value, where);
}

}  // namespace

TuneGrid load_tune_grid(const std::string& path) {
  const YAML::Node doc = detail::load_yaml_file(path);
  MapReader r(doc, path, "");
  TuneGrid grid;
  grid.source_file = path;

  MapReader params = r.map("params");
  const YAML::Node params_node = doc["params"];
  std::set<std::string> keys;
  for (const auto& kv : params_node) {
    if (!kv.first.IsScalar()) params.fail("", "has a key that is not a plain name ('" + flow_text(kv.first) + "')");
    const std::string key = kv.first.Scalar();
    if (!valid_key(key)) params.fail(key, "expected a controller-file key like 'rbf_smc.gain_mass' (dotted names)");
    const YAML::Node values = params.raw(key);
    if (!values.IsSequence() || values.size() == 0) {
      params.fail_value(key, "expected a non-empty list of values", flow_text(values));
    }
    TuneParam p{key, {}};
    std::set<std::string> seen;
    for (std::size_t i = 0; i < values.size(); ++i) {
      check_value(params, key, values[i], i);
      const std::string text = flow_text(values[i]);
      if (!seen.insert(text).second) params.fail_value(key, "a value is listed twice", text);
      p.values.push_back(text);
    }
    keys.insert(key);
    grid.params.push_back(std::move(p));
  }
  if (grid.params.empty()) params.fail("", "expected at least one key to search");
  params.finish();

  if (auto ties = r.optional_map("same_as")) {
    for (const auto& kv : doc["same_as"]) {
      if (!kv.first.IsScalar()) ties->fail("", "has a key that is not a plain name ('" + flow_text(kv.first) + "')");
      const std::string key = kv.first.Scalar();
      if (!valid_key(key)) ties->fail(key, "expected a controller-file key like 'rbf_smc.gain_coriolis'");
      if (keys.count(key)) ties->fail(key, "is searched in params already: a key is either searched or tied");
      const std::string target = ties->string(key);
      bool known = false;
      for (const auto& p : grid.params) known = known || p.key == target;
      if (!known) ties->fail_value(key, "expected the name of a key under params", target);
      grid.ties.push_back({key, target});
      keys.insert(key);
    }
    ties->finish();
  }

  std::set<std::string> names;
  std::size_t index = 0;
  for (auto& h : r.list_or_empty("held_out")) {
    HeldOutCase c;
    if (h.has("run") && h.has("scenario")) h.fail("scenario", "a held-out case names a run or a scenario, not both");
    if (h.has("run")) c.run_file = h.resolve_path(h.string("run"));
    if (h.has("scenario")) c.scenario_file = h.resolve_path(h.string("scenario"));
    if (auto init = h.optional_map("initial")) {
      c.initial_q = init->numbers_or("q", {});
      c.initial_qd = init->numbers_or("qd", {});
      init->finish();
    }
    if (auto friction = h.optional_map("friction")) {  // the same on every joint
      plant::JointFriction f;
      f.coulomb = friction->number_or("coulomb", 0, Bound::NonNegative);
      f.viscous = friction->number_or("viscous", 0, Bound::NonNegative);
      friction->finish();
      c.friction.push_back(f);
    }
    c.nominal_friction_scale = h.number_or("nominal_friction_scale", 1, Bound::Positive);
    const std::string source = !c.run_file.empty() ? c.run_file : c.scenario_file;
    std::string fallback = "held_out_" + std::to_string(++index);
    if (!source.empty()) {
      const auto slash = source.find_last_of('/');
      fallback = source.substr(slash == std::string::npos ? 0 : slash + 1);
      if (const auto dot = fallback.rfind('.'); dot != std::string::npos) fallback.erase(dot);
    }
    c.name = h.string_or("name", fallback);
    if (source.empty() && c.initial_q.empty() && c.initial_qd.empty() && c.friction.empty() &&
        c.nominal_friction_scale == 1) {
      h.fail("", "a held-out case needs a run, a scenario, an initial state, a friction or a nominal_friction_scale");
    }
    if (!names.insert(c.name).second) h.fail_value("name", "two held-out cases have the same name", c.name);
    h.finish();
    grid.held_out.push_back(std::move(c));
  }
  if (auto rob = r.optional_map("robustness")) {
    grid.robustness.enabled = true;
    grid.robustness.held_out_limit = rob->number("held_out_limit", Bound::Positive);
    const YAML::Node margin = rob->has("margin") ? rob->raw("margin") : YAML::Node();
    if (margin.IsDefined() && !margin.IsSequence()) rob->fail_value("margin", "expected a list of keys under params", flow_text(margin));
    for (std::size_t i = 0; margin.IsDefined() && i < margin.size(); ++i) {
      const std::string key = margin[i].IsScalar() ? margin[i].Scalar() : flow_text(margin[i]);
      const auto param = std::find_if(grid.params.begin(), grid.params.end(), [&](const TuneParam& p) { return p.key == key; });
      if (param == grid.params.end()) rob->fail_value("margin", "expected the name of a key under params", key);
      for (const auto& v : param->values) {
        if (!YAML::Load(v).IsScalar() || !std::isfinite(YAML::Load(v).as<double>(NAN)))
          rob->fail_value("margin", "a margin param needs numeric values; " + key + " lists", v);
      }
      grid.robustness.margin.push_back(key);
    }
    rob->finish();
  }
  r.allow("description");
  r.finish();
  return grid;
}

std::vector<TuneCase> tune_cases(const TuneGrid& grid, const std::string& run_file,
                                 const std::vector<std::string>& extra_runs) {
  const auto stem = [](const std::string& path) {
    std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
    if (const auto dot = name.rfind('.'); dot != std::string::npos) name.erase(dot);
    return name;
  };
  std::vector<TuneCase> cases{{stem(run_file), run_file, "", {}, {}, {}, 1}};
  for (const auto& h : grid.held_out) {
    cases.push_back({h.name, h.run_file.empty() ? run_file : h.run_file, h.scenario_file, h.initial_q, h.initial_qd,
                     h.friction, h.nominal_friction_scale});
  }
  for (const auto& f : extra_runs) cases.push_back({stem(f), f, "", {}, {}, {}, 1});
  std::set<std::string> names;
  for (const auto& c : cases) {
    if (!names.insert(c.name).second) {
      throw ConfigError(grid.source_file + ": two tuning cases are named '" + c.name + "': give the held-out case a name");
    }
  }
  return cases;
}

RunConfig load_tune_run(const TuneCase& c, const std::string& point_controller_file) {
  // The case's run (arm, scenario, timing, its controller_overrides such as the paper's frame)
  // with the point's controller file, whose own keys — the grid's — win over the overrides.
  RunConfig run = load_run_config(c.run_file, {"", point_controller_file, c.scenario_file, true});
  run.source_file = c.run_file;
  if (!c.initial_q.empty() || !c.initial_qd.empty()) {
    ScenarioConfig s = run.scenario;
    if (!c.initial_q.empty()) s.initial_q = c.initial_q;
    if (!c.initial_qd.empty()) s.initial_qd = c.initial_qd;
    run.scenario = bind_scenario(s, run.robot.dof);
  }
  if (!c.friction.empty()) {  // the arm's friction replaced: the controller's arm figures follow it
    if (!run.robot.plant.friction.empty())  // which would the plant step: the case's, or the run's own?
      throw ConfigError(c.run_file + ": plant_friction, and a tune case replaces the arm's friction: give one of them");
    run.robot.friction.assign(static_cast<std::size_t>(run.robot.dof), c.friction.front());
  }
  if (c.nominal_friction_scale != 1) {  // the plant keeps its friction, the controllers get it scaled
    if (run.robot.plant.friction.empty()) set_plant_friction(run.robot, run.robot.friction);
    run.robot.friction = run.robot.plant.friction;
    for (auto& joint : run.robot.friction) {
      joint.coulomb *= c.nominal_friction_scale;
      joint.viscous *= c.nominal_friction_scale;
    }
  }
  if (!c.friction.empty() || c.nominal_friction_scale != 1) {  // the controller's arm figures follow
    run.controller.arm = {};
    run.controller = controller_for_robot(run.controller, run.robot, run.control_period);
  }
  return run;
}

std::size_t grid_size(const TuneGrid& grid) {
  std::size_t n = 1;
  for (const auto& p : grid.params) n *= p.values.size();
  return n;
}

std::vector<ControllerSetting> grid_point(const TuneGrid& grid, std::size_t index) {
  std::vector<ControllerSetting> out(grid.params.size());
  for (std::size_t i = grid.params.size(); i-- > 0;) {  // the last key varies fastest
    const auto& p = grid.params[i];
    out[i] = {p.key, p.values[index % p.values.size()]};
    index /= p.values.size();
  }
  for (const auto& t : grid.ties) {
    for (const auto& s : out) {
      if (s.key == t.same_as) {
        out.push_back({t.key, s.value});
        break;
      }
    }
  }
  return out;
}

std::string controller_yaml_with(const std::string& controller_file, const std::vector<ControllerSetting>& settings) {
  YAML::Node doc = detail::load_yaml_file(controller_file);
  if (!doc.IsMap()) throw ConfigError(controller_file + ": the document: expected a mapping");
  for (const auto& s : settings) {
    set_path(doc, split_key(s.key), 0, detail::load_yaml_string(s.value, s.key), controller_file + ": key '" + s.key + "'");
  }
  YAML::Emitter e;
  e << doc;
  return std::string(e.c_str()) + "\n";
}

}  // namespace adaptarm::config
