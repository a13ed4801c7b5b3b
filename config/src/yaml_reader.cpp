#include "yaml_reader.hpp"

#include <filesystem>
#include <sstream>

namespace adaptarm::config::detail {
namespace {

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  std::ostringstream os;
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string bound_text(Bound b) {
  switch (b) {
    case Bound::Positive: return "a positive number";
    case Bound::PositiveOrInfinite: return "a positive number or .inf";
    case Bound::NonNegative: return "a non-negative number";
    case Bound::Any: break;
  }
  return "a finite number";
}

common::Constraint constraint_of(Bound b) {
  switch (b) {
    case Bound::Positive: return common::Constraint::Positive;
    case Bound::PositiveOrInfinite: return common::Constraint::PositiveOrInfinite;
    case Bound::NonNegative:
    case Bound::Any: break;
  }
  return common::Constraint::NonNegative;
}

Bound bound_of(common::Constraint c) {
  switch (c) {
    case common::Constraint::Positive: return Bound::Positive;
    case common::Constraint::PositiveOrInfinite: return Bound::PositiveOrInfinite;
    case common::Constraint::NonNegative: return Bound::NonNegative;
    case common::Constraint::Finite:
    case common::Constraint::Boolean:
    case common::Constraint::Trigger: break;
  }
  return Bound::Any;
}

}  // namespace

MapReader::MapReader(const YAML::Node& node, std::string file, std::string prefix)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    throw ConfigError(file_ + where(node_) + ": " +
                      (prefix_.empty() ? std::string("the document") : "key '" + prefix_ + "'") +
                      ": expected a mapping, got '" + scalar_text(node_) + "'");
  }
}

std::string MapReader::where(const YAML::Node& n) const {
  const auto mark = n.Mark();
  if (mark.line < 0) return "";
  return ":" + std::to_string(mark.line + 1);
}

std::string MapReader::path(const std::string& key) const {
  if (key.empty()) return prefix_;
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& problem) const {
  const YAML::Node n = has(key) ? node_[key] : node_;
  throw ConfigError(file_ + where(n) + ": key '" + path(key) + "': " + problem);
}

void MapReader::fail_value(const std::string& key, const std::string& problem,
                           const std::string& value) const {
  fail(key, problem + ", got '" + value + "'");
}

bool MapReader::has(const std::string& key) const {
  return node_[key].IsDefined() && !node_[key].IsNull();
}

void MapReader::allow(const std::string& key) { consumed_.insert(key); }

const YAML::Node& MapReader::require(const std::string& key) {
  consumed_.insert(key);
  if (!has(key)) fail(key, "is required but missing");
  scratch_ = node_[key];
  return scratch_;
}

double MapReader::to_number(const std::string& key, const YAML::Node& n, Bound bound) const {
  if (!n.IsScalar()) fail_value(key, "expected " + bound_text(bound), scalar_text(n));
  double v = 0;
  const std::string& s = n.Scalar();
  // yaml-cpp's as<double> accepts ".nan"/".inf"; we parse ourselves to reject junk like "3x".
  try {
    size_t used = 0;
    if (s == ".nan" || s == ".NaN" || s == ".NAN") {
      v = std::numeric_limits<double>::quiet_NaN();
    } else if (s == ".inf" || s == "+.inf" || s == ".Inf") {
      v = std::numeric_limits<double>::infinity();
    } else if (s == "-.inf" || s == "-.Inf") {
      v = -std::numeric_limits<double>::infinity();
    } else {
      v = std::stod(s, &used);
      if (used != s.size()) throw std::invalid_argument(s);
    }
  } catch (const std::exception&) {
    fail_value(key, "expected " + bound_text(bound), s);
  }
  const bool ok = bound == Bound::Any ? std::isfinite(v) : common::satisfies(constraint_of(bound), v);
  if (!ok) fail_value(key, "expected " + bound_text(bound), s);
  return v;
}

double MapReader::number(const std::string& key, Bound bound) {
  return to_number(key, require(key), bound);
}

double MapReader::number_or(const std::string& key, double fallback, Bound bound) {
  consumed_.insert(key);
  return has(key) ? to_number(key, node_[key], bound) : fallback;
}

int MapReader::integer(const std::string& key, int min_value) {
  const YAML::Node& n = require(key);
  const double v = to_number(key, n, Bound::Any);
  if (v != std::floor(v) || v < min_value || v > std::numeric_limits<int>::max()) {
    fail_value(key, "expected an integer >= " + std::to_string(min_value), scalar_text(n));
  }
  return static_cast<int>(v);
}

int MapReader::integer_or(const std::string& key, int fallback, int min_value) {
  consumed_.insert(key);
  return has(key) ? integer(key, min_value) : fallback;
}

bool MapReader::boolean_or(const std::string& key, bool fallback) {
  consumed_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
    fail_value(key, "expected true or false", scalar_text(n));
  }
  return b;
}

std::string MapReader::string(const std::string& key) {
  const YAML::Node& n = require(key);
  if (!n.IsScalar()) fail_value(key, "expected a string", scalar_text(n));
  return n.Scalar();
}

std::string MapReader::string_or(const std::string& key, const std::string& fallback) {
  consumed_.insert(key);
  return has(key) ? string(key) : fallback;
}

std::string MapReader::choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string v = string(key);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail_value(key, "expected one of {" + list + "}", v);
}

std::string MapReader::choice_or(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& choices) {
  consumed_.insert(key);
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<double> MapReader::numbers(const std::string& key, Bound bound,
                                       const std::vector<size_t>& sizes) {
  const YAML::Node n = require(key);
  std::vector<double> out;
  if (n.IsScalar()) {
    out.push_back(to_number(key, n, bound));
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      out.push_back(to_number(key + "[" + std::to_string(i) + "]", n[i], bound));
    }
  } else {
    fail_value(key, "expected a number or a list of numbers", scalar_text(n));
  }
  if (out.empty()) fail_value(key, "expected at least one value", scalar_text(n));
  if (!sizes.empty()) {
    bool ok = false;
    std::string allowed;
    for (size_t s : sizes) {
      ok = ok || out.size() == s;
      allowed += (allowed.empty() ? "" : " or ") + std::to_string(s);
    }
    if (!ok) {
      fail_value(key, "expected " + allowed + " values, got " + std::to_string(out.size()),
                 scalar_text(n));
    }
  }
  return out;
}

std::vector<double> MapReader::numbers_or(const std::string& key, std::vector<double> fallback,
                                          Bound bound, const std::vector<size_t>& sizes) {
  consumed_.insert(key);
  return has(key) ? numbers(key, bound, sizes) : fallback;
}

std::vector<std::vector<double>> MapReader::matrix(const std::string& key, Bound bound) {
  const YAML::Node n = require(key);
  if (!n.IsSequence()) fail_value(key, "expected a list of rows", scalar_text(n));
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string row_key = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsSequence()) fail_value(row_key, "expected a list of numbers", scalar_text(n[i]));
    std::vector<double> row;
    for (size_t j = 0; j < n[i].size(); ++j) {
      row.push_back(to_number(row_key + "[" + std::to_string(j) + "]", n[i][j], bound));
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      fail_value(row_key, "expected " + std::to_string(rows.front().size()) + " values like row 0",
                 scalar_text(n[i]));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

MapReader MapReader::map(const std::string& key) {
  return MapReader(require(key), file_, path(key));
}

std::optional<MapReader> MapReader::optional_map(const std::string& key) {
  consumed_.insert(key);
  if (!has(key)) return std::nullopt;
  return MapReader(node_[key], file_, path(key));
}

std::vector<MapReader> MapReader::list(const std::string& key) {
  const YAML::Node n = require(key);
  if (!n.IsSequence()) fail_value(key, "expected a list", scalar_text(n));
  std::vector<MapReader> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.emplace_back(n[i], file_, path(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<MapReader> MapReader::list_or_empty(const std::string& key) {
  consumed_.insert(key);
  return has(key) ? list(key) : std::vector<MapReader>{};
}

YAML::Node MapReader::raw(const std::string& key) { return require(key); }

void MapReader::finish() const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(file_ + where(kv.first) + ": " + (prefix_.empty() ? std::string("the document") : "key '" + prefix_ + "'") +
                        ": has a key that is not a plain name ('" + scalar_text(kv.first) + "')");
    }
    const std::string key = kv.first.Scalar();
    if (!consumed_.count(key)) {
      throw ConfigError(file_ + where(kv.first) + ": key '" + path(key) +
                        "': unknown key (misspelt, or not valid here)");
    }
  }
}

std::string MapReader::resolve_path(const std::string& relative) const {
  namespace fs = std::filesystem;
  const fs::path p(relative);
  if (p.is_absolute()) return p.string();
  return (fs::path(file_).parent_path() / p).lexically_normal().string();
}

namespace {
// `load()`, its failures as a ConfigError naming `name` (and the line of a syntax error).
template <class Load>
YAML::Node parse_yaml(const std::string& name, Load load) {
  try {
    return load();
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": cannot read YAML: " + e.what());
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(name + ": cannot read: " + e.what());
  }
}
}  // namespace

void read_parameter(MapReader& r, const common::ParameterSpec& spec, double& value, std::size_t /*dof*/) {
  value = r.number_or(spec.name, value, bound_of(spec.constraint));
}

void read_parameter(MapReader& r, const common::ParameterSpec& spec, bool& value, std::size_t /*dof*/) {
  value = r.boolean_or(spec.name, value);
}

void read_parameter(MapReader& r, const common::ParameterSpec& spec, std::vector<double>& value, std::size_t dof) {
  value = r.numbers_or(spec.name, value, bound_of(spec.constraint), {1, dof});
}

void read_parameter(MapReader& r, const common::ParameterSpec& spec, SafeMode& value, std::size_t /*dof*/) {
  value = safe_mode_from_string(r.choice_or(spec.name, std::string(to_string(value)), {"hold", "damping"}));
}

YAML::Node load_yaml_file(const std::string& path) {
  // The non-throwing status(): a path the OS refuses to look up (a name too long, no permission
  // on a directory, a loop of links) is a ConfigError naming the path and the reason, not a
  // std::filesystem_error escaping the loader.
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) throw ConfigError(path + ": file not found");
  if (error) throw ConfigError(path + ": cannot open: " + error.message());
  if (status.type() != std::filesystem::file_type::regular) throw ConfigError(path + ": not a regular file");
  return parse_yaml(path, [&] { return YAML::LoadFile(path); });
}

YAML::Node load_yaml_string(const std::string& text, const std::string& name) {
  return parse_yaml(name, [&] { return YAML::Load(text); });
}

}  // namespace adaptarm::config::detail
