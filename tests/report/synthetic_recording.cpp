#include "synthetic_recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <map>
#include <stdexcept>

#include "adaptarm/stack/stack_qos.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"
#include "adaptarm/recorder/recording.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "adaptarm/transport/cdr.hpp"

namespace adaptarm::report::testing {

double synthetic_error(int joint, int step) { return (joint + 1) * 0.1 * std::exp(-0.02 * step) * std::cos(0.3 * step); }
double synthetic_torque(int joint, int step) { return (joint == 0 ? 10.0 : -4.0) + std::sin(0.1 * step + joint); }

double synthetic_sliding(int joint, int step) { return 5.0 * synthetic_error(joint, step) + 0.01 * std::sin(0.7 * step); }
double synthetic_robust(int joint, int step) { return std::tanh(synthetic_sliding(joint, step) / 0.05); }
double synthetic_weight_norm(int set, int step) { return (set + 1) * (1.0 - std::exp(-0.01 * step)); }
double synthetic_lyapunov(int step) {
  return 0.5 * (std::pow(synthetic_sliding(0, step), 2) + std::pow(synthetic_sliding(1, step), 2)) + 1e-4;
}

std::uint64_t synthetic_stamp(const SyntheticRun& run, int step) {
  const std::int64_t jitter = step == 0 ? 0 : (step % 2 ? run.jitter_ns : -run.jitter_ns);
  return run.clock_origin_ns + static_cast<std::uint64_t>(std::llround(step * run.period * 1e9) + jitter);
}

namespace {

/// The IDL as it was before Parameter.units.
std::string idl_before_parameter_units() {
  std::string idl(recorder::adaptarm_idl_text());
  const std::size_t at = idl.find("string<32> units;");
  if (at == std::string::npos) throw std::logic_error("the IDL has no Parameter.units line");
  const std::size_t line = idl.rfind('\n', at) + 1;
  return idl.erase(line, idl.find('\n', at) + 1 - line);
}

class Writer {
 public:
  Writer(const std::string& path, const SyntheticRun& run) : recording_(path, options(run)) {
    const std::string schema = run.before_parameter_units ? idl_before_parameter_units()
                                                          : std::string(recorder::adaptarm_idl_text());
    if (run.before_parameter_units) absent_ = {"Parameter.units"};
    for (const char* topic : {"joint_state", "joint_command", "controller_status", "plant_truth", "param_event", "disturbance", "event"}) {
      static const std::map<std::string, std::string> types = {
          {"joint_state", "JointState"}, {"joint_command", "JointCommand"}, {"controller_status", "ControllerStatus"},
          {"plant_truth", "PlantTruth"}, {"param_event", "ParamEvent"},     {"event", "Event"},
          {"disturbance", "Disturbance"}};
      recorder::KeyValueMap metadata;
      if (run.recorded_mode) {
        stack::StackSettings stack;
        stack.mode = *run.recorded_mode;
        stack.control_period = run.period;
        metadata = recorder::channel_metadata(stack::recorded_qos(topic, stack), "adaptarm::msg::" + types.at(topic));
      }
      recording_.add_topic(std::string("adaptarm/") + topic, types.at(topic), schema, metadata);
    }
  }
  template <class T>
  void write(const std::string& suffix, const T& msg, std::uint64_t log_time) {
    std::vector<std::uint8_t> bytes;
    if (!transport::cdr_encode_without(msg, absent_, bytes)) throw std::runtime_error("synthetic message does not encode");
    const std::string topic = "adaptarm/" + suffix;
    const recorder::Status status =
        recording_.on_message(topic, ++sequence_[topic], log_time, log_time, bytes.data(), bytes.size());
    if (!status) throw std::runtime_error("synthetic recording: " + status.message());
  }
  void close() {
    if (!recording_.close()) throw std::runtime_error("synthetic recording does not close");
  }

 private:
  static recorder::RecordingOptions options(const SyntheticRun& run) {
    recorder::RecordingOptions o;
    o.writer.compression = run.compression;
    o.writer.chunk_size = run.chunk_size;
    return o;
  }
  recorder::Recording recording_;
  transport::AbsentFields absent_;  // the fields the simulated build did not have
  std::map<std::string, std::uint64_t> sequence_;
};

msg::Event event(msg::EventKind kind, std::uint64_t stamp, const std::string& source, const std::string& detail) {
  msg::Event e;
  e.stamp_ns = stamp;
  e.kind = kind;
  e.source = source;
  e.detail = detail;
  return e;
}

msg::ParamEvent param_event(std::uint64_t request_id, bool accepted, std::uint64_t applied_at, double lambda) {
  msg::ParamEvent p;
  p.request_id = request_id;
  p.target = "controller";
  p.name = request_id == 0 ? "" : "lambda";
  p.accepted = accepted;
  p.reason = accepted ? "" : "lambda must be > 0";
  p.applied_at_seq = applied_at;
  p.parameters = {{"lambda", {lambda, lambda}, "1/s"}, {"k", {20, 20}, "N·m·s/rad"}};
  return p;
}

}  // namespace

void write_synthetic_recording(const std::string& path, const SyntheticRun& run) {
  Writer w(path, run);
  const std::uint64_t us = 1000;
  if (run.with_run_start) {
    msg::Event start = event(msg::EventKind::kRunStart, run.clock_origin_ns, "supervisor", run.scenario);
    start.value = run.announced_duration;
    w.write("event", start, run.log_start_ns - 10 * us);
  }
  w.write("param_event", param_event(0, true, 0, 5.0), run.log_start_ns - 5 * us);
  msg::Disturbance d;
  d.id = "d1";
  d.kind = msg::DisturbanceKind::kSine;
  d.amplitude = {1.0, 1.0};
  d.omega = 10;
  d.start_s = 80 * run.period;
  w.write("disturbance", d, run.log_start_ns - 4 * us);
  for (int k = 0; k < run.steps; ++k) {
    const std::uint64_t log = run.log_start_ns + static_cast<std::uint64_t>(k) * run.log_step_ns;
    const std::uint64_t stamp = synthetic_stamp(run, k);
    const double t = k * run.period;
    msg::JointState state;
    state.stamp_ns = stamp;
    state.seq = static_cast<std::uint64_t>(k);
    for (int j = 0; j < 2; ++j) {
      const double qd = 0.5 * std::sin(t);
      state.q.push_back(qd - synthetic_error(j, k));
      state.qd.push_back(0.0);
      state.tau.push_back(k > 0 ? synthetic_torque(j, k - 1) : 0.0);
    }
    w.write("joint_state", state, log);
    const bool answered = std::find(run.unanswered.begin(), run.unanswered.end(), k) == run.unanswered.end();
    msg::JointCommand command;
    command.stamp_ns = stamp;
    command.seq = static_cast<std::uint64_t>(k + 1);
    command.state_seq = state.seq;
    for (int j = 0; j < 2; ++j) command.tau.push_back(synthetic_torque(j, k));
    if (answered) w.write("joint_command", command, log + 100 * us);
    msg::ControllerStatus status;
    status.stamp_ns = stamp;
    status.seq = command.seq;
    status.state_seq = state.seq;
    status.controller = run.controller;
    for (int j = 0; j < 2; ++j) {
      status.q_desired.push_back(0.5 * std::sin(t));
      status.qd_desired.push_back(0.5 * std::cos(t));
      status.error.push_back(synthetic_error(j, k));
      status.s.push_back(synthetic_sliding(j, k));
      status.robust.push_back(synthetic_robust(j, k));
    }
    for (int i = 0; i < run.weight_sets; ++i) status.weight_norms.push_back(synthetic_weight_norm(i, k));
    status.lyapunov = synthetic_lyapunov(k);
    status.m_hat_norm = 4.0 + 0.001 * k;
    status.c_hat_norm = 0.5;
    status.g_hat_norm = 30.0 - 0.01 * k;
    if (answered) w.write("controller_status", status, log + 200 * us);
    msg::PlantTruth truth;
    truth.stamp_ns = stamp;
    truth.seq = state.seq;
    truth.m_norm = 5.0;
    truth.c_norm = 0.8;
    truth.g_norm = 32.0;
    truth.safe_mode = k >= run.safe_from && k < run.safe_to;
    w.write("plant_truth", truth, log + 300 * us);
    if (k == 50) w.write("param_event", param_event(7, true, 50, 8.0), log + 400 * us);
    if (k == 60) w.write("param_event", param_event(8, false, 0, 8.0), log + 400 * us);
    if (k == 100) w.write("event", event(msg::EventKind::kEstop, stamp, "supervisor", "joint 1 speed"), log + 400 * us);
    if (k == 120 || k == 130 || k == 140) {
      w.write("event", event(msg::EventKind::kDeadlineMissed, stamp, "plant", "no joint_command"), log + 400 * us);
    }
    if (k == 150) w.write("event", event(msg::EventKind::kSafeModeEnter, stamp, "plant", "controller silent"), log + 400 * us);
  }
  w.close();
}

std::string fresh_test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "adaptarm_report" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace adaptarm::report::testing
