// What the README promises of the processes, checked on real `adaptarm` processes over Cyclone
// DDS on loopback (each test on a domain of its own), with this test as the missing peer where a
// fake one makes the case deterministic:
//   * the plant clamps every command to the arm's effort limits (its URDF's);
//   * `param set` is accepted by a running controller at a step it names, and `param get`
//     shows the new value; `param set` of the plant's safe_mode and damping and of the supervisor's estop work over
//     the wire: the operator e-stop brakes the arm with the damping set (τ = −D q̇), and clearing
//     it lets commands through again;
//   * the supervisor e-stops on a torque and on a position limit, naming limit, joint and value,
//     and its run ends failed (exit 2);
//   * `launch` stops the whole stack cleanly on SIGINT (exit 0, the recording closed), and on a
//     process that crashes (not an e-stop) stops the others and exits 1 naming it;
//   * a SIGKILLed `adaptarm record` leaves a readable file whose states are a gap-free prefix of
//     the run, equal to `sim`, short of the run by at most the open chunk.
#include <signal.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

using namespace std::chrono_literals;
constexpr double kPeriod = 1e-3;

/// The paper arm with the given safety/effort lines, under computed torque on q_d = 0.5 sin t
/// (no adaptive start-up transient: the loop, not the law, is under test). Returns the run file.
std::string write_run(const TempDir& dir, double duration, const std::string& robot_extra = "",
                      const std::string& controller = "computed_torque") {
  std::ofstream robot(dir.file("robot.yaml"));
  robot << "name: two_link_test\nmodel: two_link_paper\n"
        << "two_link: { m1: 3.0, m2: 2.0, l1: 0.8, l2: 1.0, g: 10.0 }\n"
        << "friction: { coulomb: 0.5, viscous: 0.0 }\n"
        << (robot_extra.empty() ? "safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0 }\neffort_limit: 500.0\n"
                                : robot_extra);
  std::ofstream sc(dir.file("scenario.yaml"));
  sc << "name: promises\nduration: " << duration << "\n"
     << "initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }\n"
     << "trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }\n"
     << "metrics: { window_start: 0.0 }\n";
  std::ofstream run(dir.file("run.yaml"));
  run << "robot: " << dir.file("robot.yaml") << "\ncontroller: " << config_dir() << "/controllers/" << controller
      << ".yaml\nscenario: " << dir.file("scenario.yaml") << "\ncontrol_period: " << kPeriod << "\n";
  return dir.file("run.yaml");
}


std::string mode_name(transport::ClockMode m) { return m == transport::ClockMode::kLockstep ? "lockstep" : "realtime"; }

/// `adaptarm VERB` of `run` on the peer's domain and mode, output to dir/LOG.
std::unique_ptr<Child> start(const Peer& peer, const TempDir& dir, const std::string& verb, const std::string& run,
                             const std::string& log, std::vector<std::string> extra = {}) {
  extra.insert(extra.begin(), {"--mode", mode_name(peer.stack.mode)});
  return std::make_unique<Child>(cyclone_process(verb, run, peer.domain, extra), std::map<std::string, std::string>{},
                                 dir.file(log));
}

/// `adaptarm param ARGS… --dds cyclonedds --domain D`; its output in `out`.
int param(const TempDir& dir, int domain, std::vector<std::string> args, std::string& out) {
  static int n = 0;
  const std::string log = dir.file("param" + std::to_string(++n) + ".log");
  args.insert(args.begin(), "param");
  for (const std::string a : {"--dds", "cyclonedds", "--domain"}) args.push_back(a);
  args.push_back(test_domain_text(domain));
  args.insert(args.end(), {"--timeout", "30"});
  const int rc = run_adaptarm(args, log, 60);
  out = read_file(log);
  return rc;
}

msg::JointState state(std::uint64_t seq, std::vector<double> q, std::vector<double> tau = {0.0, 0.0}) {
  msg::JointState s;
  s.seq = seq;
  s.stamp_ns = stack::step_stamp_ns(seq, kPeriod);
  s.qd.assign(q.size(), 0.0);
  s.q = std::move(q);
  s.tau = std::move(tau);
  return s;
}

// ---- the plant ---------------------------------------------------------------------------------

// A lockstep plant of the paper arm's URDF twin with 50 N·m effort limits in its URDF, answered
// by this test with torques far past them: the torque it applies (each state carries it) is the
// limit, sign kept, on every joint.
TEST(PlantPromises, ClampsEveryCommandToTheEffortLimits) {
  TempDir dir;
  Peer peer(61, transport::ClockMode::kLockstep);
  std::string urdf = read_file(config_dir() + "/robots/two_link_paper.urdf");
  for (const std::string joint : {"<joint name=\"shoulder\"", "<joint name=\"elbow\""}) {
    const auto at = urdf.find("</joint>", urdf.find(joint));
    ASSERT_NE(at, std::string::npos) << joint;
    urdf.insert(at, "<limit effort=\"50\" velocity=\"100\"/>\n  ");
  }
  std::ofstream(dir.file("arm.urdf")) << urdf;
  const std::string run = write_run(dir, 0.05,
                                    "safety: { torque: 5000.0, velocity: 200.0, tracking_error: 20.0 }\n");
  std::ofstream(dir.file("robot.yaml")) << "name: two_link_clamped\nmodel: urdf\nurdf: { file: " << dir.file("arm.urdf")
                                        << ", base_link: base_link, tip_link: tip, gravity: [0, 0, -10] }\n"
                                        << "friction: { coulomb: 0.5, viscous: 0.0 }\n"
                                        << "safety: { torque: 5000.0, velocity: 200.0, tracking_error: 20.0 }\n";
  auto states = peer.subscribe<msg::JointState>(transport::topics::kJointState);
  auto commands = peer.publisher<msg::JointCommand>(transport::topics::kJointCommand);
  auto plant = start(peer, dir, "plant", run, "plant.log", {"--wait-for-readers", "1"});
  const std::vector<std::vector<double>> asked = {{1e4, -1e4}, {-75.0, 60.0}, {49.0, -51.0}};
  const std::vector<std::vector<double>> applied = {{50.0, -50.0}, {-50.0, 50.0}, {49.0, -50.0}};
  std::vector<msg::JointState> seen;
  // Each state is answered once (lockstep: the plant steps on the answer and re-sends a state it
  // has no answer for; a repeat is answered from the same table, as the controller's cache does).
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& s) {
    msg::JointCommand c;
    c.seq = s.seq;
    c.state_seq = s.seq;
    c.stamp_ns = s.stamp_ns;
    c.tau = asked[s.seq % asked.size()];
    EXPECT_TRUE(commands->publish(c));
    return s.seq >= 50;  // the run's last state (0.05 s)
  }, 60s, &seen)) << read_file(dir.file("plant.log"));
  // State k+1 carries the torque applied over period k: the clamp of command k.
  int checked = 0;
  for (const auto& s : seen) {
    if (s.seq == 0) continue;
    EXPECT_EQ(s.tau, applied[(s.seq - 1) % applied.size()]) << "state " << s.seq;
    ++checked;
  }
  EXPECT_GE(checked, 30);
  EXPECT_EQ(plant->wait(30), 0) << read_file(dir.file("plant.log"));
}

// `param set` accepted on a running controller (the answer names the step it took effect at),
// and the operator e-stop set over the wire, with the plant's safe mode set over the wire first:
// `param set plant safe_mode 1` (damping) and `damping 7`, then `param set supervisor estop 1`:
// the supervisor reports the e-stop, the plant enters safe mode for it and applies τ = −7 q̇ of
// the previous period on every joint (the arm coasts down), and `estop 0` lets the controller's
// commands through again.
TEST(PlantPromises, SafeModeDampingAndOperatorEstopSetOverTheWire) {
  TempDir dir;
  Peer peer(62, transport::ClockMode::kRealtime);
  // Limits the realtime start-up (a stall of this VM while the arm is held) cannot reach: only the
  // operator e-stop may stop this run.
  const std::string run =
      write_run(dir, 1000, "safety: { torque: 5000.0, velocity: 200.0, tracking_error: 20.0 }\neffort_limit: 500.0\n");
  auto events = peer.subscribe<msg::Event>(transport::topics::kEvent);
  auto states = peer.subscribe<msg::JointState>(transport::topics::kJointState);
  auto plant = start(peer, dir, "plant", run, "plant.log", {"--wait-for-readers", "3"});
  auto controller = start(peer, dir, "controller", run, "controller.log");
  auto supervisor = start(peer, dir, "supervisor", run, "supervisor.log", {"--expect", "2"});
  auto logs = [&] {
    return read_file(dir.file("plant.log")) + read_file(dir.file("controller.log")) + read_file(dir.file("supervisor.log"));
  };
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState& s) { return s.seq >= 1000 && s.tau[0] != 0.0; }, 60s)) << logs();

  std::uint64_t running_at = 0;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& s) { running_at = s.seq; return true; }, 10s));
  // The accepted path of `param set` on a running controller: the answer names the value and the
  // step it took effect at (after the state just seen), and `param get` then shows it.
  std::string out;
  ASSERT_EQ(param(dir, peer.domain, {"set", "controller", "K", "30", "30"}, out), 0) << out << logs();
  std::smatch applied;
  ASSERT_TRUE(std::regex_search(out, applied, std::regex(R"(accepted: controller\.K = \[30, 30\] N·m·s/rad, applied at step (\d+))")))
      << out;
  EXPECT_GE(std::stoull(applied[1].str()), running_at) << out;
  ASSERT_EQ(param(dir, peer.domain, {"get", "controller", "K"}, out), 0) << out;
  EXPECT_NE(out.find("  K = [30, 30] N·m·s/rad"), std::string::npos) << out;

  ASSERT_EQ(param(dir, peer.domain, {"set", "plant", "safe_mode", "1"}, out), 0) << out << logs();
  EXPECT_NE(out.find("accepted: plant.safe_mode = [1], applied at step "), std::string::npos) << out;  // (no unit)
  ASSERT_EQ(param(dir, peer.domain, {"set", "plant", "damping", "7"}, out), 0) << out << logs();
  EXPECT_NE(out.find("accepted: plant.damping = [7] N·m·s/rad, applied at step "), std::string::npos) << out;
  events->take_all();
  ASSERT_EQ(param(dir, peer.domain, {"set", "supervisor", "estop", "1"}, out), 0) << out << logs();
  EXPECT_NE(out.find("accepted: supervisor.estop = [1], applied at step "), std::string::npos) << out;

  // The supervisor reports the e-stop; the plant brakes for it (an entry "e-stop", unless a stall
  // of this VM had braked it a moment before: then it stays braked).
  std::vector<msg::Event> seen;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) {
    return e.kind == msg::EventKind::kEstop && e.detail == "requested (parameter estop = 1)";
  }, 20s, &seen)) << logs();
  // The plant takes the e-stop at its next period: 50 periods of slack before checking.
  states->take_all();
  std::vector<msg::JointState> slack;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState&) { return slack.size() >= 50; }, 20s, &slack));

  // In safe mode: each state's applied torque is −7 × the previous state's q̇.
  states->take_all();
  std::vector<msg::JointState> braked;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState&) { return braked.size() >= 300; }, 20s, &braked));
  int pairs = 0;
  bool moving = false;
  for (std::size_t k = 1; k < braked.size(); ++k) {
    if (braked[k].seq != braked[k - 1].seq + 1) continue;  // best-effort: a lost state breaks a pair
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_DOUBLE_EQ(braked[k].tau[j], -7.0 * braked[k - 1].qd[j]) << "state " << braked[k].seq << " joint " << j;
      moving = moving || braked[k - 1].qd[j] != 0.0;
    }
    ++pairs;
  }
  EXPECT_GE(pairs, 100);
  EXPECT_TRUE(moving) << "the arm stood still: damping and brakes cannot be told apart";

  ASSERT_EQ(param(dir, peer.domain, {"set", "supervisor", "estop", "0"}, out), 0) << out << logs();
  std::vector<msg::Event> after;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kSafeModeExit; }, 20s, &after))
      << logs();
  EXPECT_TRUE(std::any_of(after.begin(), after.end(), [](const msg::Event& e) { return e.kind == msg::EventKind::kEstopClear; }));
  for (auto* p : {plant.get(), controller.get(), supervisor.get()}) p->signal(SIGTERM);
  EXPECT_EQ(plant->wait(20), 0);
  EXPECT_EQ(controller->wait(20), 0);
  supervisor->wait(20);  // (a run cut short by the test: its verdict is not what this checks)
}

// ---- the supervisor -----------------------------------------------------------------------------

struct LimitCase {
  std::string name;
  std::string safety;            // the robot file's safety line
  msg::JointState breach;        // the state that breaks it (seq 3)
  std::string limit;             // how the e-stop names it (the start of its detail)
  std::int32_t joint;
  double value, bound;
};

void PrintTo(const LimitCase& c, std::ostream* os) { *os << c.name; }

class SupervisorLimits : public ::testing::TestWithParam<LimitCase> {};

// A lockstep supervisor fed by this test as the plant: states within the limits, then one that
// breaks a limit, then the run's last state. It e-stops once, naming the limit, the joint and the
// value, and exits 2 with the e-stop as its verdict.
TEST_P(SupervisorLimits, EstopsNamingTheLimitJointAndValue) {
  const LimitCase c = GetParam();
  TempDir dir;
  Peer peer(c.name == "torque" ? 63 : 64, transport::ClockMode::kLockstep);
  const std::string run = write_run(dir, 0.01, c.safety + "effort_limit: 5000.0\n");
  auto events = peer.subscribe<msg::Event>(transport::topics::kEvent);
  auto plant = peer.publisher<msg::JointState>(transport::topics::kJointState);
  auto supervisor = start(peer, dir, "supervisor", run, "supervisor.log", {"--expect", "1"});
  ASSERT_TRUE(plant->wait_for_matched(1, 30000ms)) << read_file(dir.file("supervisor.log"));
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kRunStart; }, 30s))
      << read_file(dir.file("supervisor.log"));
  for (std::uint64_t k = 0; k < 3; ++k) ASSERT_TRUE(plant->publish(state(k, {0.1, -0.1})));
  ASSERT_TRUE(plant->publish(c.breach));
  for (std::uint64_t k = 4; k <= 10; ++k) ASSERT_TRUE(plant->publish(state(k, {0.1, -0.1})));
  std::vector<msg::Event> seen;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kEstop; }, 30s, &seen))
      << read_file(dir.file("supervisor.log"));
  const msg::Event& e = seen.back();
  EXPECT_EQ(e.joint, c.joint);
  EXPECT_EQ(e.value, c.value);
  EXPECT_EQ(e.limit, c.bound);
  EXPECT_EQ(e.detail.rfind(c.limit, 0), 0u) << e.detail;
  EXPECT_EQ(supervisor->wait(30), 2) << read_file(dir.file("supervisor.log"));
  const std::string log = read_file(dir.file("supervisor.log"));
  EXPECT_NE(log.find("e-stop at step 3"), std::string::npos) << log;
}

INSTANTIATE_TEST_SUITE_P(
    OverDds, SupervisorLimits,
    ::testing::Values(
        LimitCase{"torque", "safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0 }\n",
                  state(3, {0.1, -0.1}, {0.0, -612.5}), "torque limit on joint 2: |τ| = 612.5 N·m > 500", 1, 612.5,
                  500.0},
        LimitCase{"position", "safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0, position_min: [-1.0, -1.0], "
                              "position_max: [1.0, 1.0] }\n",
                  state(3, {1.25, -0.1}), "position_max limit on joint 1: q = 1.25", 0, 1.25, 1.0}),
    [](const auto& param_info) { return param_info.param.name; });

// ---- launch ------------------------------------------------------------------------------------

/// recorder + plant + controller (+ supervisor when `supervised`), realtime, on `domain`.
std::string write_stack(const TempDir& dir, int domain, const std::string& run) {
  const std::string path = dir.file("stack.yaml");
  std::ofstream g(path);
  g << "name: promises\n"
    << "defaults: { run: " << run << ", domain: \"" << test_domain(domain) << "\", dds: cyclonedds, mode: realtime }\n"
    << "processes:\n"
    << "  - { name: recorder, verb: record, args: [--output, " << dir.file("run.mcap") << "] }\n"
    << "  - { name: plant, verb: plant, args: [--wait-for-readers, \"3\"] }\n"
    << "  - { name: controller, verb: controller }\n";
  return path;
}

/// The pid of `launch`'s child whose command line has the verb `verb`.
pid_t launched_child(pid_t launch, const std::string& verb) {
  std::ifstream children("/proc/" + std::to_string(launch) + "/task/" + std::to_string(launch) + "/children");
  for (pid_t pid; children >> pid;) {
    std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline");
    std::string args((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    std::vector<std::string> argv;
    std::stringstream ss(args);
    for (std::string a; std::getline(ss, a, '\0');) argv.push_back(a);
    if (argv.size() > 1 && argv[1] == verb) return pid;
  }
  return -1;
}

bool indexed_recording(const std::string& path) {
  try {
    return recorder::McapReader::open(path).mode() == recorder::ReadMode::Indexed;
  } catch (const std::exception&) {
    return false;
  }
}

// `adaptarm launch` of a realtime stack of a 1000 s run on `peer`'s domain (the test's reader of
// its states beside it), once the arm is tracking: a state past step 1000 with a command.
struct TrackingStack {
  std::unique_ptr<transport::Subscriber<msg::JointState>> states;
  std::unique_ptr<Child> launch;  // null (and a test failure) when it never tracked
  pid_t plant = -1;               // the launched plant process
};
TrackingStack launch_tracking_stack(const TempDir& dir, Peer& peer) {
  TrackingStack stack;
  const std::string run = write_run(dir, 1000);
  stack.states = peer.subscribe<msg::JointState>(transport::topics::kJointState);
  stack.launch = std::make_unique<Child>(
      std::vector<std::string>{adaptarm_exe(), "launch", write_stack(dir, peer.domain, run), "--grace", "10"},
      std::map<std::string, std::string>{}, dir.file("launch.log"));
  if (!wait_for(*stack.states, [](const msg::JointState& s) { return s.seq >= 1000 && s.tau[0] != 0.0; }, 60s)) {
    ADD_FAILURE() << "the launched stack never tracked\n" << read_file(dir.file("launch.log"));
    stack.launch.reset();
    return stack;
  }
  stack.plant = launched_child(stack.launch->pid(), "plant");
  if (stack.plant <= 0) {
    ADD_FAILURE() << "launch has no plant process\n" << read_file(dir.file("launch.log"));
    stack.launch.reset();
  }
  return stack;
}

// After launch exited, however the run ended: the plant is gone and the recorder closed its file
// (summary and index written).
void expect_stopped_cleanly(const TempDir& dir, pid_t plant, const std::string& launch_log) {
  EXPECT_NE(::kill(plant, 0), 0) << "the plant outlived launch";
  EXPECT_TRUE(indexed_recording(dir.file("run.mcap"))) << "the recorder did not close its file\n" << launch_log;
}

// Ctrl-C: every process is stopped (SIGTERM) and stops cleanly, the recorder closes its file
// (summary and index written), and launch exits 0: nobody failed.
TEST(LaunchPromises, SigintStopsEveryProcessCleanly) {
  TempDir dir;
  Peer peer(65, transport::ClockMode::kRealtime);
  const TrackingStack stack = launch_tracking_stack(dir, peer);
  ASSERT_TRUE(stack.launch);
  stack.launch->signal(SIGINT);
  EXPECT_EQ(stack.launch->wait(60), 0) << read_file(dir.file("launch.log"));
  const std::string log = read_file(dir.file("launch.log"));
  EXPECT_EQ(log.find("FAILED"), std::string::npos) << log;
  expect_stopped_cleanly(dir, stack.plant, log);
}

// A process that crashes mid-run (the controller, SIGSEGV: not an e-stop) fails the run: launch
// stops the others, names the crashed process and its signal, and exits 1 (2 is an e-stop's).
TEST(LaunchPromises, ACrashedProcessStopsTheStackAndFailsTheRun) {
  TempDir dir;
  Peer peer(66, transport::ClockMode::kRealtime);
  const TrackingStack stack = launch_tracking_stack(dir, peer);
  ASSERT_TRUE(stack.launch);
  const pid_t controller = launched_child(stack.launch->pid(), "controller");
  ASSERT_GT(controller, 0) << read_file(dir.file("launch.log"));
  ASSERT_EQ(::kill(controller, SIGSEGV), 0);
  EXPECT_EQ(stack.launch->wait(60), 1) << read_file(dir.file("launch.log"));
  const std::string log = read_file(dir.file("launch.log"));
  EXPECT_NE(log.find("[launch] FAILED controller: killed by signal 11"), std::string::npos) << log;
  EXPECT_NE(log.find("[launch] run failed: controller: killed by signal 11"), std::string::npos) << log;
  expect_stopped_cleanly(dir, stack.plant, log);
}

// ---- the recorder ------------------------------------------------------------------------------

// `adaptarm record` SIGKILLed mid-run (16 KiB chunks, so the run spans many): the file opens
// (recovered without its summary), `adaptarm info` reads it, and its states are seq 0 … K with
// no gap, each equal to `sim` of the run, K short of what the plant had sent by at most the
// states one chunk holds.
TEST(RecorderPromises, SigkillLeavesAGapFreePrefixEqualToSim) {
  TempDir dir;
  Peer peer(67, transport::ClockMode::kLockstep);
  const std::string run = write_run(dir, 20, "", "rbf_smc");
  auto states = peer.subscribe<msg::JointState>(transport::topics::kJointState);
  auto recorder = start(peer, dir, "record", run, "recorder.log", {"-o", dir.file("run.mcap"), "--chunk-size", "16384"});
  auto controller = start(peer, dir, "controller", run, "controller.log", {"--wait-for-readers", "2"});
  auto plant = start(peer, dir, "plant", run, "plant.log", {"--wait-for-readers", "3", "--wait-for-truth-readers", "1"});
  std::uint64_t sent = 0;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& s) { sent = std::max(sent, s.seq); return s.seq >= 4000; }, 90s))
      << read_file(dir.file("plant.log")) << read_file(dir.file("recorder.log"));
  recorder->signal(SIGKILL);
  EXPECT_EQ(recorder->wait(10), 128 + SIGKILL);
  plant->signal(SIGTERM);
  controller->signal(SIGTERM);
  plant->wait(20);
  controller->wait(20);

  std::string info;
  ASSERT_EQ(run_adaptarm({"info", dir.file("run.mcap")}, dir.file("info.log"), 60), 0) << read_file(dir.file("info.log"));
  std::set<std::uint64_t> seqs;
  for (const auto& s : read_topic<msg::JointState>(dir.file("run.mcap"), "adaptarm/joint_state")) seqs.insert(s.seq);
  ASSERT_FALSE(seqs.empty());
  const std::uint64_t last = *seqs.rbegin();
  EXPECT_EQ(*seqs.begin(), 0u);
  EXPECT_EQ(seqs.size(), last + 1) << "gaps in the recovered states (0 … " << last << ")";
  // A chunk of 16 KiB holds fewer than 16384 / 100 states (a 2-joint state is > 100 bytes
  // of CDR and record headers, and the other topics share the chunk).
  EXPECT_GE(last + 16384 / 100, sent) << "recovered up to " << last << " of " << sent;
  const SimComparison c = compare_with_sim(run, dir.file("run.mcap"), static_cast<double>(last) * kPeriod);
  EXPECT_TRUE(c.equal()) << c.summary();
}

}  // namespace
}  // namespace adaptarm::testing
