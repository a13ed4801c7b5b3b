// Distributed lockstep runs over real DDS on loopback reproduce `adaptarm sim` bit for bit, for
// each vendor and both mixed pairings, through the supervisor (scenario events over DDS) and the
// recorder (what we compare is what was recorded).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

struct Case {
  std::string plant_dds, controller_dds, scenario, controller;
  int domain;
  std::string variant = "";    // the test name's suffix for run_extra
  std::string run_extra = "";  // more keys of the run file
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.plant_dds + "_" + info.param.controller_dds + "_" + info.param.scenario + "_" + info.param.controller +
         (info.param.variant.empty() ? "" : "_" + info.param.variant);
}

std::string write_stack(const TempDir& dir, const Case& c) {
  const std::string path = dir.file("stack.yaml");
  std::ofstream g(path);
  g << "name: lockstep_test\n"
    << "defaults:\n"
    << "  run: " << dir.file("run.yaml") << "\n"
    << "  domain: \"" << test_domain(c.domain) << "\"\n"
    << "  mode: lockstep\n"
    << "processes:\n"
    << "  - { name: recorder, verb: record, args: [--output, " << dir.file("run.mcap") << "], env: { ADAPTARM_DDS: "
    << c.plant_dds << " } }\n"
    << "  - { name: supervisor, verb: supervisor, args: [], ends_run: true, env: { ADAPTARM_DDS: "
    << c.plant_dds << " } }\n"
    << "  - { name: plant, verb: plant, args: [--wait-for-supervisor, --stats, " << dir.file("plant.json")
    << "], env: { ADAPTARM_DDS: " << c.plant_dds << " } }\n"
    << "  - { name: controller, verb: controller, args: [], env: { ADAPTARM_DDS: " << c.controller_dds << " } }\n";
  std::ofstream run(dir.file("run.yaml"));
  run << "robot: " << config_dir() << "/robots/two_link_paper.yaml\n"
      << "controller: " << config_dir() << "/controllers/" << c.controller << ".yaml\n"
      << "scenario: " << config_dir() << "/scenarios/" << c.scenario << ".yaml\n"
      << c.run_extra;
  return path;
}

bool vendor_built(const std::string& name) {
  transport::register_builtin_backends();
  for (auto v : transport::available_vendors()) {
    if (transport::to_string(v) == name) return true;
  }
  return false;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.plant_dds << "/" << c.controller_dds << " " << c.scenario << " " << c.controller; }

class LockstepEqualsSim : public ::testing::TestWithParam<Case> {};

TEST_P(LockstepEqualsSim, RecordedStatesEqualTheInProcessRun) {
  const Case c = GetParam();
  // tools/setup.sh installs both vendors; a build without one is a broken set-up, not a pass.
  ASSERT_TRUE(vendor_built(c.plant_dds) && vendor_built(c.controller_dds)) << "DDS vendor backend not built";
  TempDir dir;
  const std::string stack = write_stack(dir, c);
  const int rc = run_adaptarm({"launch", stack, "--grace", "5"}, dir.file("launch.log"), 120);
  ASSERT_EQ(rc, 0) << read_file(dir.file("launch.log"));

  // The plant re-sends state 0 until the controller answers (start-up handshake): keep one per
  // seq, after checking the repeats are identical.
  // Log time is reception time (a repaired sample may be logged after a newer one): order by seq.
  auto recorded = read_topic<msg::JointState>(dir.file("run.mcap"), "adaptarm/joint_state");
  std::stable_sort(recorded.begin(), recorded.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  std::vector<msg::JointState> states;
  for (auto& s : recorded) {
    if (!states.empty() && s.seq == states.back().seq) {
      EXPECT_EQ(s, states.back());
      continue;
    }
    states.push_back(std::move(s));
  }
  // The reference: the same three files in one process.
  const config::RunConfig run = config::load_run_config(dir.file("run.yaml"));
  std::vector<std::vector<double>> q_ref, qd_ref;
  const sim::RunResult ref = sim::run_closed_loop(run, [&](const sim::StepView& v) {
    q_ref.emplace_back(v.plant.q().data(), v.plant.q().data() + 2);
    qd_ref.emplace_back(v.plant.qd().data(), v.plant.qd().data() + 2);
  });
  q_ref.emplace_back(ref.final_q.data(), ref.final_q.data() + 2);
  qd_ref.emplace_back(ref.final_qd.data(), ref.final_qd.data() + 2);

  // Every recorded state equals the in-process run bit for bit: the plant and controller
  // processes run the very code of the in-process loop and CDR carries doubles exactly.
  // Completeness: every state 0..N is recorded, whichever vendor records (reliable per-step
  // topics, transient-local in lockstep, a history deep enough for the recorder to fall behind).
  ASSERT_FALSE(states.empty());
  std::size_t mismatches = 0;
  for (const auto& st : states) {
    ASSERT_LT(st.seq, q_ref.size());
    if (st.q != q_ref[st.seq] || st.qd != qd_ref[st.seq]) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(q_ref.size() - states.size(), 0u) << "states not recorded";
  EXPECT_EQ(states.back().q, q_ref.back());

  // Flow control (docs/dds-interop.md): a Fast DDS plant waits for its reliable readers at every
  // 1024th state, a Cyclone one never (its writers pace themselves). Counted, not timed.
  const std::string stats = read_file(dir.file("plant.json"));
  const long long steps = json_int(stats, "steps");
  ASSERT_GT(steps, 1024) << stats;
  EXPECT_EQ(json_int(stats, "reader_waits"), c.plant_dds == "fastdds" ? (steps - 1) / 1024 : 0) << stats;
}

INSTANTIATE_TEST_SUITE_P(
    Pairings, LockstepEqualsSim,
    ::testing::Values(Case{"cyclonedds", "cyclonedds", "paper_disturbance", "rbf_smc", 61},
                      Case{"fastdds", "fastdds", "paper_disturbance", "rbf_smc", 62},
                      Case{"fastdds", "cyclonedds", "paper_disturbance", "rbf_smc", 63},
                      Case{"cyclonedds", "fastdds", "paper_disturbance", "rbf_smc", 64},
                      Case{"cyclonedds", "cyclonedds", "paper_payload", "wavelet", 65},
                      Case{"fastdds", "cyclonedds", "paper_nominal", "adaptive_fuzzy", 66},
                      // The plant process steps the run's plant_friction, the controller process
                      // feeds the robot file's forward (computed torque): as `sim` does.
                      Case{"cyclonedds", "cyclonedds", "paper_nominal", "computed_torque", 67, "plant_friction",
                           "plant_friction: { coulomb: 0.8, viscous: 0.3 }\n"}),
    case_name);

}  // namespace
}  // namespace adaptarm::testing
