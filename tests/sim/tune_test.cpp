// `adaptarm tune`'s library: the grid file (strict), the points it expands to, the controller files
// they become, ranking (a failed point never wins), edge notes, determinism over threads, and a
// constructed case whose best point is known.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <limits>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/controller_config.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/config/tune_grid.hpp"
#include "adaptarm/sim/tune.hpp"

namespace adaptarm::sim {
namespace {

namespace fs = std::filesystem;
const std::string kDir = ADAPTARM_CONFIG_DIR;

std::string temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / ("adaptarm_tune_test_" + std::string(info->name()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    config::load_tune_grid(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TuneGrid, ExpandsTheProductLastKeyFastestWithTies) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml",
                                                 "params:\n  rbf_smc.gain_mass: [1, 10]\n  rbf_smc.leakage: [0, 0.01, 0.1]\n"
                                                 "same_as:\n  rbf_smc.gain_coriolis: rbf_smc.gain_mass\n"));
  ASSERT_EQ(config::grid_size(grid), 6u);
  const auto p4 = config::grid_point(grid, 4);  // (10, 0.01)
  ASSERT_EQ(p4.size(), 3u);
  EXPECT_EQ(p4[0].key, "rbf_smc.gain_mass");
  EXPECT_EQ(p4[0].value, "10");
  EXPECT_EQ(p4[1].value, "0.01");
  EXPECT_EQ(p4[2].key, "rbf_smc.gain_coriolis");
  EXPECT_EQ(p4[2].value, "10");
}

TEST(TuneGrid, BadFilesNameTheKeyAndTheValue) {
  const std::string dir = temp_dir();
  auto err = [&](const std::string& text) { return error_of(write(dir, "bad.yaml", text)); };
  EXPECT_NE(err("params:\n  frame.K: []\n").find("key 'params.frame.K': expected a non-empty list of values"), std::string::npos);
  EXPECT_NE(err("params:\n  frame.K: [1, fast]\n").find("key 'params.frame.K': value 2: expected a number, a list of numbers or true/false, got 'fast'"),
            std::string::npos)
      << err("params:\n  frame.K: [1, fast]\n");
  EXPECT_NE(err("params:\n  frame.K: [1, 1]\n").find("a value is listed twice, got '1'"), std::string::npos);
  EXPECT_NE(err("params:\n  frame..K: [1]\n").find("key 'params.frame..K'"), std::string::npos);
  EXPECT_NE(err("params:\n  frame.K: [1]\nsame_as:\n  frame.Ks: frame.lambda\n")
                .find("key 'same_as.frame.Ks': expected the name of a key under params, got 'frame.lambda'"),
            std::string::npos);
  EXPECT_NE(err("params:\n  frame.K: [1]\nextra: 1\n").find("key 'extra': unknown key"), std::string::npos);
  EXPECT_NE(err("params: {}\n").find("expected at least one key"), std::string::npos);
  EXPECT_NE(err("params:\n  frame.K: [1]\nheld_out:\n  - { name: x }\n").find("needs a run, a scenario, an initial state, a friction or a nominal_friction_scale"),
            std::string::npos);
}

TEST(TuneGrid, PointsBecomeControllerFilesTheStrictLoaderChecks) {
  const std::string dir = temp_dir();
  const std::string base = kDir + "/controllers/rbf_smc.yaml";
  const std::string text = config::controller_yaml_with(
      base, {{"rbf_smc.gain_mass", "42"}, {"frame.K", "[20, 7]"}, {"rbf_smc.mass.widths", "[0.5]"}});
  const auto c = config::load_controller_config(write(dir, "p.yaml", text), 2);
  EXPECT_EQ(c.type, "rbf_smc");
  EXPECT_EQ(c.rbf_structured.gain_mass, 42.0);
  EXPECT_EQ(c.frame.K, (std::vector<double>{20, 7}));
  EXPECT_EQ(c.rbf_structured.mass.widths, (std::vector<double>{0.5}));
  // A key the schema does not know, or a value it refuses, is the loader's error naming both.
  const std::string typo = write(dir, "typo.yaml", config::controller_yaml_with(base, {{"rbf_smc.gain_mas", "1"}}));
  EXPECT_THROW(config::load_controller_config(typo, 2), config::ConfigError);
  const std::string negative = write(dir, "neg.yaml", config::controller_yaml_with(base, {{"rbf_smc.leakage", "-1"}}));
  try {
    config::load_controller_config(negative, 2);
    ADD_FAILURE() << "a negative leakage was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rbf_smc.leakage"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
}

// A held-out friction level replaces every joint's friction of the tuning run's arm, and the
// controller's arm figures (friction bound of the weight balls) follow it.
TEST(TuneGrid, AFrictionCaseReplacesEveryJointsFriction) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml", "params:\n  rbf_smc.gain_mass: [100]\nheld_out:\n"
                                                 "  - { name: uniform_friction, friction: { coulomb: 0.25, viscous: 0.3 } }\n"));
  const std::string run_file = kDir + "/runs/seven_dof_nominal.yaml";
  const auto cases = config::tune_cases(grid, run_file, {});
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].name, "uniform_friction");
  const std::string point =
      write(dir, "p.yaml", config::controller_yaml_with(kDir + "/controllers/rbf_smc.yaml", config::grid_point(grid, 0)));
  const config::RunConfig tuning = config::load_tune_run(cases[0], point);
  const config::RunConfig friction = config::load_tune_run(cases[1], point);
  ASSERT_EQ(friction.robot.friction.size(), 7u);
  for (const auto& f : friction.robot.friction) {
    EXPECT_EQ(f.coulomb, 0.25);
    EXPECT_EQ(f.viscous, 0.3);
  }
  EXPECT_LT(tuning.robot.friction.back().coulomb, 0.25);  // seven_dof.yaml's wrist: 0.01 N·m
  EXPECT_NEAR(friction.controller.arm.friction_max[6], 0.25 + 0.3 * friction.controller.arm.velocity_range[6], 1e-12);
}

// A held-out case may tell the controllers the friction wrong, as a real arm's file does: the
// plant keeps the case's friction, the controllers' nominal (and their arm figures) get it scaled.
TEST(TuneGrid, ANominalFrictionScaleMisinformsTheControllersNotThePlant) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml", "params:\n  rbf_smc.gain_mass: [100]\nheld_out:\n"
                                                 "  - { name: under, friction: { coulomb: 0.25, viscous: 0.3 }, "
                                                 "nominal_friction_scale: 0.5 }\n"
                                                 "  - { name: over, nominal_friction_scale: 1.5 }\n"));
  const std::string run_file = kDir + "/runs/seven_dof_nominal.yaml";
  const auto cases = config::tune_cases(grid, run_file, {});
  ASSERT_EQ(cases.size(), 3u);
  const std::string point =
      write(dir, "p.yaml", config::controller_yaml_with(kDir + "/controllers/rbf_smc.yaml", config::grid_point(grid, 0)));
  const config::RunConfig tuning = config::load_tune_run(cases[0], point);
  EXPECT_TRUE(tuning.robot.plant.friction.empty());
  const config::RunConfig under = config::load_tune_run(cases[1], point);
  ASSERT_EQ(under.robot.plant.friction.size(), 7u);
  ASSERT_EQ(under.robot.friction.size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(under.robot.plant.friction[j].coulomb, 0.25);
    EXPECT_EQ(under.robot.plant.friction[j].viscous, 0.3);
    EXPECT_EQ(under.robot.friction[j].coulomb, 0.125);
    EXPECT_EQ(under.robot.friction[j].viscous, 0.15);
  }
  EXPECT_NEAR(under.controller.arm.friction_max[6], 0.125 + 0.15 * under.controller.arm.velocity_range[6], 1e-12);
  const config::RunConfig over = config::load_tune_run(cases[2], point);  // the run's own friction, told × 1.5
  ASSERT_EQ(over.robot.plant.friction.size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(over.robot.plant.friction[j].coulomb, tuning.robot.friction[j].coulomb);
    EXPECT_DOUBLE_EQ(over.robot.friction[j].coulomb, 1.5 * tuning.robot.friction[j].coulomb);
  }
  try {
    config::load_tune_grid(write(dir, "bad.yaml", "params:\n  rbf_smc.gain_mass: [100]\nheld_out:\n"
                                 "  - { name: x, nominal_friction_scale: 0 }\n"));
    ADD_FAILURE() << "nominal_friction_scale 0 was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nominal_friction_scale"), std::string::npos) << e.what();
  }
}

// Every shipped grid is valid for the shipped controller file of its type: every value of every
// key passes the strict loader (the last point has every key's last value, the first its first).
TEST(TuneGrid, ShippedGridsFitTheShippedControllerFiles) {
  const std::string dir = temp_dir();
  for (const std::string type : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "paper_rbf_smc"}) {
    const auto grid = config::load_tune_grid(kDir + "/tune/" + type + ".yaml");
    const std::string controller = kDir + "/controllers/" + (type == "paper_rbf_smc" ? "rbf_smc" : type) + ".yaml";
    for (std::size_t p = 0; p < config::grid_size(grid); ++p) {
      const std::string file = write(dir, type + ".yaml", config::controller_yaml_with(controller, config::grid_point(grid, p)));
      EXPECT_NO_THROW(config::load_controller_config(file, 2)) << type << " point " << p;
    }
  }
}

TEST(Tune, AFailedPointRanksLastEvenWithALowerScore) {
  std::vector<TunePoint> r(3);
  for (std::size_t i = 0; i < 3; ++i) {
    r[i].index = i;
    r[i].cases.resize(1);
  }
  r[0].cases[0].worst_rms_after = 0.02;
  r[1].cases[0].worst_rms_after = 0.0;  // what a run that stopped at once could look like
  r[1].cases[0].failure = "diverged at step 8";
  r[2].cases[0].worst_rms_after = 0.01;
  EXPECT_EQ(rank_points(r), (std::vector<std::size_t>{2, 0, 1}));
}

TEST(Tune, ScoreIsTheWorstJointAndAFailedRunHasNone) {
  RunResult ok;
  ok.metrics.samples = 10;
  ok.metrics.joints.resize(3);
  ok.metrics.joints[0].rms_error_after = 0.001;
  ok.metrics.joints[1].rms_error_after = 0.004;
  ok.metrics.joints[2].rms_error_after = 0.002;
  const TuneScore s = score_run(ok, "c");
  EXPECT_FALSE(s.failed());
  EXPECT_EQ(s.worst_rms_after, 0.004);
  EXPECT_EQ(s.worst_joint, 1);
  RunResult nan = ok;
  nan.metrics.joints[2].rms_error_after = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(score_run(nan, "c").failed());
  RunResult failed = ok;
  failed.metrics.failure = "e-stop at step 3: ...";
  EXPECT_TRUE(score_run(failed, "c").failed());
}

TEST(Tune, EdgeNotesSayWhichWayToExtend) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml", "params:\n  a.x: [5, 1, 20]\n  a.y: [0, 1]\n  a.z: [7]\n"));
  // Point of (x = 20, y = 0): index 2·2 + 0 = 4. 20 is the largest x although listed last-but-none.
  const auto notes = grid_edge_notes(grid, 4);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], "a.x = 20 is the largest value tried: the optimum may lie beyond it, extend the grid");
  EXPECT_NE(notes[1].find("a.y = 0 is the smallest"), std::string::npos);
  EXPECT_EQ(grid_edge_notes(grid, 1)[0].find("a.x = 5"), std::string::npos);  // x = 5 is interior
}

// The constructed case: PD + robust on the paper arm, nothing learnt, so the steady error is
// s ≈ f/K with f the uncompensated dynamics: a larger K tracks better, as long as the discrete loop
// stays stable (K·T/m ≪ 2; m ≥ 2 kg·m² here, so K = 80 gives 0.04). The best of K ∈ {5, 20, 80}
// is known before running: 80, on the grid's upper edge. A point whose robust gain is refused by
// the controller fails and ranks last.
TEST(Tune, FindsTheKnownBestPointOfAConstructedCaseForAnyThreadCount) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml", "params:\n  frame.K: [20, 80, 5]\n  frame.lambda: [5]\n"));
  const std::string base = kDir + "/controllers/pd_robust.yaml";
  std::vector<std::vector<config::RunConfig>> runs;
  for (std::size_t p = 0; p < config::grid_size(grid); ++p) {
    const std::string file = write(dir, "p" + std::to_string(p) + ".yaml",
                                   config::controller_yaml_with(base, config::grid_point(grid, p)));
    auto run = config::make_run_config(kDir + "/robots/two_link_paper.yaml", file, kDir + "/scenarios/paper_nominal.yaml");
    run.scenario.duration = 6.0;  // one second of the "after 5 s" window is enough to rank
    auto held_out = run;
    held_out.scenario.initial_q = {0.3, -0.3};
    runs.push_back({run, held_out});
  }
  const auto one = evaluate_grid(runs, {"nominal", "start_off"}, 1);
  const auto three = evaluate_grid(runs, {"nominal", "start_off"}, 3);
  const auto ranking = rank_points(one);
  EXPECT_EQ(ranking.front(), 1u);  // K = 80
  EXPECT_EQ(ranking, (std::vector<std::size_t>{1, 0, 2}));
  EXPECT_EQ(grid_edge_notes(grid, 1).size(), 1u);
  // Bit for bit the same whatever the number of threads.
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t p = 0; p < one.size(); ++p) {
    for (std::size_t c = 0; c < 2; ++c) {
      EXPECT_EQ(one[p].cases[c].worst_rms_after, three[p].cases[c].worst_rms_after) << p << ", " << c;
      EXPECT_EQ(one[p].cases[c].failure, three[p].cases[c].failure);
    }
  }
  EXPECT_EQ(tune_table_csv(grid, one, ranking), tune_table_csv(grid, three, rank_points(three)));
  EXPECT_FALSE(one[1].cases[1].failed());
  EXPECT_TRUE(std::isfinite(one[1].cases[1].worst_rms_after));
}

TEST(Tune, AControllerThatRefusesItsConfigurationIsAFailedPoint) {
  auto run = config::make_run_config(kDir + "/robots/two_link_paper.yaml", kDir + "/controllers/pd_robust.yaml",
                                     kDir + "/scenarios/paper_nominal.yaml");
  run.scenario.duration = 0.1;
  auto bad = run;
  bad.controller.frame.K = {-1.0};  // past the loader: the controller's own validation refuses it
  const auto r = evaluate_grid({{run}, {bad}}, {"nominal"}, 2);
  EXPECT_FALSE(r[0].tuning().failed());
  ASSERT_TRUE(r[1].tuning().failed());
  EXPECT_EQ(r[1].tuning().failure.rfind("refused: ", 0), 0u) << r[1].tuning().failure;
  EXPECT_EQ(rank_points(r).front(), 0u);
}

// The robustness pass on constructed scores: x = 4 tracks best but fails a held-out case; x = 2
// passes, but its next larger value is x = 4: no margin; x = 1 passes and so does x = 2: the
// winner. Without the pass the ranking is by the tuning score alone.
TEST(Tune, RobustnessPassSetsAsidePointsWithoutAGainMargin) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(write(dir, "g.yaml", "params:\n  a.x: [1, 2, 4]\nrobustness:\n"
                                                                "  held_out_limit: 0.05\n  margin: [a.x]\n"));
  std::vector<TunePoint> r(3);
  const double tuning[] = {0.02, 0.01, 0.005}, held_out[] = {0.03, 0.04, 0.2};
  for (std::size_t i = 0; i < 3; ++i) {
    r[i].index = i;
    r[i].cases.resize(2);
    r[i].cases[0].worst_rms_after = tuning[i];
    r[i].cases[1].case_name = "start_far";
    r[i].cases[1].worst_rms_after = held_out[i];
  }
  EXPECT_EQ(robustness_failure(grid, r, 0), "");
  EXPECT_EQ(robustness_failure(grid, r, 1), "next larger a.x = 4 fails (start_far: worst RMS e 0.2 rad > 0.05)");
  EXPECT_EQ(robustness_failure(grid, r, 2), "start_far: worst RMS e 0.2 rad > 0.05");
  EXPECT_EQ(rank_points(grid, r), (std::vector<std::size_t>{0, 2, 1}));
  EXPECT_EQ(rank_points(r), (std::vector<std::size_t>{2, 1, 0}));
  // The top of a margin param's list has no known margin, even when it passes.
  r[2].cases[1].worst_rms_after = 0.01;
  EXPECT_EQ(robustness_failure(grid, r, 2), "a.x = 4 is the largest value tried: no margin known");
  EXPECT_EQ(rank_points(grid, r), (std::vector<std::size_t>{1, 0, 2}));
  EXPECT_NE(tune_table_markdown(grid, r, rank_points(grid, r)).find("| robust |"), std::string::npos);
  EXPECT_NE(error_of(write(dir, "bad.yaml", "params:\n  a.x: [1]\nrobustness:\n  held_out_limit: 0.05\n  margin: [a.y]\n"))
                .find("a.y"),
            std::string::npos);
}

// The paper's defaults are reproducible: the shipped grid, on the case they were chosen on and
// its held-out cases (the robustness pass), picks the RBF-SMC gains the paper run uses.
TEST(Tune, ThePaperGridFindsTheShippedRbfSmcGains) {
  const std::string dir = temp_dir();
  const auto grid = config::load_tune_grid(kDir + "/tune/paper_rbf_smc.yaml");
  const std::string run_file = kDir + "/runs/paper_nominal.yaml";
  const auto cases = config::tune_cases(grid, run_file, {});
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.name);
  const config::RunConfig shipped = config::load_run_config(run_file);
  std::vector<std::vector<config::RunConfig>> runs;
  for (std::size_t p = 0; p < config::grid_size(grid); ++p) {
    const std::string file = write(dir, "p" + std::to_string(p) + ".yaml",
                                   config::controller_yaml_with(shipped.controller_file, config::grid_point(grid, p)));
    runs.emplace_back();
    for (const auto& c : cases) runs.back().push_back(config::load_tune_run(c, file));
  }
  const auto results = evaluate_grid(runs, names, 2);
  const std::size_t winner = rank_points(grid, results).front();
  EXPECT_EQ(robustness_failure(grid, results, winner), "");
  // The pass matters here: by the tuning score alone a larger Φ would win.
  EXPECT_NE(rank_points(results).front(), winner);
  const auto& won = runs[winner].front().controller.rbf_structured;
  const auto& ours = shipped.controller.rbf_structured;
  EXPECT_EQ(won.gain_mass, ours.gain_mass);
  EXPECT_EQ(won.gain_coriolis, ours.gain_coriolis);
  EXPECT_EQ(won.gain_gravity, ours.gain_gravity);
  EXPECT_EQ(won.gain_friction, ours.gain_friction);
  EXPECT_EQ(won.leakage, ours.leakage);
}

}  // namespace
}  // namespace adaptarm::sim
