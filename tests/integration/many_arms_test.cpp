// Two lockstep stacks on one domain (SPEC §10 scale), separated by DDS partition or by topic
// prefix: each recording equals its own `sim` bit for bit. The two arms run different scenarios,
// so any cross-talk (a state or command of the other stack) shows as a mismatch.
#include <gtest/gtest.h>

#include <fstream>

#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

struct Separation {
  std::string mode;  // partition | prefix
  int domain;
};

std::string separation_name(const ::testing::TestParamInfo<Separation>& param) { return param.param.mode; }

class ManyArms : public ::testing::TestWithParam<Separation> {};

TEST_P(ManyArms, TwoStacksOnOneDomainEachEqualTheirSim) {
  const Separation sep = GetParam();
  TempDir dir;
  constexpr double kDuration = 2.0;
  const std::vector<std::string> runs = {config_dir() + "/runs/paper_nominal.yaml",
                                         config_dir() + "/runs/paper_disturbance.yaml"};
  const std::string stack = dir.file("stack.yaml");
  {
    std::ofstream g(stack);
    g << "name: many_arms\ndefaults: { domain: \"" << test_domain(sep.domain) << "\", mode: lockstep }\nprocesses:\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string arm = "arm" + std::to_string(i);
      const std::string split = sep.mode == "partition" ? "--partition, " + arm : "--prefix, " + arm + "/";
      // One arm on each vendor, so the separation holds for both and across them. Each arm is a
      // stack of its own: its roster, not the file's process list, says whom its processes wait for.
      const std::string env = std::string("{ ADAPTARM_DDS: ") + (i == 0 ? "cyclonedds" : "fastdds") +
                              ", ADAPTARM_ROSTER: \"plant,controller,recorder\" }";
      g << "  - { name: recorder" << i << ", verb: record, args: [--run, " << runs[i] << ", " << split << ", --output, "
        << dir.file(arm + ".mcap") << "], env: " << env << " }\n"
        << "  - { name: plant" << i << ", verb: plant, args: [--run, " << runs[i] << ", " << split
        << ", --duration, \"2\"], env: " << env << " }\n"
        << "  - { name: controller" << i << ", verb: controller, args: [--run, " << runs[i] << ", " << split
        << "], env: " << env << " }\n";
    }
  }
  const int rc = run_adaptarm({"launch", stack, "--grace", "5"}, dir.file("launch.log"), 150);
  ASSERT_EQ(rc, 0) << read_file(dir.file("launch.log"));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SimComparison c = compare_with_sim(runs[i], dir.file("arm" + std::to_string(i) + ".mcap"), kDuration);
    EXPECT_TRUE(c.equal()) << "arm " << i << ": " << c.summary() << "\n" << read_file(dir.file("launch.log"));
  }
}

INSTANTIATE_TEST_SUITE_P(Separations, ManyArms,
                         ::testing::Values(Separation{"partition", 81}, Separation{"prefix", 82}), separation_name);

}  // namespace
}  // namespace adaptarm::testing
