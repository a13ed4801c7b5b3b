// The realtime 1 kHz path over real DDS (SPEC §3.2, §10, §11): a stack runs its scenario to the
// end and `report` gives finite metrics and every figure for the recording (Cyclone, Fast,
// mixed); a killed controller brakes the arm within the grace window plus one deadline and a
// restarted one resumes tracking; a NaN state is never answered; dropped, frozen and delayed
// streams (fault injection) are counted and recovered from.
//
// No bound here depends on an idle machine. This VM stalls for 3–27 ms now and then, so counts
// are checked against what the scenario forces (a 300 ms drop window is 300 periods) with wide
// margins, and times against bounds hundreds of ms above the nominal figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/report.hpp"
#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kPeriod = 1e-3;
constexpr double kGrace = 0.010;               // deadline_grace default (SPEC §11)
constexpr double kCommandDeadline = 3 * kPeriod;  // joint_command deadline (SPEC §4)
// Scheduling allowance on top of the nominal brake time: this VM's own stalls reach 27 ms; three
// of them back to back (the killed controller's last period, the vendor's deadline timer, the
// plant's loop) stay below it. Doubling the grace window is caught by the held-periods bound,
// which counts periods, not time.
constexpr double kBrakeAllowance = 0.1;

/// A run file for a scenario written into `dir`: the paper arm on q_d = 0.5 sin t under computed
/// torque. Not RBF-SMC: its adaptive start-up transient (τ1 ≈ 200 N·m within 14 ms in `sim`)
/// overshoots past the supervisor's 500 N·m limit when a realtime start holds the arm for a few
/// periods, and an e-stop would end what these tests watch; the loop, not the law, is under test.
std::string write_run(const TempDir& dir, double duration, const std::string& faults = "",
                      const std::string& run_extra = "") {
  std::ofstream sc(dir.file("scenario.yaml"));
  sc << "name: realtime_test\nduration: " << duration << "\n"
     << "initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }\n"
     << "trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }\n"
     << "metrics: { window_start: 1.0 }\n"
     << faults;
  std::ofstream run(dir.file("run.yaml"));
  run << "robot: " << config_dir() << "/robots/two_link_paper.yaml\n"
      << "controller: " << config_dir() << "/controllers/computed_torque.yaml\n"
      << "scenario: " << dir.file("scenario.yaml") << "\ncontrol_period: " << kPeriod << "\n"
      << run_extra;
  return dir.file("run.yaml");
}

/// recorder + supervisor + plant + controller in realtime mode; the plant writes --stats.
std::string write_stack(const TempDir& dir, int domain, const std::string& plant_dds, const std::string& controller_dds) {
  const std::string path = dir.file("stack.yaml");
  std::ofstream g(path);
  auto env = [](const std::string& dds) { return "env: { ADAPTARM_DDS: " + dds + " }"; };
  g << "name: realtime_test\n"
    << "defaults: { run: " << dir.file("run.yaml") << ", domain: \"" << test_domain(domain) << "\", mode: realtime }\n"
    << "processes:\n"
    << "  - { name: recorder, verb: record, args: [--output, " << dir.file("run.mcap") << "], " << env(plant_dds) << " }\n"
    << "  - { name: supervisor, verb: supervisor, args: [--expect, \"3\"], ends_run: true, " << env(plant_dds) << " }\n"
    << "  - { name: plant, verb: plant, args: [--wait-for-supervisor, --wait-for-readers, \"3\", --wait-for-truth-readers, "
       "\"1\", --stats, "
    << dir.file("plant.json") << "], " << env(plant_dds) << " }\n"
    << "  - { name: controller, verb: controller, args: [--wait-for-readers, \"2\", --wait-for-status-readers, \"2\"], "
    << env(controller_dds) << " }\n";
  return path;
}

bool finite_metrics(const metrics::RunMetrics& m) {
  if (m.samples <= 0 || m.joints.empty()) return false;
  for (const auto& j : m.joints) {
    for (double v : {j.rms_error, j.rms_error_after, j.max_error, j.iae, j.rms_torque, j.torque_tv, j.peak_torque}) {
      if (!std::isfinite(v)) return false;
    }
  }
  return true;
}

struct Pairing {
  std::string plant, controller;
  int domain;
};
std::string pairing_name(const ::testing::TestParamInfo<Pairing>& info) {
  return info.param.plant + "_" + info.param.controller;
}

class RealtimeStack : public ::testing::TestWithParam<Pairing> {};

TEST_P(RealtimeStack, RunsTheScenarioToItsEndAndReportsIt) {
  const Pairing p = GetParam();
  TempDir dir;
  constexpr double kDuration = 3.0;
  write_run(dir, kDuration);
  const int rc = run_adaptarm({"launch", write_stack(dir, p.domain, p.plant, p.controller), "--grace", "5"},
                              dir.file("launch.log"), 120);
  ASSERT_EQ(rc, 0) << read_file(dir.file("launch.log"));

  // The plant ran every period of the scenario (its own count, not the best-effort recording).
  const std::string stats = read_file(dir.file("plant.json"));
  const auto steps = json_int(stats, "steps");
  EXPECT_GE(steps, static_cast<long long>(kDuration / kPeriod)) << stats;
  // Realtime topics are best-effort keep-last 1: a descheduled recorder loses samples. Half of
  // the states and a state within 50 periods of the end are far below what it ever loses here.
  const report::RunSeries series = report::build_series(report::load_recording(dir.file("run.mcap")));
  EXPECT_EQ(series.clock, report::StackClock::kMonotonic);
  EXPECT_GE(series.states, static_cast<std::uint64_t>(kDuration / kPeriod / 2)) << report::describe_control_gaps(series);
  ASSERT_FALSE(series.steps.empty());
  EXPECT_GE(series.steps.back().t, kDuration - 0.05);
  EXPECT_LT(series.steps.back().t, kDuration);

  report::ReportOptions options;
  options.output_dir = dir.file("report");
  options.window_start = 1.0;
  std::ostringstream log;
  const report::ReportResult r = report::write_report({dir.file("run.mcap")}, options, log);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_TRUE(finite_metrics(r.runs[0])) << log.str();
  EXPECT_GE(r.runs[0].samples, static_cast<long>(kDuration / kPeriod / 2));
  // No bound on the tracking error here: each stall of this VM longer than the grace window
  // brakes the arm (safe mode), and how many there are is the machine's, not the loop's.
  for (const std::string figure : {"positions", "errors", "torques", "norms"}) {
    const std::string png = options.output_dir + "/run_" + figure + ".png";
    ASSERT_TRUE(std::filesystem::exists(png)) << png << "\n" << log.str();
    EXPECT_GT(std::filesystem::file_size(png), 10'000u) << png;
  }
}

INSTANTIATE_TEST_SUITE_P(Pairings, RealtimeStack,
                         ::testing::Values(Pairing{"cyclonedds", "cyclonedds", 73}, Pairing{"fastdds", "fastdds", 74},
                                           Pairing{"fastdds", "cyclonedds", 75}),
                         pairing_name);

/// What a RealtimeFailure test drives by hand on its own domain: a 1000 s run file in its own
/// directory, realtime processes of that run, and a Cyclone participant of the test with the
/// realtime stack's QoS to watch or feed them.
struct RealtimeProbe : Peer {
  explicit RealtimeProbe(int domain_id) : Peer(domain_id, transport::ClockMode::kRealtime), run(write_run(dir, 1000)) {}
  /// `adaptarm VERB --mode realtime EXTRA…` of the run, its output in the file `log` of dir.
  std::unique_ptr<Child> start(const std::string& verb, const std::string& log, std::vector<std::string> extra = {}) {
    extra.insert(extra.begin(), {"--mode", "realtime"});
    return std::make_unique<Child>(cyclone_process(verb, run, domain, extra), std::map<std::string, std::string>{},
                                   dir.file(log));
  }
  std::string log(const std::string& name) const { return read_file(dir.file(name)); }

  TempDir dir;
  std::string run;
};

TEST(RealtimeFailure, KilledControllerBrakesWithinGracePlusOneDeadlineAndRestartResumesTracking) {
  RealtimeProbe probe(76);
  auto events = probe.subscribe<msg::Event>(transport::topics::kEvent);
  auto states = probe.subscribe<msg::JointState>(transport::topics::kJointState);

  auto plant = probe.start("plant", "plant.log", {"--wait-for-readers", "2"});
  auto controller = probe.start("controller", "controller1.log");
  // 2 s of control: the arm tracks (states carry the applied torque, non-zero under control).
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState& s) { return s.seq >= 2000 && s.tau[0] != 0.0; }, 60s))
      << probe.log("plant.log");
  events->take_all();  // start-up history (safe mode before the first command, if any)

  const std::uint64_t killed_ns = stack::monotonic_ns();
  controller->signal(SIGKILL);
  controller->wait(10);
  std::vector<msg::Event> seen;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kSafeModeEnter; }, 20s, &seen))
      << probe.log("plant.log");
  const double brake_after = (static_cast<double>(seen.back().stamp_ns) - static_cast<double>(killed_ns)) / 1e9;
  // The last command came at most a period before the kill (later only if the controller was
  // descheduled first); the plant holds it for the grace window after the missed deadline, then
  // brakes: nominally ≤ deadline + grace = 13 ms after the kill, bounded here with the allowance.
  EXPECT_GT(brake_after, 0.0);
  EXPECT_LE(brake_after, kCommandDeadline + kGrace + kBrakeAllowance) << seen.back().detail;
  // It held the last command through the whole grace window first, and no longer (the entry names
  // the periods held; one period of tolerance for where the window edge falls). Periods are the
  // plant's own count: a stall delays them but does not add any.
  const std::string& detail = seen.back().detail;
  const auto held_at = detail.find(" periods held)");
  ASSERT_NE(held_at, std::string::npos) << detail;
  const auto open = detail.rfind('(', held_at);
  ASSERT_NE(open, std::string::npos) << detail;
  const int grace_periods = static_cast<int>(std::lround(kGrace / kPeriod));
  const int held_periods = std::stoi(detail.substr(open + 1));
  EXPECT_GE(held_periods, grace_periods - 1) << detail;
  EXPECT_LE(held_periods, grace_periods + 1) << detail;
  // Order: the deadline miss is reported before the entry, and there is a single entry.
  bool missed_first = false;
  for (const auto& e : seen) {
    if (e.kind == msg::EventKind::kDeadlineMissed) missed_first = true;
    if (e.kind == msg::EventKind::kSafeModeEnter) break;
  }
  EXPECT_TRUE(missed_first);

  // Held by the brakes: q̇ = 0 in every state after the entry.
  states->take_all();
  std::vector<msg::JointState> held;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState&) { return held.size() >= 100; }, 10s, &held));
  for (const auto& s : held) EXPECT_EQ(s.qd, (std::vector<double>{0.0, 0.0})) << "seq " << s.seq;

  controller = probe.start("controller", "controller2.log");
  std::vector<msg::Event> after;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kSafeModeExit; }, 30s, &after))
      << probe.log("plant.log") << probe.log("controller2.log");
  for (const auto& e : after) EXPECT_NE(e.kind, msg::EventKind::kSafeModeEnter) << "a second entry while the controller was gone";
  std::uint64_t resumed_at = 0;
  std::vector<double> errors[2];  // |q_d − q| over the second second after the restart
  std::size_t braked = 0;          // ... of which states with q̇ = 0 (held by the brakes)
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& s) {
    if (!resumed_at) resumed_at = s.seq;
    if (s.seq >= resumed_at + 1000) {
      if (s.qd == std::vector<double>{0.0, 0.0}) ++braked;
      const double t = static_cast<double>(s.seq) * kPeriod;
      for (int i = 0; i < 2; ++i) errors[i].push_back(std::abs(0.5 * std::sin(t) - s.q[static_cast<std::size_t>(i)]));
    }
    return s.seq >= resumed_at + 2000;
  }, 60s));
  // Tracking resumed: the hold lasted seconds, so the restart error is up to 1 rad; computed
  // torque (λ = 5 /s) brings it below 0.05 rad within a second. The median over that second:
  // a stall-braked period or a lost state (best-effort) does not move it.
  for (int i = 0; i < 2; ++i) {
    ASSERT_FALSE(errors[i].empty());
    std::nth_element(errors[i].begin(), errors[i].begin() + errors[i].size() / 2, errors[i].end());
    EXPECT_LT(errors[i][errors[i].size() / 2], 0.05)
        << "joint " << i << ", from seq " << resumed_at + 1000 << ": " << errors[i].size() << " states, " << braked
        << " braked\n"
        << probe.log("plant.log") << probe.log("controller2.log");
  }
  plant->signal(SIGTERM);
  controller->signal(SIGTERM);
  EXPECT_EQ(plant->wait(20), 0);
  EXPECT_EQ(controller->wait(20), 0);
}

TEST(RealtimeFailure, NanStateGetsNoCommand) {
  RealtimeProbe probe(77);
  auto fake_plant = probe.publisher<msg::JointState>(transport::topics::kJointState);
  auto commands = probe.subscribe<msg::JointCommand>(transport::topics::kJointCommand);
  auto events = probe.subscribe<msg::Event>(transport::topics::kEvent);
  auto controller = probe.start("controller", "controller.log");
  ASSERT_TRUE(fake_plant->wait_for_matched(1, 30000ms));
  ASSERT_TRUE(commands->wait_for_matched(1, 30000ms));
  auto state = [](std::uint64_t seq, std::vector<double> q) {
    msg::JointState s;
    s.seq = seq;
    s.stamp_ns = stack::monotonic_ns();
    s.qd.assign(q.size(), 0.0);
    s.q = std::move(q);
    s.tau.assign(s.q.size(), 0.0);
    return s;
  };
  std::vector<msg::JointCommand> got;
  // Best-effort: a state can be lost on the way, so each good one is sent until answered.
  auto answered = [&](std::uint64_t seq, const std::vector<double>& q) {
    for (int i = 0; i < 100; ++i) {
      if (!fake_plant->publish(state(seq, q))) return false;
      if (wait_for(*commands, [&](const msg::JointCommand& c) { return c.state_seq == seq; }, 1s, &got)) return true;
    }
    return false;
  };
  ASSERT_TRUE(answered(0, {0.1, -0.1})) << probe.log("controller.log");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The NaN state is sent until its invalid_state event comes (so it surely arrived).
  bool reported = false;
  for (int i = 0; i < 50 && !reported; ++i) {
    ASSERT_TRUE(fake_plant->publish(state(1, {nan, 0.0})));
    reported = wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kInvalidState; }, 1s);
  }
  ASSERT_TRUE(reported) << probe.log("controller.log");
  ASSERT_TRUE(answered(2, {0.1, -0.1}));
  for (const auto& c : got) {
    EXPECT_NE(c.state_seq, 1u);
    for (double v : c.tau) EXPECT_TRUE(std::isfinite(v));
  }
  controller->signal(SIGTERM);
  EXPECT_EQ(controller->wait(20), 0);
}

// Drop 300 ms of commands and freeze the state stream for 300 ms in one 3 s realtime run
// (Cyclone): both are counted, brake the arm, and the plant recovers by itself after each.
// (The delay fault's arithmetic has its unit test in tests/nodes; here it would only be visible
// as a timing-dependent torque shift.)
TEST(RealtimeFailure, InjectedFaultsAreCountedAndRecoveredFrom) {
  constexpr int kDomain = 78;
  TempDir dir;
  write_run(dir, 3.0,
            "faults:\n"
            "  - { kind: drop_commands, at: 0.5, duration: 0.3 }\n"
            "  - { kind: freeze_state, at: 1.5, duration: 0.3 }\n",
            // Brake at the first miss: the faults test the safe-mode path (the grace window has its
            // period-by-period tests in tests/nodes/arm_test.cpp). Holding the last torque through
            // a VM stall on top of a 300 ms window let computed torque's catch-up exceed the
            // supervisor's 500 N·m limit once in two runs: an e-stop, which ends what this watches.
            "deadline_grace: 0\n");
  const int rc = run_adaptarm({"launch", write_stack(dir, kDomain, "cyclonedds", "cyclonedds"), "--grace", "5"},
                              dir.file("launch.log"), 120);
  ASSERT_EQ(rc, 0) << read_file(dir.file("launch.log"));
  const std::string stats = read_file(dir.file("plant.json"));
  // How many commands the window drops depends on how many the controller got through in it
  // (a stall of this VM that delays the controller leaves periods without a command, and those
  // have none to drop), so no count of the run can say how many it must be: 47 to 111 of 300
  // were measured at a load of 11 on the 2 cores (the old bound of 150 failed each). What is fixed: the window's periods bound the count (one a period, one
  // period of tolerance for where its edges fall), each drop is a deadline miss, and the window
  // dropped something. That every command of the window was dropped, and not applied, is shown
  // by the states below, period by period.
  constexpr long long kWindowPeriods = 300;
  const auto dropped = json_int(stats, "commands_dropped");
  std::cout << "commands dropped in the 300-period window: " << dropped << "\n";
  EXPECT_GE(dropped, 1) << stats;
  EXPECT_LE(dropped, kWindowPeriods + 1) << stats;
  EXPECT_LE(dropped, json_int(stats, "deadline_misses")) << stats;

  const report::DecodedRecording rec = report::load_recording(dir.file("run.mcap"));
  // The fault windows are the plant's own periods (t = seq × period), so these checks go by seq
  // and by the order of the plant's stamps, never by wall-clock windows: a stall delays a
  // period's stamp but does not change its seq, and the plant stamps its states and events on one
  // thread in the order it acts. One period of tolerance at each edge of a window (where
  // k × period falls against its end points in floating point). Stalls of this VM brake the arm
  // on their own anywhere (and may have it braked already when a window opens), so what is
  // asserted is that the arm was braked in each window and came back after it, not how often it
  // entered or left safe mode.
  std::map<std::uint64_t, const msg::JointState*> by_seq;  // re-sent copies are equal
  for (const auto& st : rec.joint_states) by_seq.emplace(st.seq, &st);
  const auto commanded = [](const msg::JointState& st) { return st.tau != std::vector<double>{0.0, 0.0}; };

  // Drop window, steps 500..799: the states they publish, seq 501..800, all come from a braked
  // arm (hold: q̇ = 0 and τ = 0; a command of computed torque applied to this arm is never
  // exactly 0, gravity alone asks for tens of N·m). The controller did answer those states, so
  // there were commands to drop.
  constexpr std::uint64_t kDropFirst = 502, kDropLast = 799;
  int braked_states = 0;
  for (auto it = by_seq.lower_bound(kDropFirst); it != by_seq.end() && it->first <= kDropLast; ++it) {
    ++braked_states;
    EXPECT_FALSE(commanded(*it->second)) << "state " << it->first << ": a command applied in the drop window";
    EXPECT_EQ(it->second->qd, (std::vector<double>{0.0, 0.0})) << "state " << it->first;
  }
  EXPECT_GT(braked_states, 0) << "no state of the drop window recorded: nothing shows the drop";
  const auto answered_in_drop_window = std::count_if(rec.joint_commands.begin(), rec.joint_commands.end(), [](const msg::JointCommand& c) {
    return c.state_seq >= kDropFirst && c.state_seq <= kDropLast;
  });
  EXPECT_GT(answered_in_drop_window, 0) << "no command recorded for a state of the drop window: nothing was there to drop";

  // Freeze window, seq 1500..1799: no state of it was published, so none was recorded and no
  // command answers one.
  constexpr std::uint64_t kFrozenFirst = 1501, kFrozenLast = 1798;
  for (const auto& st : rec.joint_states) {
    EXPECT_FALSE(st.seq >= kFrozenFirst && st.seq <= kFrozenLast) << "frozen state " << st.seq << " was published";
  }
  for (const auto& c : rec.joint_commands) {
    EXPECT_FALSE(c.state_seq >= kFrozenFirst && c.state_seq <= kFrozenLast) << "command for frozen state " << c.state_seq;
  }
  // ... and the arm was braked in it: between the last state before it and the first after it,
  // the plant's safe-mode events (in stamp order) have it in safe mode at some point.
  std::vector<std::pair<std::uint64_t, bool>> safe_events;  // (stamp, entered)
  for (const auto& e : rec.events) {
    if (e.kind == msg::EventKind::kSafeModeEnter || e.kind == msg::EventKind::kSafeModeExit) {
      safe_events.emplace_back(e.stamp_ns, e.kind == msg::EventKind::kSafeModeEnter);
    }
  }
  std::sort(safe_events.begin(), safe_events.end());
  const auto before_freeze = by_seq.upper_bound(kFrozenFirst - 1);
  const auto after_freeze = by_seq.lower_bound(kFrozenLast + 1);
  ASSERT_NE(before_freeze, by_seq.begin()) << "no state recorded before the freeze";
  ASSERT_NE(after_freeze, by_seq.end()) << "no state recorded after the freeze";
  const std::uint64_t from = std::prev(before_freeze)->second->stamp_ns, to = after_freeze->second->stamp_ns;
  bool safe = false, braked_in_freeze = false;
  for (const auto& [stamp, entered] : safe_events) {
    if (stamp <= from) safe = entered;
    else if (stamp < to && entered) braked_in_freeze = true;
  }
  EXPECT_TRUE(safe || braked_in_freeze) << "the arm was not in safe mode between state " << std::prev(before_freeze)->first
                                        << " and state " << after_freeze->first << " (the freeze)";

  // Recovered by itself after each window, before the next: commands applied again.
  const auto commanded_between = [&](std::uint64_t first, std::uint64_t last) {
    for (auto it = by_seq.lower_bound(first); it != by_seq.end() && it->first <= last; ++it) {
      if (commanded(*it->second)) return true;
    }
    return false;
  };
  EXPECT_TRUE(commanded_between(kDropLast + 2, kFrozenFirst - 1)) << "no command applied between the drop and the freeze";
  EXPECT_TRUE(commanded_between(kFrozenLast + 2, 3000)) << "no command applied after the freeze";
}

}  // namespace
}  // namespace adaptarm::testing
