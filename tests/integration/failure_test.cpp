// Failure behaviour over real DDS (SPEC §3.2, §11): a killed controller puts the plant in safe
// mode at its first missed deadline and a restarted one resumes tracking; a NaN or wrong-size
// state never produces a command.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adaptarm/nodes/node_support.hpp"
#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

using namespace std::chrono_literals;

// A lockstep process of the paper's nominal run on `domain`.
std::vector<std::string> process(const std::string& verb, int domain, std::vector<std::string> extra) {
  extra.insert(extra.begin(), {"--lockstep-deadline", "0.5"});
  return cyclone_process(verb, config_dir() + "/runs/paper_nominal.yaml", domain, extra);
}

TEST(Failure, KilledControllerPutsPlantInSafeModeAndRestartResumesTracking) {
  constexpr int kDomain = 71;
  TempDir dir;
  Peer peer(kDomain, transport::ClockMode::kLockstep);  // 1 ms
  auto events = peer.subscribe<msg::Event>(transport::topics::kEvent);
  auto states = peer.subscribe<msg::JointState>(transport::topics::kJointState);

  Child plant(process("plant", kDomain, {"--duration", "1000", "--wait-for-readers", "2"}), {}, dir.file("plant.log"));
  auto controller = std::make_unique<Child>(process("controller", kDomain, {}), std::map<std::string, std::string>{},
                                            dir.file("controller1.log"));
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState& s) { return s.seq >= 500; }, 60s))
      << read_file(dir.file("plant.log"));

  controller->signal(SIGKILL);
  controller->wait(10);
  std::vector<msg::Event> seen;
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kSafeModeEnter; }, 20s, &seen))
      << read_file(dir.file("plant.log"));
  // "Within one deadline": the first missed deadline is the one that switches to safe mode.
  std::vector<double> misses_before;
  for (const auto& e : seen) {
    if (e.kind == msg::EventKind::kDeadlineMissed) misses_before.push_back(e.value);
  }
  ASSERT_EQ(misses_before.size(), 1u);
  EXPECT_EQ(misses_before[0], 1.0);
  // Safe mode began at the state the event is stamped with (lockstep: seq · 1 ms).
  std::uint64_t safe_from = 0;
  for (const auto& e : seen) {
    if (e.kind == msg::EventKind::kSafeModeEnter) safe_from = e.stamp_ns / 1'000'000;
  }

  // While the controller is gone the brakes hold the arm: every later state has q̇ = 0 and τ = 0.
  std::vector<msg::JointState> held;
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState&) { return true; }, 10s, &held));
  states->take_all();
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState&) { return true; }, 10s, &held));
  std::size_t braked = 0;
  for (const auto& s : held) {
    if (s.seq <= safe_from) continue;  // written before the switch
    ++braked;
    EXPECT_EQ(s.qd, (std::vector<double>{0.0, 0.0})) << "state " << s.seq;
    EXPECT_EQ(s.tau, (std::vector<double>{0.0, 0.0})) << "state " << s.seq;
  }
  EXPECT_GT(braked, 0u) << "no state after the switch to safe mode was seen";

  controller = std::make_unique<Child>(process("controller", kDomain, {}), std::map<std::string, std::string>{},
                                       dir.file("controller2.log"));
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kSafeModeExit; }, 30s))
      << read_file(dir.file("plant.log")) << read_file(dir.file("controller2.log"));
  std::uint64_t resumed_at = 0;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& s) {
    if (!resumed_at) resumed_at = s.seq;
    return s.seq >= resumed_at + 2000;
  }, 60s));
  const auto last = states->take_all();
  std::optional<msg::JointState> s;
  ASSERT_TRUE(wait_for(*states, [&](const msg::JointState& m) { s = m; return true; }, 10s));
  // Tracking resumed: 2 s of simulated time after the restart the error to q_d = 0.5 sin t is
  // back to the RBF-SMC's transient level (the nominal run is below 0.01 rad after 1 s; the hold
  // lasted only a few periods of simulated time, so the restart error is of that order too).
  const double t = static_cast<double>(s->seq) * 1e-3;
  for (int i = 0; i < 2; ++i) EXPECT_LT(std::abs(0.5 * std::sin(t) - s->q[i]), 0.05) << "joint " << i;
  EXPECT_NE(s->tau, (std::vector<double>{0.0, 0.0}));
  (void)last;
  plant.signal(SIGTERM);
  controller->signal(SIGTERM);
  // The lockstep run stepped without commands: it deviated from `sim`, and says so.
  EXPECT_EQ(plant.wait(20), 3) << read_file(dir.file("plant.log"));
  EXPECT_NE(read_file(dir.file("plant.log")).find("the run deviated from lockstep"), std::string::npos);
  EXPECT_EQ(controller->wait(20), 0);
}

// A stack whose processes never all come does not hang: the plant, the supervisor and the controller give up
// after --start-timeout with exit 4, naming the roles of the roster they are still waiting for.
// Alone on their domain, nobody can ever join them: the timeout is certain, whatever the load.
TEST(Failure, AStackThatNeverAssemblesFailsNamingWhoIsMissing) {
  constexpr int kDomain = 79;
  TempDir dir;
  const std::string run = config_dir() + "/runs/paper_nominal.yaml";
  // `adaptarm VERB` alone on the domain with a 1 s start timeout: it must exit 4 saying so; its log.
  auto alone = [&](const std::string& verb, std::vector<std::string> args,
                   const std::map<std::string, std::string>& env = {}) {
    args.insert(args.begin(), {verb, "--run", run, "--dds", "cyclonedds", "--domain", test_domain_text(kDomain),
                               "--start-timeout", "1"});
    const int rc = run_adaptarm(args, dir.file(verb + ".log"), 60, env);
    const std::string log = read_file(dir.file(verb + ".log"));
    EXPECT_EQ(rc, stack::kStartTimeoutExitCode) << log;
    EXPECT_NE(log.find("the stack did not assemble within 1 s"), std::string::npos) << log;
    return log;
  };
  const std::string plant_log =
      alone("plant", {"--wait-for-supervisor"}, {{"ADAPTARM_ROSTER", "recorder,supervisor,plant,controller"}});
  EXPECT_NE(plant_log.find("joint_state 0 of 3 readers (roster: controller, supervisor, recorder)"), std::string::npos)
      << plant_log;
  EXPECT_NE(plant_log.find("plant_truth 0 of 1 readers (roster: recorder)"), std::string::npos) << plant_log;
  EXPECT_NE(plant_log.find("no run_start and schedule yet (supervisor)"), std::string::npos) << plant_log;

  // The supervisor and the controller on their own, the roster given on the command line.
  const std::string supervisor_log = alone("supervisor", {"--roster", "supervisor,plant,controller"});
  EXPECT_NE(supervisor_log.find("event 0 of 2 readers (roster: plant, controller)"), std::string::npos) << supervisor_log;
  const std::string controller_log = alone("controller", {"--roster", "plant,controller,recorder"});
  EXPECT_NE(controller_log.find("joint_command 0 of 2 readers (roster: plant, recorder); controller_status 0 of 1 readers "
                                "(roster: recorder)"),
            std::string::npos)
      << controller_log;

  // A roster entry that is no role is refused by name.
  const int bad_rc = run_adaptarm({"plant", "--run", run, "--domain", test_domain_text(kDomain), "--roster", "plant,robot"},
                                  dir.file("bad.log"), 60);
  EXPECT_NE(bad_rc, 0);
  EXPECT_NE(read_file(dir.file("bad.log")).find("'robot' is no role"), std::string::npos) << read_file(dir.file("bad.log"));
}

// A lockstep plant started by hand (no launcher to stop it) whose controller leaves: once the
// joint_command writer has been gone for a lockstep deadline nothing can answer, and the plant
// ends the run as a deviated one (exit 3) instead of stepping braked once per deadline for hours.
TEST(Failure, AHandStartedLockstepPlantWhoseControllerLeftExitsAsDeviated) {
  constexpr int kDomain = 96;
  TempDir dir;
  Peer peer(kDomain, transport::ClockMode::kLockstep);
  auto states = peer.subscribe<msg::JointState>(transport::topics::kJointState);
  Child plant(process("plant", kDomain, {"--duration", "1000", "--wait-for-readers", "2"}), {}, dir.file("plant.log"));
  Child controller(process("controller", kDomain, {}), {}, dir.file("controller.log"));
  ASSERT_TRUE(wait_for(*states, [](const msg::JointState& s) { return s.seq >= 500; }, 60s))
      << read_file(dir.file("plant.log"));
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait(20), 0) << read_file(dir.file("controller.log"));
  // 1000 s of run left: only the plant's own decision can end it within the wait.
  EXPECT_EQ(plant.wait(60), 3) << read_file(dir.file("plant.log"));
  const std::string log = read_file(dir.file("plant.log"));
  EXPECT_NE(log.find("the controller is gone"), std::string::npos) << log;
  EXPECT_NE(log.find("the run deviated from lockstep"), std::string::npos) << log;
}

namespace {
/// The pid of the child of `parent` whose command line contains `word`; -1 if none.
pid_t child_running(pid_t parent, const std::string& word) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string stat = read_file(entry.path().string() + "/stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid != parent) continue;
    std::string cmdline = read_file(entry.path().string() + "/cmdline");
    if (cmdline.find(word) != std::string::npos) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}
}  // namespace

// A launched realtime Fast DDS stack whose recorder is SIGKILLed: the run fails (launch exits
// non-zero), and plant and controller stop within the grace after SIGTERM although the dead
// recorder's readers stay matched (lease) and never acknowledge their last samples.
TEST(Failure, ALaunchedStackWhoseRecorderWasKilledStopsWithinTheGrace) {
  constexpr int kDomain = 97;
  TempDir dir;
  {
    std::ofstream stack(dir.file("stack.yaml"));
    stack << "name: recorder_killed\n"
          << "defaults: { run: " << config_dir() << "/runs/paper_nominal.yaml, domain: \"" << test_domain(kDomain)
          << "\", mode: realtime, dds: fastdds }\n"
          << "processes:\n"
          << "  - { name: recorder, verb: record, args: [--output, " << dir.file("run.mcap") << "] }\n"
          << "  - { name: supervisor, verb: supervisor, ends_run: true }\n"
          << "  - { name: plant, verb: plant, args: [--wait-for-supervisor] }\n"
          << "  - { name: controller, verb: controller }\n";
  }
  Child launch({adaptarm_exe(), "launch", dir.file("stack.yaml")}, {}, dir.file("launch.log"));
  // Mid-run: the plant started, several seconds of the 10 s run are left.
  const auto end = std::chrono::steady_clock::now() + 90s;
  while (read_file(dir.file("launch.log")).find("starting at t = 0") == std::string::npos) {
    ASSERT_LT(std::chrono::steady_clock::now(), end) << read_file(dir.file("launch.log"));
    ASSERT_EQ(launch.wait(0.05), -1) << read_file(dir.file("launch.log"));
  }
  const pid_t recorder = child_running(launch.pid(), "record");
  ASSERT_GT(recorder, 0) << read_file(dir.file("launch.log"));
  ::kill(recorder, SIGKILL);
  const int rc = launch.wait(60);
  const std::string log = read_file(dir.file("launch.log"));
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(rc, -1) << log;
  EXPECT_EQ(log.find("did not stop after SIGTERM"), std::string::npos) << log;
}

TEST(Failure, NanOrWrongSizeStateProducesNoCommand) {
  constexpr int kDomain = 72;
  TempDir dir;
  Peer peer(kDomain, transport::ClockMode::kLockstep);
  auto fake_plant = peer.publisher<msg::JointState>(transport::topics::kJointState);
  auto commands = peer.subscribe<msg::JointCommand>(transport::topics::kJointCommand);
  auto events = peer.subscribe<msg::Event>(transport::topics::kEvent);
  Child controller(process("controller", kDomain, {}), {}, dir.file("controller.log"));
  ASSERT_TRUE(fake_plant->wait_for_matched(1, 30000ms));
  ASSERT_TRUE(commands->wait_for_matched(1, 30000ms));

  auto state = [](std::uint64_t seq, std::vector<double> q) {
    msg::JointState s;
    s.seq = seq;
    s.stamp_ns = seq * 1000000;
    s.qd.assign(q.size(), 0.0);
    s.q = std::move(q);
    s.tau.assign(s.q.size(), 0.0);
    return s;
  };
  std::vector<msg::JointCommand> got;
  auto answered = [&](std::uint64_t seq) {
    return wait_for(*commands, [&](const msg::JointCommand& c) { return c.state_seq == seq; }, 20s, &got);
  };
  // The controller may not have matched our writer's samples before its reader was ready:
  // re-send state 0 until it answers.
  bool first = false;
  for (int i = 0; i < 100 && !first; ++i) {
    ASSERT_TRUE(fake_plant->publish(state(0, {0.1, -0.1})));
    first = wait_for(*commands, [](const msg::JointCommand& c) { return c.state_seq == 0; }, 1s, &got);
  }
  ASSERT_TRUE(first) << read_file(dir.file("controller.log"));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(fake_plant->publish(state(1, {nan, 0.0})));
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kInvalidState; }, 20s));
  ASSERT_TRUE(fake_plant->publish(state(2, {0.1, -0.1})));
  ASSERT_TRUE(answered(2));
  ASSERT_TRUE(fake_plant->publish(state(3, {0.1, -0.1, 0.3})));  // three joints for a two-joint arm
  ASSERT_TRUE(wait_for(*events, [](const msg::Event& e) { return e.kind == msg::EventKind::kInvalidState; }, 20s));
  ASSERT_TRUE(fake_plant->publish(state(4, {0.1, -0.1})));
  ASSERT_TRUE(answered(4));
  // Commands of one writer arrive in order, so by now an answer to 1 or 3 would have been seen.
  for (const auto& c : got) {
    EXPECT_NE(c.state_seq, 1u);
    EXPECT_NE(c.state_seq, 3u);
    for (double v : c.tau) EXPECT_TRUE(std::isfinite(v));
  }
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait(20), 0);
}

}  // namespace
}  // namespace adaptarm::testing
