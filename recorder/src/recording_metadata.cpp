#include "adaptarm/recorder/recording_metadata.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/recorder/build_info.hpp"

namespace adaptarm::recorder {
namespace {

namespace fs = std::filesystem;
using transport::QosProfile;

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "' to attach it to the recording");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::string media_type_of(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".yaml" || ext == ".yml") return "application/yaml";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  return "application/octet-stream";
}

[[noreturn]] void bad(const std::string& key, const std::string& value, const std::string& expected) {
  throw std::invalid_argument("channel metadata '" + key + "' = '" + value + "': expected " + expected);
}

/// `text` read by `parse` (std::stoi, std::stod…) when it is a number from its first to its last
/// character; nullopt otherwise ("12x", "", out of range).
template <class T, class Parse>
std::optional<T> whole_number(const std::string& text, Parse parse) {
  std::size_t used = 0;
  try {
    const T value = parse(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

recorder::KeyValueMap channel_metadata(const QosProfile& offered, const std::string& dds_type) {
  recorder::KeyValueMap m;
  m[kDdsTypeKey] = dds_type;
  m[kQosReliabilityKey] = offered.reliability == QosProfile::Reliability::kReliable ? "reliable" : "best_effort";
  m[kQosDurabilityKey] = offered.durability == QosProfile::Durability::kTransientLocal ? "transient_local" : "volatile";
  m[kQosHistoryKey] = offered.history == QosProfile::History::kKeepAll ? "keep_all" : "keep_last";
  m[kQosDepthKey] = std::to_string(offered.depth);
  if (offered.deadline_s) m[kQosDeadlineKey] = number(*offered.deadline_s);
  return m;
}

std::optional<QosProfile> offered_qos_of(const recorder::KeyValueMap& metadata) {
  const auto get = [&](const char* key) -> const std::string* {
    const auto it = metadata.find(key);
    return it == metadata.end() ? nullptr : &it->second;
  };
  const std::string* reliability = get(kQosReliabilityKey);
  if (reliability == nullptr) return std::nullopt;
  QosProfile qos;
  if (*reliability == "reliable") qos.reliability = QosProfile::Reliability::kReliable;
  else if (*reliability == "best_effort") qos.reliability = QosProfile::Reliability::kBestEffort;
  else bad(kQosReliabilityKey, *reliability, "reliable or best_effort");
  if (const std::string* v = get(kQosDurabilityKey)) {
    if (*v == "volatile") qos.durability = QosProfile::Durability::kVolatile;
    else if (*v == "transient_local") qos.durability = QosProfile::Durability::kTransientLocal;
    else bad(kQosDurabilityKey, *v, "volatile or transient_local");
  }
  if (const std::string* v = get(kQosHistoryKey)) {
    if (*v == "keep_last") qos.history = QosProfile::History::kKeepLast;
    else if (*v == "keep_all") qos.history = QosProfile::History::kKeepAll;
    else bad(kQosHistoryKey, *v, "keep_last or keep_all");
  }
  if (const std::string* v = get(kQosDepthKey)) {
    const std::optional<int> depth = whole_number<int>(*v, [](const std::string& t, std::size_t* used) {
      return std::stoi(t, used);
    });
    if (!depth || *depth < 1) bad(kQosDepthKey, *v, "an integer >= 1");
    qos.depth = *depth;
  }
  if (const std::string* v = get(kQosDeadlineKey)) {
    const std::optional<double> deadline = whole_number<double>(*v, [](const std::string& t, std::size_t* used) {
      return std::stod(t, used);
    });
    if (!deadline || !(*deadline > 0) || !std::isfinite(*deadline)) bad(kQosDeadlineKey, *v, "seconds > 0");
    qos.deadline_s = *deadline;
  }
  return qos;
}

std::string run_chain_key(const char* prefix, std::size_t level) {
  return std::string(prefix) + ".run." + std::to_string(level);
}

RunDescription describe_run(const RunFiles& files, const recorder::KeyValueMap& settings) {
  RunDescription d;
  d.metadata = settings;
  d.metadata["adaptarm_version"] = recorder::adaptarm_version();
  d.metadata["git_describe"] = recorder::adaptarm_git_describe();
  const auto attach_as = [&](const std::string& role, const std::string& path, const std::string& name,
                              const std::string& file_key, const std::string& path_key) {
    d.files.push_back({role, name, media_type_of(path), read_bytes(path)});
    d.metadata[file_key] = name;
    d.metadata[path_key] = fs::absolute(path).lexically_normal().string();
  };
  const auto attach = [&](const std::string& role, const std::string& path, const std::string& name) {
    attach_as(role, path, name, "file." + role, "path." + role);
  };
  const auto by_name = [](const std::string& role, const std::string& path) {
    return role + "/" + fs::path(path).filename().string();
  };
  if (!files.run.empty()) {
    attach("run", files.run, by_name("run", files.run));
    std::string folder = "run/";
    for (std::size_t k = 0; k < files.run_extends.size(); ++k) {
      folder += "extends/";  // one folder per level: names stay unique whatever the files are called
      const std::string& path = files.run_extends[k];
      attach_as("run", path, folder + fs::path(path).filename().string(), run_chain_key("file", k + 1),
                run_chain_key("path", k + 1));
    }
  }
  if (!files.robot.empty()) {
    attach("robot", files.robot, by_name("robot", files.robot));
    const config::RobotConfig robot = config::load_robot_config(files.robot);
    if (!robot.urdf_file.empty()) {
      const fs::path relative = fs::path(robot.urdf_file).lexically_relative(fs::path(files.robot).parent_path());
      attach("urdf", robot.urdf_file, "robot/" + (relative.empty() ? fs::path(robot.urdf_file).filename() : relative).string());
    }
  }
  if (!files.controller.empty()) attach("controller", files.controller, by_name("controller", files.controller));
  if (!files.scenario.empty()) attach("scenario", files.scenario, by_name("scenario", files.scenario));
  return d;
}

}  // namespace adaptarm::recorder
