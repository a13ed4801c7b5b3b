#include "adaptarm/config/stack_config.hpp"

#include <set>

#include "adaptarm/config/config_error.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::MapReader;

const std::set<std::string> kSharedFlags = {"run", "dds", "domain", "prefix", "partition", "mode", "period",
                                            "log-level", "lockstep-deadline", "vendor-config"};

std::map<std::string, std::string> read_string_map(MapReader& parent, const std::string& key) {
  std::map<std::string, std::string> out;
  if (!parent.has(key)) {
    parent.allow(key);
    return out;
  }
  const YAML::Node n = parent.raw(key);
  if (!n.IsMap()) parent.fail(key, "expected a mapping of NAME: value");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) parent.fail(key, "expected NAME: value entries with plain names");
    if (!kv.second.IsScalar()) parent.fail(key + "." + kv.first.Scalar(), "expected a scalar value");
    out[kv.first.Scalar()] = kv.second.Scalar();
  }
  return out;
}

void read_stack(MapReader& r, StackConfig& s) {
  s.name = r.string("name");
  s.environment = read_string_map(r, "environment");
  s.defaults = read_string_map(r, "defaults");
  for (auto& [key, value] : s.defaults) {
    if (!kSharedFlags.count(key)) {
      r.fail_value("defaults." + key, "not a flag every process takes (run, dds, domain, prefix, partition, mode, "
                   "period, log-level, lockstep-deadline, vendor-config)", value);
    }
    if (key == "run" || key == "vendor-config") value = r.resolve_path(value);
  }
  std::set<std::string> names;
  for (auto& p : r.list("processes")) {
    StackProcess proc;
    proc.name = p.string("name");
    if (!names.insert(proc.name).second) p.fail_value("name", "duplicate process name", proc.name);
    proc.verb = p.string("verb");
    if (p.has("args")) {
      const YAML::Node a = p.raw("args");
      if (!a.IsSequence()) p.fail("args", "expected a list of strings");
      for (const auto& x : a) {
        if (!x.IsScalar()) p.fail("args", "expected a list of strings");
        proc.args.push_back(x.Scalar());
      }
    } else {
      p.allow("args");
    }
    proc.env = read_string_map(p, "env");
    proc.ends_run = p.boolean_or("ends_run", false);
    p.finish();
    s.processes.push_back(std::move(proc));
  }
  if (s.processes.empty()) r.fail("processes", "a stack needs at least one process");
}

}  // namespace

StackConfig load_stack_config(const std::string& path) {
  return detail::read_config_file<StackConfig>(path, read_stack);
}

}  // namespace adaptarm::config
