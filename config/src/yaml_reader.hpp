#pragma once
// Strict, schema-checked reading of one YAML mapping (internal to adaptarm_config: yaml-cpp never
// appears in a public header). Every accessor records the key it consumed; finish() rejects any key
// that was not consumed, so a typo is an error instead of a silently ignored setting.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/config/arm_parameters.hpp"
#include "adaptarm/config/config_error.hpp"

namespace adaptarm::config::detail {

/// What a number must satisfy, checked after parsing: any finite number, or a parameter
/// constraint (common::satisfies decides, as for the validation and the live registry).
enum class Bound { Any, Positive, PositiveOrInfinite, NonNegative };

class MapReader {
 public:
  /// `node` must be a mapping; `file` is shown in errors; `prefix` is the dotted path of node.
  MapReader(const YAML::Node& node, std::string file, std::string prefix);

  bool has(const std::string& key) const;
  /// Marks an optional key as known without reading it (for keys handled elsewhere).
  void allow(const std::string& key);

  double number(const std::string& key, Bound bound = Bound::Any) ;
  double number_or(const std::string& key, double fallback, Bound bound = Bound::Any);
  int integer(const std::string& key, int min_value = std::numeric_limits<int>::min());
  int integer_or(const std::string& key, int fallback, int min_value = std::numeric_limits<int>::min());
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  /// One of `choices`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& choices);
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices);
  /// A scalar (broadcast later) or a sequence of numbers; `sizes` lists the allowed lengths
  /// (empty: any length >= 1).
  std::vector<double> numbers(const std::string& key, Bound bound = Bound::Any,
                              const std::vector<size_t>& sizes = {});
  std::vector<double> numbers_or(const std::string& key, std::vector<double> fallback,
                                 Bound bound = Bound::Any, const std::vector<size_t>& sizes = {});
  std::vector<std::vector<double>> matrix(const std::string& key, Bound bound = Bound::Any);

  MapReader map(const std::string& key);
  std::optional<MapReader> optional_map(const std::string& key);
  /// Each element of a sequence of mappings.
  std::vector<MapReader> list(const std::string& key);
  std::vector<MapReader> list_or_empty(const std::string& key);
  YAML::Node raw(const std::string& key);

  /// Throws ConfigError for the first key present in the file but never consumed.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  [[noreturn]] void fail_value(const std::string& key, const std::string& problem,
                               const std::string& value) const;
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const;
  /// Resolves a path written in this file relative to the file's directory.
  std::string resolve_path(const std::string& relative) const;

 private:
  const YAML::Node& require(const std::string& key);
  double to_number(const std::string& key, const YAML::Node& n, Bound bound) const;
  std::string where(const YAML::Node& n) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> consumed_;
  mutable YAML::Node scratch_;
};

/// The YAML half of a parameter table walk (adaptarm/common/parameters.hpp): reads the key
/// spec.name into `value` if present (a per-joint one as 1 or `dof` numbers), checked against
/// spec.constraint; the value stays the default otherwise.
void read_parameter(MapReader& r, const common::ParameterSpec& spec, double& value, std::size_t dof);
void read_parameter(MapReader& r, const common::ParameterSpec& spec, bool& value, std::size_t dof);
void read_parameter(MapReader& r, const common::ParameterSpec& spec, std::vector<double>& value, std::size_t dof);
/// The arm node's safe_mode flag: "hold" or "damping" in YAML (the words `adaptarm plant` takes).
void read_parameter(MapReader& r, const common::ParameterSpec& spec, SafeMode& value, std::size_t dof);

/// Loads a YAML file whose top level is a mapping; parse errors name the file and line.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node load_yaml_string(const std::string& text, const std::string& name);

/// Reads the config file `path` into a Config: `read(reader, config)` fills it from the file's
/// top-level mapping, every key of which must be read (finish()); Config::source_file names the file.
template <class Config, class Read>
Config read_config_file(const std::string& path, Read&& read) {
  MapReader r(load_yaml_file(path), path, "");
  Config config;
  config.source_file = path;
  read(r, config);
  r.finish();
  return config;
}

}  // namespace adaptarm::config::detail
