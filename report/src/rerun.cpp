#include "adaptarm/report/rerun.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

double number_or(const recorder::KeyValueMap& m, const std::string& key, double fallback, const std::string& source) {
  const auto it = m.find(key);
  if (it == m.end()) return fallback;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used == it->second.size() && std::isfinite(v) && v > 0) return v;
  } catch (const std::exception&) {
  }
  throw ReportError(source + ": run metadata '" + key + "' = '" + it->second + "': expected a number > 0");
}

/// First differing element of two vectors compared bit for bit (==), or "" if equal.
std::string difference(const char* name, const std::vector<double>& recorded, const std::vector<double>& rerun) {
  if (recorded.size() != rerun.size()) {
    return std::string(name) + " has " + std::to_string(recorded.size()) + " values recorded, " +
           std::to_string(rerun.size()) + " re-run";
  }
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    if (!(recorded[i] == rerun[i]) && !(std::isnan(recorded[i]) && std::isnan(rerun[i]))) {
      return std::string(name) + "[" + std::to_string(i) + "] recorded " + exact(recorded[i]) + ", re-run " +
             exact(rerun[i]);
    }
  }
  return "";
}

}  // namespace

RecordedRun load_recorded_run(const recorder::McapReader& reader, const std::string& source, const std::string& dir,
                              const std::string& controller_file, const std::string& run_dir) {
  const recorder::Metadata* meta = nullptr;
  for (const recorder::Metadata& m : reader.metadata()) {
    if (m.name == recorder::kRunMetadataName) meta = &m;
  }
  if (meta == nullptr) {
    throw ReportError(source + ": no '" + std::string(recorder::kRunMetadataName) +
                      "' metadata: the recording does not describe its run (recorded by an older adaptarm?)");
  }
  RecordedRun out;
  out.metadata = meta->metadata;
  out.mode = meta->metadata.count("mode") ? meta->metadata.at("mode") : "";
  const auto value_of = [&](const std::string& key) {
    const auto it = meta->metadata.find(key);
    return it == meta->metadata.end() ? std::string() : it->second;
  };
  const fs::path root = fs::absolute(dir).lexically_normal();
  fs::create_directories(root);
  // Writes attachment `name` (named by metadata entry `key`) under root; its path.
  const auto extract = [&](const std::string& name, const std::string& key) {
    const recorder::Attachment* attachment = reader.attachment(name);
    if (attachment == nullptr) {
      throw ReportError(source + ": the run metadata names attachment '" + name + "' (" + key +
                        ") but the recording has no such attachment");
    }
    const fs::path target = (root / name).lexically_normal();
    const std::string relative = target.lexically_relative(root).string();
    if (relative.empty() || relative.rfind("..", 0) == 0) {
      throw ReportError(source + ": attachment name '" + name + "' leaves the extraction directory");
    }
    fs::create_directories(target.parent_path());
    std::ofstream file(target, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(attachment->data.data()), static_cast<std::streamsize>(attachment->data.size()));
    if (!file) throw ReportError("cannot write " + target.string());
    return target.string();
  };
  std::map<std::string, std::string> extracted;  // role -> path
  for (const char* role : recorder::kRunFileRoles) {
    const std::string name = value_of(std::string("file.") + role);
    if (!name.empty()) extracted[role] = extract(name, std::string("file.") + role);
  }
  for (const char* role : {"robot", "controller", "scenario"}) {
    if (extracted.count(role) == 0) {
      throw ReportError(source + ": the recording has no " + std::string(role) +
                        " file attached (record with --run RUN.yaml, or --robot/--controller/--scenario)");
    }
  }
  out.recorded_controller_file = meta->metadata.at("file.controller");
  const double period = number_or(meta->metadata, "control_period", 1e-3, source);
  const double substep = number_or(meta->metadata, "plant_substep", 1e-4, source);
  const std::string controller = controller_file.empty() ? extracted["controller"] : controller_file;
  // The plant that made the recording (the robot file's backend, or the stack's --plant); a
  // recording without the key (older recorders) steps the robot file's.
  const std::string backend = value_of(recorder::kPlantBackendKey);
  const auto with_recorded_plant = [&](config::RunConfig& run) {
    if (backend.empty()) return;
    try {
      config::select_plant_backend(run.robot, backend);
    } catch (const std::exception& e) {
      throw ReportError(source + ": metadata " + recorder::kPlantBackendKey + " = '" + backend + "': " + e.what());
    }
  };
  if (extracted.count("run") == 0) {  // recorded from --robot/--controller/--scenario: no overrides
    out.run = config::make_run_config(extracted["robot"], controller, extracted["scenario"], period, substep);
    with_recorded_plant(out.run);
    out.run.source_file = source;
    return out;
  }
  // The run file and the files it extends, as the recording carries them.
  std::vector<std::string> chain{extracted["run"]};
  std::vector<std::string> originals{value_of("path.run")};  // where each was read from
  std::map<std::string, std::string> label_of{{extracted["run"], value_of("file.run")}};
  out.run_chain.push_back(value_of("file.run"));
  for (std::size_t k = 1; !value_of(recorder::run_chain_key("file", k)).empty(); ++k) {
    const std::string name = value_of(recorder::run_chain_key("file", k));
    chain.push_back(extract(name, recorder::run_chain_key("file", k)));
    originals.push_back(value_of(recorder::run_chain_key("path", k)));
    label_of[chain.back()] = name;
    out.run_chain.push_back(name);
  }
  // A level the recording lacks (recorded before the chain was attached): from --run-dir only,
  // never from wherever `extends:` happens to point today.
  for (std::string extends = config::run_extends(chain.back()); !extends.empty();
       extends = config::run_extends(chain.back())) {
    const fs::path wanted = fs::path(extends).filename();
    fs::path original = fs::path(extends);
    if (original.is_relative() && !originals.back().empty()) original = fs::path(originals.back()).parent_path() / original;
    original = original.lexically_normal();
    const std::string extender = label_of[chain.back()];
    if (run_dir.empty()) {
      const bool still_there = original.is_absolute() && fs::exists(original);
      throw ReportError(
          source + ": " + extender + " extends '" + extends + "' (read from " + original.string() +
          " when recorded), which the recording does not carry (recorded before adaptarm attached a run's "
          "extends: chain); re-running without it would run different settings. Supply it with --run-dir DIR, "
          "a directory holding " + wanted.string() + (still_there ? ": the original still exists, so --run-dir " +
          original.parent_path().string() + " (if it has not changed since the recording)" : "; the original path no longer exists"));
    }
    const fs::path supplied = fs::path(run_dir) / wanted;
    if (!fs::is_regular_file(supplied)) {
      throw ReportError(source + ": " + extender + " extends '" + extends + "', which the recording does not carry, and --run-dir " +
                        run_dir + " holds no " + wanted.string());
    }
    chain.push_back(supplied.string());
    originals.push_back(fs::absolute(supplied).string());
    label_of[chain.back()] = supplied.string() + " (from --run-dir)";
    out.run_chain.push_back(label_of[chain.back()]);
  }
  try {
    // The resolved files replace the run's own (relative paths that no longer lead anywhere).
    out.run = config::load_run_chain(chain, {extracted["robot"], controller, extracted["scenario"]});
  } catch (const config::ConfigError& e) {
    throw ReportError(source + ": the recorded run does not load: " + e.what());
  }
  for (const std::string& file : out.run.controller_overrides_from) out.controller_overrides_from.push_back(label_of[file]);
  out.run.control_period = period;  // as the stack ran (a --period flag wins over the run file)
  out.run.plant_substep = substep;
  with_recorded_plant(out.run);
  out.run.source_file = source;
  return out;
}

sim::RunResult rerun(const config::RunConfig& run, std::vector<RerunStep>& steps,
                     const std::function<void(const sim::StepView&)>& observe) {
  steps.clear();
  return sim::run_closed_loop(run, [&](const sim::StepView& v) {
    if (observe) observe(v);
    const auto& tel = v.controller.controller().telemetry();
    RerunStep step;
    step.q = to_vector(v.plant.q());
    step.qd = to_vector(v.plant.qd());
    step.e = to_vector(tel.e);
    step.s = to_vector(tel.s);
    step.robust = to_vector(tel.robust);
    step.weight_norms = tel.weight_norms;
    if (step.weight_norms.size() > msg::kMaxJoints) step.weight_norms.resize(msg::kMaxJoints);  // as on the wire
    step.lyapunov = tel.lyapunov;
    step.tau = to_vector(v.tau);
    steps.push_back(std::move(step));
  });
}

RerunComparison compare_with_recording(const DecodedRecording& recording, const std::vector<RerunStep>& steps) {
  // The first sample of each seq: a lockstep plant re-sends state 0 until answered.
  std::map<std::uint64_t, const msg::JointState*> states;
  for (const msg::JointState& s : recording.joint_states) states.emplace(s.seq, &s);
  std::map<std::uint64_t, const msg::JointCommand*> commands;
  for (const msg::JointCommand& c : recording.joint_commands) commands.emplace(c.state_seq, &c);
  RerunComparison out;
  out.rerun_steps = steps.size();
  std::map<std::uint64_t, const msg::ControllerStatus*> statuses;
  for (const msg::ControllerStatus& s : recording.controller_statuses) statuses.emplace(s.state_seq, &s);
  for (const auto& [seq, status] : statuses) {
    const auto command = commands.find(seq);
    const auto state = states.find(seq);
    if (command == commands.end() || state == states.end()) continue;
    if (seq >= steps.size()) {
      ++out.past_end;
      continue;
    }
    ++out.recorded_steps;
    const RerunStep& r = steps[seq];
    std::string diff = difference("q", state->second->q, r.q);
    if (diff.empty()) diff = difference("qd", state->second->qd, r.qd);
    if (diff.empty()) diff = difference("e", status->error, r.e);
    if (diff.empty()) diff = difference("s", status->s, r.s);
    if (diff.empty()) diff = difference("robust", status->robust, r.robust);
    if (diff.empty()) diff = difference("weight_norms", status->weight_norms, r.weight_norms);
    if (diff.empty()) diff = difference("V", {status->lyapunov}, {r.lyapunov});
    if (diff.empty()) diff = difference("tau", command->second->tau, r.tau);
    if (diff.empty()) {
      ++out.identical;
    } else if (out.first_difference.empty()) {
      out.first_difference = "step " + std::to_string(seq) + ": " + diff;
    }
  }
  return out;
}

std::string side_by_side(const metrics::RunMetrics& recorded, const metrics::RunMetrics& rerun,
                         const std::string& rerun_label) {
  const auto fmt = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return std::string(text);
  };
  std::ostringstream os;
  os << "| metric | joint | recorded (" << recorded.controller << ") | " << rerun_label << " (" << rerun.controller
     << ") | difference |\n|---|---|---|---|---|\n";
  os << "| steps | | " << recorded.samples << " | " << rerun.samples << " | " << rerun.samples - recorded.samples << " |\n";
  using Field = double metrics::JointMetrics::*;
  const std::string window = fmt(recorded.window_start);
  const std::vector<std::pair<std::string, Field>> rows = {
      {"RMS e, t≥" + window + " s [rad]", &metrics::JointMetrics::rms_error_after},
      {"max \\|e\\| [rad]", &metrics::JointMetrics::max_error},  // "\\|": a | inside a markdown cell
      {"max \\|e\\|, t≥" + window + " s [rad]", &metrics::JointMetrics::max_error_after},
      {"IAE [rad·s]", &metrics::JointMetrics::iae},
      {"RMS τ [N·m]", &metrics::JointMetrics::rms_torque},
      {"peak τ [N·m]", &metrics::JointMetrics::peak_torque},
      {"τ TV [N·m/s]", &metrics::JointMetrics::torque_tv}};
  for (const auto& [label, field] : rows) {
    for (std::size_t j = 0; j < recorded.joints.size() && j < rerun.joints.size(); ++j) {
      const double a = recorded.joints[j].*field;
      const double b = rerun.joints[j].*field;
      os << "| " << label << " | " << j + 1 << " | " << fmt(a) << " | " << fmt(b) << " | " << fmt(b - a) << " |\n";
    }
  }
  return os.str();
}

}  // namespace adaptarm::report
