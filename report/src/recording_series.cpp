#include "adaptarm/report/recording_series.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "adaptarm/transport/cdr.hpp"
#include "recorded_layouts.hpp"

namespace adaptarm::report {
namespace {

/// `absent`: the fields today's types have and the recording's schema does not (an older build).
template <class T>
void decode_into(const recorder::MessageView& m, const std::string& source, const transport::AbsentFields& absent,
                 std::vector<T>& out) {
  T msg;
  const transport::Status status = transport::cdr_decode_without(m.data, m.size, absent, msg);
  if (!status) {
    throw ReportError(source + ": " + m.channel.topic + " message at log time " + std::to_string(m.log_time) +
                      " ns does not decode: " + status.message());
  }
  out.push_back(std::move(msg));
}

/// Stack time [s] of a stamp: simulated time as is (origin 0), CLOCK_MONOTONIC from step 0.
double stack_seconds(std::uint64_t stamp_ns, std::int64_t origin_ns) {
  return static_cast<double>(static_cast<std::int64_t>(stamp_ns) - origin_ns) / 1e9;
}

/// The stamp step 0 had. Lockstep stamps are round(seq · period · 1e9) (origin 0); realtime
/// stamps are CLOCK_MONOTONIC, one period apart, so the first step's stamp less seq periods.
std::int64_t stamp_origin(const StepSample& first, double period) {
  const auto origin = static_cast<std::int64_t>(first.stamp_ns) -
                      static_cast<std::int64_t>(std::llround(static_cast<double>(first.seq) * period * 1e9));
  return std::abs(static_cast<double>(origin)) < 0.5 * period * 1e9 ? 0 : origin;
}

/// Least-squares slope of stamp [s] over seq.
double fitted_period(const std::vector<StepSample>& steps) {
  const double n = static_cast<double>(steps.size());
  double mean_k = 0, mean_s = 0;
  const auto s_of = [&](const StepSample& x) {
    return static_cast<double>(static_cast<std::int64_t>(x.stamp_ns - steps.front().stamp_ns)) / 1e9;
  };
  for (const StepSample& x : steps) {
    mean_k += static_cast<double>(x.seq) / n;
    mean_s += s_of(x) / n;
  }
  double sxy = 0, sxx = 0;
  for (const StepSample& x : steps) {
    const double dk = static_cast<double>(x.seq) - mean_k;
    sxy += dk * (s_of(x) - mean_s);
    sxx += dk * dk;
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

/// Runs of consecutive seqs (in `seqs`, ascending) for which `in_run` holds, as intervals.
template <class Pred>
void add_runs(const std::vector<std::pair<std::uint64_t, double>>& seqs, Pred in_run, IntervalKind kind, double period,
              std::vector<Interval>& out) {
  std::optional<Interval> open;
  std::uint64_t last_seq = 0;
  for (const auto& [seq, t] : seqs) {
    const bool in = in_run(seq);
    if (open && (!in || seq != last_seq + 1)) {
      out.push_back(*open);
      open.reset();
    }
    if (in) {
      if (!open) open = Interval{t, t, kind, 0};
      open->to = t + period;
      ++open->periods;
    }
    last_seq = seq;
  }
  if (open) out.push_back(*open);
}

/// The IDL enumerator names, in the order of msg::DisturbanceKind.
const char* disturbance_kind_name(msg::DisturbanceKind kind) {
  static const char* const kNames[msg::kDisturbanceKindCount] = {
      "sine", "step", "chirp", "noise", "payload", "clear", "drop commands", "delay commands", "freeze state"};
  const auto index = static_cast<std::uint32_t>(kind);
  return index < msg::kDisturbanceKindCount ? kNames[index] : "unknown";
}

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Why the run failed (SPEC §11): its first e-stop (the supervisor's verdict) or state the
// controller refused (diverged); empty if neither.
std::string run_failure(const DecodedRecording& rec, std::int64_t origin_ns) {
  for (const msg::Event& e : rec.events) {
    if (e.kind != msg::EventKind::kEstop && e.kind != msg::EventKind::kInvalidState) continue;
    char at[32];
    std::snprintf(at, sizeof at, "%.3f s", stack_seconds(e.stamp_ns, origin_ns));
    return std::string(e.kind == msg::EventKind::kEstop ? "e-stop" : "diverged (invalid state)") + " at " + at +
           (e.detail.empty() ? "" : ": " + e.detail);
  }
  return "";
}

}  // namespace

DecodedRecording decode_recording(const recorder::McapReader& reader, const std::string& source) {
  DecodedRecording rec;
  rec.source = source;
  if (reader.mode() == recorder::ReadMode::Recovered) {
    rec.recovery_note = "index unusable (" + reader.index_error() + "); recovered " +
                        std::to_string(reader.recovery().valid_bytes) + " of " + std::to_string(reader.file_size()) +
                        " bytes" + (reader.recovery().stop_reason.empty() ? "" : ": " + reader.recovery().stop_reason);
  }
  RecordedLayouts layouts;
  try {
    reader.read_messages({}, [&](const recorder::MessageView& m) {
      if (m.schema == nullptr) return;
      const std::string& type = m.schema->name;
      const transport::AbsentFields& absent = layouts.absent_in(*m.schema);
      if (type == "adaptarm::msg::JointState") decode_into(m, source, absent, rec.joint_states);
      else if (type == "adaptarm::msg::JointCommand") decode_into(m, source, absent, rec.joint_commands);
      else if (type == "adaptarm::msg::ControllerStatus") decode_into(m, source, absent, rec.controller_statuses);
      else if (type == "adaptarm::msg::PlantTruth") decode_into(m, source, absent, rec.plant_truths);
      else if (type == "adaptarm::msg::ParamEvent") decode_into(m, source, absent, rec.param_events);
      else if (type == "adaptarm::msg::Disturbance") decode_into(m, source, absent, rec.disturbances);
      else if (type == "adaptarm::msg::Event") decode_into(m, source, absent, rec.events);
    });
  } catch (const recorder::McapError& e) {
    throw ReportError(source + ": corrupt recording: " + e.what());
  }
  return rec;
}

DecodedRecording load_recording(const std::string& path) {
  try {
    return decode_recording(recorder::McapReader::open(path), path);
  } catch (const ReportError&) {
    throw;
  } catch (const std::exception& e) {
    throw ReportError(path + ": not a readable MCAP recording: " + e.what());
  }
}

std::vector<Marker> extract_markers(const DecodedRecording& rec, double sample_period, std::int64_t origin_ns) {
  const auto stack_s = [origin_ns](std::uint64_t stamp) { return stack_seconds(stamp, origin_ns); };
  std::map<std::uint64_t, std::uint64_t> stamp_of_seq;
  for (const msg::JointState& s : rec.joint_states) stamp_of_seq.emplace(s.seq, s.stamp_ns);
  std::vector<Marker> markers;
  for (const msg::ParamEvent& p : rec.param_events) {
    if (!p.accepted || p.request_id == 0) continue;  // 0: the unsolicited current set, not a change
    const auto stamp = stamp_of_seq.find(p.applied_at_seq);
    const double t = stamp != stamp_of_seq.end() ? stack_s(stamp->second)
                                                 : static_cast<double>(p.applied_at_seq) * sample_period;
    std::string label = p.name;
    for (const msg::Parameter& param : p.parameters) {
      if (param.name != p.name) continue;
      label += " = [";
      for (std::size_t i = 0; i < param.values.size(); ++i) {
        char text[32];
        std::snprintf(text, sizeof text, "%s%g", i ? ", " : "", param.values[i]);
        label += text;
      }
      label += "]";
    }
    markers.push_back({t, MarkerKind::kParamChange, label});
  }
  for (const msg::Disturbance& d : rec.disturbances) {
    markers.push_back({d.start_s, MarkerKind::kDisturbance,
                       std::string(disturbance_kind_name(d.kind)) + (d.id.empty() ? "" : " (" + d.id + ")")});
  }
  // Index, not pointer, of the open run of deadline misses: push_back may move the vector.
  std::size_t deadline_marker = 0;
  int deadline_run = 0;
  for (const msg::Event& e : rec.events) {
    const double t = stack_s(e.stamp_ns);
    MarkerKind kind;
    switch (e.kind) {
      case msg::EventKind::kEstop: kind = MarkerKind::kEstop; break;
      case msg::EventKind::kEstopClear: kind = MarkerKind::kEstopClear; break;
      case msg::EventKind::kSafeModeEnter: kind = MarkerKind::kSafeModeEnter; break;
      case msg::EventKind::kSafeModeExit: kind = MarkerKind::kSafeModeExit; break;
      case msg::EventKind::kDeadlineMissed: kind = MarkerKind::kDeadlineMissed; break;
      case msg::EventKind::kInvalidState: kind = MarkerKind::kInvalidState; break;
      default: continue;  // run start/end bound the plots anyway; param_changed comes from ParamEvent
    }
    if (kind == MarkerKind::kDeadlineMissed) {
      if (deadline_run > 0 && t - markers[deadline_marker].t <= 1.0) {
        markers[deadline_marker].label = "deadline missed x" + std::to_string(++deadline_run);
        continue;
      }
      deadline_run = 1;
      deadline_marker = markers.size();
      markers.push_back({t, kind, "deadline missed"});
      continue;
    }
    deadline_run = 0;
    markers.push_back({t, kind, std::string(msg::to_string(e.kind)) + (e.detail.empty() ? "" : ": " + e.detail)});
  }
  std::stable_sort(markers.begin(), markers.end(), [](const Marker& a, const Marker& b) { return a.t < b.t; });
  return markers;
}

RunSeries build_series(const DecodedRecording& rec) {
  RunSeries series;
  series.name = stem_of(rec.source);
  const std::string note = rec.recovery_note.empty() ? "" : " [" + rec.recovery_note + "]";
  if (rec.controller_statuses.empty() || rec.joint_commands.empty()) {
    throw ReportError(rec.source + ": no " + std::string(rec.controller_statuses.empty() ? "controller_status" : "joint_command") +
                      " messages: a report needs both controller_status and joint_command recorded" + note);
  }
  std::map<std::uint64_t, const msg::JointCommand*> command_of_seq;
  for (const msg::JointCommand& c : rec.joint_commands) command_of_seq.emplace(c.state_seq, &c);
  std::map<std::uint64_t, const msg::JointState*> state_of_seq;
  for (const msg::JointState& s : rec.joint_states) state_of_seq.emplace(s.seq, &s);
  std::map<std::uint64_t, const msg::ControllerStatus*> status_of_seq;
  for (const msg::ControllerStatus& s : rec.controller_statuses) status_of_seq.emplace(s.state_seq, &s);

  series.scenario = series.name;
  for (const msg::Event& e : rec.events) {
    if (e.kind == msg::EventKind::kRunStart) {
      if (!e.detail.empty()) series.scenario = e.detail;
      if (std::isfinite(e.value) && e.value > 0) series.duration = e.value;
      break;
    }
  }
  series.controller = rec.controller_statuses.front().controller;
  series.dof = static_cast<int>(rec.controller_statuses.front().error.size());
  for (const auto& [seq, status] : status_of_seq) {
    const auto command = command_of_seq.find(seq);
    if (command == command_of_seq.end()) {
      ++series.unmatched_statuses;
      continue;
    }
    StepSample step;
    step.stamp_ns = status->stamp_ns;
    step.seq = seq;
    step.q_desired = status->q_desired;
    step.error = status->error;
    step.tau = command->second->tau;
    const auto state = state_of_seq.find(seq);
    step.q = state != state_of_seq.end() ? state->second->q
                                         : std::vector<double>(step.error.size(), std::numeric_limits<double>::quiet_NaN());
    step.m_hat_norm = status->m_hat_norm;
    step.c_hat_norm = status->c_hat_norm;
    step.g_hat_norm = status->g_hat_norm;
    step.s = status->s;
    step.robust = status->robust;
    step.weight_norms = status->weight_norms;
    step.lyapunov = status->lyapunov;
    const auto dof = static_cast<std::size_t>(series.dof);
    if (step.error.size() != dof || step.tau.size() != dof || step.q_desired.size() != dof || step.q.size() != dof) {
      throw ReportError(rec.source + ": step " + std::to_string(seq) + ": joint counts disagree (error " +
                        std::to_string(step.error.size()) + ", tau " + std::to_string(step.tau.size()) + ", q_desired " +
                        std::to_string(step.q_desired.size()) + ", q " + std::to_string(step.q.size()) +
                        "; expected " + std::to_string(dof) + ")");
    }
    series.steps.push_back(std::move(step));
  }
  if (series.steps.empty()) {
    throw ReportError(rec.source + ": no controller_status has a joint_command of the same state_seq" + note);
  }
  // The period from the stamps: exact in lockstep (stamp = round(seq · period · 1e9)).
  const StepSample& first = series.steps.front();
  const StepSample& last = series.steps.back();
  series.sample_period = last.seq > first.seq ? static_cast<double>(last.stamp_ns - first.stamp_ns) /
                                                    static_cast<double>(last.seq - first.seq) / 1e9
                                              : 0.0;
  if (!(series.sample_period > 0)) {
    // A run that e-stopped at its first step is still a run: a FAILED row, not a refused file.
    // Its time counts from the first recorded step (step 0 in lockstep).
    series.sample_period = 0;
    series.origin_ns = static_cast<std::int64_t>(first.stamp_ns);
    for (StepSample& step : series.steps) step.t = stack_seconds(step.stamp_ns, series.origin_ns);
    const std::string failure = run_failure(rec, series.origin_ns);
    series.failure = (failure.empty() ? "" : failure + "; ") + std::to_string(series.steps.size()) +
                     (series.steps.size() == 1 ? " step" : " steps with one stamp") +
                     " recorded: no sample period, no metrics";
    return series;
  }
  series.origin_ns = stamp_origin(first, series.sample_period);
  series.clock = series.origin_ns == 0 ? StackClock::kSimulated : StackClock::kMonotonic;
  if (series.clock == StackClock::kMonotonic) {
    // Wall-clock stamps jitter by a wake-up each: the period is the least-squares slope of
    // stamp over seq, not the two end points (one late end stamp would skew it).
    series.sample_period = fitted_period(series.steps);
    series.origin_ns = stamp_origin(first, series.sample_period);
  }
  for (StepSample& step : series.steps) step.t = stack_seconds(step.stamp_ns, series.origin_ns);
  if (series.duration > 0) {
    const double end = series.duration - 0.5 * series.sample_period;
    const auto past_end = std::find_if(series.steps.begin(), series.steps.end(), [&](const StepSample& s) { return s.t >= end; });
    series.steps.erase(past_end, series.steps.end());
  }
  const double end = series.duration > 0 ? series.duration - 0.5 * series.sample_period
                                          : std::numeric_limits<double>::infinity();
  for (const msg::PlantTruth& p : rec.plant_truths) {
    series.truth.push_back({stack_seconds(p.stamp_ns, series.origin_ns), p.m_norm, p.c_norm, p.g_norm});
  }
  std::stable_sort(series.truth.begin(), series.truth.end(), [](const TruthSample& a, const TruthSample& b) { return a.t < b.t; });

  // Control gaps: states nothing answered, periods in safe mode (from the plant's truth).
  std::vector<std::pair<std::uint64_t, double>> state_times;  // (seq, t) of each recorded state in the run
  for (const auto& [seq, state] : state_of_seq) {
    const double t = stack_seconds(state->stamp_ns, series.origin_ns);
    if (t < end) state_times.emplace_back(seq, t);
  }
  series.states = state_times.size();
  if (!state_times.empty()) series.state_gaps = state_times.back().first - state_times.front().first + 1 - series.states;
  const auto unanswered = [&](std::uint64_t seq) { return command_of_seq.find(seq) == command_of_seq.end(); };
  for (const auto& entry : state_times) series.unanswered_states += unanswered(entry.first);
  add_runs(state_times, unanswered, IntervalKind::kUnanswered, series.sample_period, series.intervals);
  std::map<std::uint64_t, double> truth_times;
  std::set<std::uint64_t> safe_seqs;
  for (const msg::PlantTruth& p : rec.plant_truths) {
    const double t = stack_seconds(p.stamp_ns, series.origin_ns);
    if (t >= end || !truth_times.emplace(p.seq, t).second || !p.safe_mode) continue;
    safe_seqs.insert(p.seq);
  }
  series.safe_mode_periods = safe_seqs.size();
  const std::vector<std::pair<std::uint64_t, double>> truth_seqs(truth_times.begin(), truth_times.end());
  add_runs(truth_seqs, [&](std::uint64_t seq) { return safe_seqs.count(seq) > 0; }, IntervalKind::kSafeMode,
           series.sample_period, series.intervals);
  std::stable_sort(series.intervals.begin(), series.intervals.end(),
                   [](const Interval& a, const Interval& b) { return a.from < b.from; });

  series.markers = extract_markers(rec, series.sample_period, series.origin_ns);
  series.failure = run_failure(rec, series.origin_ns);
  return series;
}

std::string describe_control_gaps(const RunSeries& s) {
  const bool realtime = s.clock == StackClock::kMonotonic;
  if (!realtime && s.unanswered_states == 0 && s.state_gaps == 0 && s.safe_mode_periods == 0) return "";
  std::size_t unanswered_runs = 0, safe_runs = 0;
  for (const Interval& i : s.intervals) (i.kind == IntervalKind::kUnanswered ? unanswered_runs : safe_runs) += 1;
  return std::string(realtime ? "realtime" : "lockstep") + " recording: " + std::to_string(s.states) + " states, " +
         std::to_string(s.unanswered_states) + " unanswered (" + std::to_string(unanswered_runs) + " runs), " +
         std::to_string(s.safe_mode_periods) + " periods in safe mode (" + std::to_string(safe_runs) + " runs), " +
         std::to_string(s.state_gaps) + " states not recorded";
}

metrics::RunMetrics compute_metrics(const RunSeries& series, double window_start) {
  if (!series.has_sample_period()) {
    // Nothing to integrate over: every figure unknown (NaN), the row marked by its failure.
    constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
    metrics::RunMetrics m;
    m.controller = series.controller;
    m.scenario = series.scenario;
    m.sample_period = unknown;
    m.window_start = window_start;
    m.samples = static_cast<long>(series.steps.size());
    m.joints.assign(static_cast<std::size_t>(series.dof),
                    {unknown, unknown, unknown, unknown, unknown, unknown, unknown, unknown});
    m.failure = series.failure;
    return m;
  }
  metrics::MetricsAccumulator acc(series.dof, series.sample_period, window_start);
  for (const StepSample& step : series.steps) {
    acc.add(step.t, Eigen::Map<const Eigen::VectorXd>(step.error.data(), series.dof),
            Eigen::Map<const Eigen::VectorXd>(step.tau.data(), series.dof));
  }
  metrics::RunMetrics m = acc.finish(series.controller, series.scenario);
  m.failure = series.failure;
  return m;
}

}  // namespace adaptarm::report
