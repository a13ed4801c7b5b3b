// Config loading (SPEC §7): the shipped files load; each kind of bad input gets an error that
// names the file, the key and the value.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adaptarm/config/campaign_config.hpp"
#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/run_config.hpp"

namespace adaptarm::config {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;

class TempFile {
 public:
  explicit TempFile(const std::string& text, const std::string& name = "bad.yaml") {
    dir_ = std::filesystem::temp_directory_path() / ("adaptarm_cfg_" + std::to_string(::getpid()) + "_" +
                                                     std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / name).string();
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::filesystem::remove_all(dir_); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
  std::string path_;
};

// Asserts that `f` throws ConfigError whose message contains every one of `parts`.
template <class F>
void expect_config_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

// `load` of a file holding `yaml` throws a ConfigError containing every one of `parts`.
template <class Load>
void expect_file_error(const std::string& yaml, Load&& load, std::initializer_list<std::string> parts) {
  TempFile f(yaml);
  expect_config_error([&] { load(f.path()); }, parts);
}

TEST(ShippedConfigs, PaperRunsLoadWithEveryController) {
  for (const char* scenario : {"paper_nominal", "paper_payload", "paper_disturbance"}) {
    const RunConfig run = load_run_config(kDir + "/runs/" + scenario + ".yaml");
    EXPECT_EQ(run.robot.dof, 2);
    EXPECT_EQ(run.scenario.name, scenario);
    EXPECT_EQ(run.scenario.initial_q.size(), 2u);
    EXPECT_DOUBLE_EQ(run.control_period, 1e-3);
  }
  for (const char* c : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"}) {
    EXPECT_EQ(load_controller_config(kDir + "/controllers/" + c + ".yaml", 2).type, c);
  }
}

TEST(ShippedConfigs, PaperScenariosCarryThePaperEvents) {
  const RunConfig payload = load_run_config(kDir + "/runs/paper_payload.yaml");
  ASSERT_EQ(payload.scenario.payloads.size(), 1u);
  EXPECT_EQ(payload.scenario.payloads[0].link, 1);
  EXPECT_DOUBLE_EQ(payload.scenario.payloads[0].mass_kg, 1.0);
  const RunConfig dist = load_run_config(kDir + "/runs/paper_disturbance.yaml");
  ASSERT_EQ(dist.scenario.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(dist.scenario.disturbances[0].amplitude[1], 20.0);  // broadcast to both joints
  EXPECT_DOUBLE_EQ(dist.scenario.disturbances[0].omega, 10.0);
  EXPECT_DOUBLE_EQ(dist.scenario.disturbances[0].start, 5.0);
  // The plant's own T_d = 0.5 sin t and Coulomb 0.5 come from the robot file.
  ASSERT_EQ(dist.robot.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(dist.robot.friction[1].coulomb, 0.5);
}

TEST(ConfigErrors, UnknownKeyNamesFileKeyAndLine) {
  TempFile f("type: rbf_smc\nframe: { lambda: 5, Kx: 20 }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {f.path() + ":2", "frame.Kx", "unknown key"});
}

TEST(ConfigErrors, NegativeStartBlendNamesKeyAndValue) {
  TempFile f("type: rbf_smc\nframe: { start_blend: -0.5 }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {f.path(), "frame.start_blend", "'-0.5'"});
}

TEST(ConfigErrors, NegativeGainNamesKeyAndValue) {
  TempFile f("type: rbf_smc\nframe: { K: -3 }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {f.path(), "frame.K", "positive", "'-3'"});
}

TEST(ConfigErrors, NanIsRefused) {
  TempFile f("type: adaptive_fuzzy\nadaptive_fuzzy: { gain: .nan }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {"adaptive_fuzzy.gain", "'.nan'"});
}

TEST(ConfigErrors, WrongTypeIsRefused) {
  TempFile f("type: rbf_smc\nframe: { lambda: fast }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {"frame.lambda", "'fast'"});
  TempFile g("type: rbf_smc\nrbf_smc: { adapt_centres: maybe }\n");
  expect_config_error([&] { load_controller_config(g.path(), 2); }, {"rbf_smc.adapt_centres", "true or false", "'maybe'"});
}

TEST(ConfigErrors, SizeMismatchIsRefused) {
  TempFile f("type: rbf_smc\nframe: { K: [1, 2, 3] }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {"frame.K", "1 or 2 values", "got 3"});
}

TEST(ConfigErrors, UnknownChoiceListsTheChoices) {
  TempFile f("type: neural_magic\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {"type", "rbf_smc", "'neural_magic'"});
}

TEST(ConfigErrors, SectionOfAnotherTypeIsAMistake) {
  TempFile f("type: wavelet\nrbf_smc: { leakage: 0.1 }\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {"rbf_smc", "but type is wavelet"});
}

TEST(ConfigErrors, MissingFileAndSyntaxError) {
  expect_config_error([] { load_controller_config("/nonexistent/c.yaml", 2); }, {"/nonexistent/c.yaml", "not found"});
  TempFile f("type: rbf_smc\nframe: { lambda: [5, 5\n");
  expect_config_error([&] { load_controller_config(f.path(), 2); }, {f.path(), "YAML syntax error"});
  TempFile g("- just\n- a list\n");
  expect_config_error([&] { load_controller_config(g.path(), 2); }, {g.path(), "expected a mapping"});
}

// Paths the OS refuses to look up are ConfigErrors too (found by fuzz_config: a run file naming a
// scenario whose file name is longer than NAME_MAX made std::filesystem throw out of the loader).
TEST(ConfigErrors, PathsTheSystemRefusesNameThePathAndTheReason) {
  const std::string long_name(300, 's');
  TempFile run("robot: " + long_name + ".yaml\ncontroller: c.yaml\nscenario: s.yaml\n", "run.yaml");
  expect_config_error([&] { load_run_config(run.path()); }, {long_name, "cannot open", "too long"});
  expect_config_error([] { load_controller_config("/tmp", 2); }, {"/tmp", "not a regular file"});
}

TEST(ConfigErrors, ScenarioSizesAreCheckedAgainstTheArm) {
  TempFile f("name: s\nduration: 1\ninitial: { q: [0.1, 0.2, 0.3] }\n");
  const ScenarioConfig s = load_scenario_config(f.path());  // arm unknown yet: fine
  expect_config_error([&] { bind_scenario(s, 2); }, {f.path(), "initial.q", "1 or 2"});
  TempFile g("name: s\nduration: 1\npayloads: [ { at: 0, link: 2, mass: 1 } ]\n");
  expect_config_error([&] { bind_scenario(load_scenario_config(g.path()), 2); }, {"payloads[0].link", "'2'"});
}

TEST(ConfigErrors, ScenarioValuesAreChecked) {
  expect_file_error("name: s\nduration: -1\n", load_scenario_config, {"duration", "'-1'"});
  expect_file_error("name: s\nduration: 1\ndisturbances: [ { id: d, kind: chirp, amplitude: 1 } ]\n",
                    load_scenario_config, {"disturbances[0].end", "chirp"});
  expect_file_error("name: s\nduration: 1\ndisturbances: [ { id: d, kind: sine, amplitude: 1, start: 2, end: 1 } ]\n",
                    load_scenario_config, {"disturbances[0].end", "end > start"});
}

TEST(ConfigErrors, RobotErrors) {
  expect_file_error("model: two_link_paper\ntwo_link: { m1: 0 }\n", load_robot_config, {"two_link.m1", "positive", "'0'"});
  expect_file_error("model: urdf\nurdf: { file: missing.urdf, base_link: a, tip_link: b }\n", load_robot_config,
                    {"urdf.file", "missing.urdf"});
  expect_file_error("model: two_link_paper\nfriction: [ {coulomb: 1}, {coulomb: 1}, {coulomb: 1} ]\n", load_robot_config,
                    {"friction", "a list of 2", "'3 entries'"});
}

TEST(ConfigErrors, RunFileErrors) {
  const auto load_run = [](const std::string& path) { return load_run_config(path); };
  expect_file_error("robot: r.yaml\ncontroller: c.yaml\nscenario: s.yaml\ncontrol_period: 0.001\nplant_substep: 0.01\n",
                    load_run, {"plant_substep", "<= control_period"});
  expect_file_error("robot: r.yaml\ncontroller: c.yaml\n", load_run, {"scenario", "missing"});
}

// A run's plant_friction (robot file `friction:` format) is the plant's: robot.plant.friction,
// while robot.friction, the controllers' nominal, stays the robot file's; absent, nothing changes.
TEST(PlantFriction, RunKeyGivesThePlantItsOwnFrictionAndKeepsTheNominal) {
  const std::string base = "robot: " + kDir + "/robots/three_link.yaml\ncontroller: " + kDir +
                           "/controllers/computed_torque.yaml\nscenario: " + kDir + "/scenarios/three_link_nominal.yaml\n";
  TempFile none(base, "r.yaml");
  const RunConfig without = load_run_config(none.path());
  EXPECT_TRUE(without.robot.plant.friction.empty());
  EXPECT_EQ(&plant_friction(without.robot), &without.robot.friction);

  TempFile one(base + "plant_friction: { coulomb: 0.25, viscous: 0.4 }\n", "r.yaml");
  const RunConfig every = load_run_config(one.path());
  ASSERT_EQ(every.robot.plant.friction.size(), 3u);
  for (const plant::JointFriction& f : every.robot.plant.friction) {
    EXPECT_EQ(f.coulomb, 0.25);
    EXPECT_EQ(f.viscous, 0.4);
  }
  EXPECT_EQ(every.robot.friction[0].coulomb, 0.3);  // three_link.yaml's, the nominal
  EXPECT_EQ(every.robot.friction[2].viscous, 0.02);
  EXPECT_TRUE(every.controller.arm.friction_max == without.controller.arm.friction_max);  // sized from the nominal

  TempFile list(base + "plant_friction:\n  - { coulomb: 0.1 }\n  - { viscous: 0.2 }\n  - { coulomb: 0.3, viscous: 0.4 }\n",
                "r.yaml");
  const RunConfig listed = load_run_config(list.path());
  const std::vector<plant::JointFriction>& joints = plant_friction(listed.robot);
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_EQ(joints[0].coulomb, 0.1);
  EXPECT_EQ(joints[0].viscous, 0.0);
  EXPECT_EQ(joints[1].viscous, 0.2);
  EXPECT_EQ(joints[2].coulomb, 0.3);

  // A run that extends it keeps it, and may replace it.
  TempFile child("extends: " + one.path() + "\n", "child.yaml");
  EXPECT_EQ(load_run_config(child.path()).robot.plant.friction.at(1).viscous, 0.4);
  TempFile replaced("extends: " + one.path() + "\nplant_friction: { coulomb: 0.5 }\n", "child.yaml");
  EXPECT_EQ(load_run_config(replaced.path()).robot.plant.friction.at(1).coulomb, 0.5);
}

TEST(PlantFriction, BadPlantFrictionIsRefusedNamingKeyAndValue) {
  const std::string base = "robot: " + kDir + "/robots/three_link.yaml\ncontroller: " + kDir +
                           "/controllers/rbf_smc.yaml\nscenario: " + kDir + "/scenarios/three_link_nominal.yaml\n";
  const auto load_run = [](const std::string& path) { return load_run_config(path); };
  expect_file_error(base + "plant_friction: { coulomb: -0.1 }\n", load_run, {"plant_friction.coulomb", "'-0.1'"});
  expect_file_error(base + "plant_friction: { viscous: .nan }\n", load_run, {"plant_friction.viscous", "'.nan'"});
  expect_file_error(base + "plant_friction: { coulom: 0.1 }\n", load_run, {"plant_friction.coulom", "unknown key"});
  expect_file_error(base + "plant_friction: [ {coulomb: 1}, {coulomb: 1} ]\n", load_run,
                    {"plant_friction", "a list of 3", "'2 entries'"});
  expect_file_error(base + "plant_friction: [ {coulomb: 1}, {coulomb: 1}, {coulomb: x} ]\n", load_run,
                    {"plant_friction[2].coulomb", "'x'"});
  expect_file_error(base + "plant_friction: 0.2\n", load_run, {"plant_friction", "expected a mapping", "'0.2'"});
  // MuJoCo steps damping + frictionloss: no Stribeck term, and not beside the robot file's own.
  const std::string mujoco = "robot: " + kDir + "/robots/seven_dof_mujoco.yaml\ncontroller: " + kDir +
                             "/controllers/rbf_smc.yaml\nscenario: " + kDir + "/scenarios/seven_dof_nominal.yaml\n";
  expect_file_error(mujoco + "plant_friction: { coulomb: 0.1, stribeck: 0.05 }\n", load_run,
                    {"plant_friction", "joint 1", "stribeck", "no Stribeck term"});
  RobotConfig robot = load_robot_config(kDir + "/robots/seven_dof_mujoco.yaml");
  robot.plant.damping = {0.1};
  expect_config_error([&] { set_plant_friction(robot, std::vector<plant::JointFriction>(7)); },
                      {"plant.damping/frictionloss", "give one of them"});
  RobotConfig rk4 = load_robot_config(kDir + "/robots/three_link.yaml");
  expect_config_error([&] { set_plant_friction(rk4, std::vector<plant::JointFriction>(2)); }, {"2 joints", "has 3"});
  std::vector<plant::JointFriction> stribeck(3);
  stribeck[1].stribeck = 0.05;
  set_plant_friction(rk4, stribeck);  // RK4 has the Stribeck term ...
  expect_config_error([&] { select_plant_backend(rk4, "mujoco"); }, {"joint 2", "no Stribeck term"});  // ... MuJoCo not
  // A Stribeck term in the nominal alone is the controllers' business, not MuJoCo's.
  RobotConfig nominal_stribeck = load_robot_config(kDir + "/robots/three_link.yaml");
  nominal_stribeck.friction[0].stribeck = 0.05;
  expect_config_error([&] { select_plant_backend(nominal_stribeck, "mujoco"); }, {"friction[0].stribeck", "no Stribeck term"});
  set_plant_friction(nominal_stribeck, std::vector<plant::JointFriction>(3));
  EXPECT_NO_THROW(select_plant_backend(nominal_stribeck, "mujoco"));
}

// nominal_friction_error: [low, high], low > -1 (a nominal stays a friction), low <= high, finite.
TEST(CampaignConfig, NominalFrictionErrorIsOptionalAndChecked) {
  const std::string base = "arms: [" + kDir + "/robots/three_link.yaml]\ncontrollers: [" + kDir +
                           "/controllers/rbf_smc.yaml]\nfriction: [ { name: low, coulomb: [0.01, 0.03] } ]\n";
  TempFile none(base, "c.yaml");
  const CampaignConfig without = load_campaign_config(none.path());
  EXPECT_EQ(without.nominal_friction_error.low, 0.0);
  EXPECT_EQ(without.nominal_friction_error.high, 0.0);
  TempFile given(base + "nominal_friction_error: [-0.5, 0.25]\n", "c.yaml");
  const CampaignConfig with = load_campaign_config(given.path());
  EXPECT_EQ(with.nominal_friction_error.low, -0.5);
  EXPECT_EQ(with.nominal_friction_error.high, 0.25);
  expect_file_error(base + "nominal_friction_error: [-1, 0.5]\n", load_campaign_config,
                    {"nominal_friction_error", "low > -1", "-1.000000, 0.500000"});
  expect_file_error(base + "nominal_friction_error: [0.5, -0.5]\n", load_campaign_config,
                    {"nominal_friction_error", "low <= high", "0.500000, -0.500000"});
  expect_file_error(base + "nominal_friction_error: [.inf, 0.5]\n", load_campaign_config,
                    {"nominal_friction_error[0]", "'.inf'"});
  expect_file_error(base + "nominal_friction_error: [0.5]\n", load_campaign_config, {"nominal_friction_error", "2 values"});
  expect_file_error(base + "nominal_friction_error: 0.5\n", load_campaign_config, {"nominal_friction_error", "2 values"});
}

// SPEC §10.1: the shipped controller files give no frame numbers; on every shipped arm the
// derived gains satisfy the discrete-time bound the loader enforces on explicit ones.
TEST(GainsFollowTheArm, DerivedGainsSatisfyTheDiscreteBoundOnEveryShippedArm) {
  for (const char* arm : {"two_link_paper", "two_link_paper_urdf", "three_link", "seven_dof"}) {
    const RobotConfig robot = load_robot_config(kDir + "/robots/" + arm + ".yaml");
    for (const char* c : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"}) {
      const auto file = load_controller_config(kDir + "/controllers/" + c + ".yaml", robot.dof);
      EXPECT_TRUE(file.frame.K.empty() && file.frame.lambda.empty() && file.frame.Ks.empty()) << c;
      const auto resolved = controller_for_robot(file, robot, 1e-3);
      const auto gains = controller::make_frame_gains(resolved.frame, robot.dof);
      for (int i = 0; i < robot.dof; ++i) {
        const double m = resolved.arm.lightest_inertia[i];
        EXPECT_LE(gains.K[i] * 1e-3 / m, controller::kMaxDiscreteGain) << arm << " " << c << " joint " << i;
        EXPECT_LE(gains.Ks[i] / gains.phi * 1e-3 / m, controller::kMaxDiscreteGain) << arm << " " << c << " joint " << i;
        // The rule itself: K_i = m_eff,i·ω_s with ω_s = kDerivedDiscreteGain/T.
        EXPECT_NEAR(gains.K[i], resolved.arm.effective_inertia[i] * controller::kDerivedDiscreteGain / 1e-3, 1e-9 * gains.K[i]);
      }
    }
  }
}

TEST(GainsFollowTheArm, ExplicitUnstableGainIsRefusedWithTheFigure) {
  TempFile f("type: pd_robust\nframe: { lambda: 5.0, K: 20.0, Ks: 1.0 }\n", "c.yaml");
  try {
    make_run_config(kDir + "/robots/seven_dof.yaml", f.path(), kDir + "/scenarios/paper_nominal.yaml");
    FAIL() << "K = 20 on a 0.001 kg·m² wrist must be refused";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const char* part : {"frame.K = [20 20 20 20 20 20 20]", "joint 7: K·T/m_77 = 20 (m_77 = 0.001", "joint 5: K·T/m_55 = 1.7",
                             "lightest configuration", "suggested: frame.K = ["})
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
  // The same numbers are fine on the paper arm (K·T/m = 0.01).
  EXPECT_NO_THROW(make_run_config(kDir + "/robots/two_link_paper.yaml", f.path(), kDir + "/scenarios/paper_nominal.yaml"));
}

// The paper runs keep the paper's numbers, for whichever controller runs them.
TEST(PlantSubstep, DerivedFromTheFastestModeUnlessTheRunGivesOne) {
  // The paper runs keep the paper's 10 kHz plant; the URDF arms' runs derive theirs.
  const RunConfig paper = load_run_config(kDir + "/runs/paper_nominal.yaml");
  EXPECT_FALSE(paper.plant_substep_origin.derived);
  EXPECT_DOUBLE_EQ(paper.plant_substep, 1e-4);
  for (const char* run : {"seven_dof_nominal", "three_link_payload"}) {
    const RunConfig cfg = load_run_config(kDir + "/runs/" + run + ".yaml");
    const PlantSubstep& s = cfg.plant_substep_origin;
    EXPECT_TRUE(s.derived) << run;
    EXPECT_EQ(s.substep, cfg.plant_substep);
    // Derived frame gains put (K + K_s/φ)/m_eff at 2·0.1/T = 200/s, the friction adds its viscous
    // part: the fastest mode is a little above 200/s, so two sub-steps of 0.5 ms.
    EXPECT_GT(s.fastest_rate, 200.0) << run;
    EXPECT_LT(s.fastest_rate, 260.0) << run;
    EXPECT_EQ(s.per_period, 2) << run;
    EXPECT_DOUBLE_EQ(s.substep, 0.5e-3) << run;
    EXPECT_NE(s.describe().find("derived"), std::string::npos);
  }
  // The arm alone (a plant started without a run file): friction over inertia only, slower.
  const RunConfig seven = load_run_config(kDir + "/runs/seven_dof_nominal.yaml");
  const PlantSubstep alone = derive_plant_substep(seven.robot, nullptr, 1e-3);
  EXPECT_LT(alone.fastest_rate, seven.plant_substep_origin.fastest_rate);
  EXPECT_GT(alone.fastest_rate, 0.0);
  // Stiffer explicit gains need more sub-steps.
  controller::ControllerConfig stiff = seven.controller;
  stiff.frame.K = {4 * seven.controller.frame.K[0]};
  for (std::size_t i = 1; i < seven.controller.frame.K.size(); ++i) stiff.frame.K.push_back(4 * seven.controller.frame.K[i]);
  EXPECT_GT(derive_plant_substep(seven.robot, &stiff, 1e-3).per_period, seven.plant_substep_origin.per_period);
}

TEST(RunOverrides, PaperRunsApplyThePaperGainsToEveryController) {
  for (const char* c : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"}) {
    const RunConfig run = load_run_config(kDir + "/runs/paper_nominal.yaml", {"", kDir + "/controllers/" + c + ".yaml", ""});
    EXPECT_EQ(run.controller.type, c);
    EXPECT_EQ(run.controller.frame.lambda, (std::vector<double>{5.0})) << c;
    EXPECT_EQ(run.controller.frame.K, (std::vector<double>{20.0})) << c;
    EXPECT_EQ(run.controller.frame.Ks, (std::vector<double>{1.0})) << c;
    EXPECT_FALSE(run.controller.frame.dead_zone) << c;
    // The paper's case starts 0.1 rad off with zero weights: no start blend (nor gravity seed).
    EXPECT_EQ(run.controller.frame.start_blend, 0.0) << c;
    EXPECT_FALSE(run.controller.frame.gravity_feedforward) << c << ": the paper's f̂ has no nominal gravity";
    // The shipped file alone starts from the measured state, with the nominal gravity fed forward
    // (docs/control-law.md).
    const controller::ControllerConfig shipped = load_controller_config(kDir + "/controllers/" + c + ".yaml", 2);
    EXPECT_EQ(shipped.frame.start_blend, 1.0) << c;
    EXPECT_TRUE(shipped.frame.gravity_feedforward) << c;
  }
  const RunConfig smc = load_run_config(kDir + "/runs/paper_nominal.yaml");
  EXPECT_EQ(smc.controller.rbf_structured.gain_mass, 500.0);
  EXPECT_EQ(smc.controller.rbf_structured.mass.kind, controller::CentreLayout::Kind::Diagonal);
  EXPECT_FALSE(smc.controller.rbf_structured.scale_by_inertia);
  const RunConfig wn = load_run_config(kDir + "/runs/paper_nominal.yaml", {"", kDir + "/controllers/wavelet.yaml", ""});
  EXPECT_EQ(wn.controller.wavelet.gain, 200.0);
}

TEST(RunOverrides, ExtendsAndBadOverridesAreChecked) {
  TempFile f("extends: " + kDir + "/runs/paper_payload.yaml\ncontroller: " + kDir + "/controllers/wavelet.yaml\n", "r.yaml");
  const RunConfig run = load_run_config(f.path());
  EXPECT_EQ(run.scenario.name, "paper_payload");
  EXPECT_EQ(run.controller.type, "wavelet");
  EXPECT_EQ(run.controller.frame.K, (std::vector<double>{20.0}));  // the base run's overrides
  // A misspelt key in a section of another type than the one run is still an error.
  TempFile g("robot: " + kDir + "/robots/two_link_paper.yaml\ncontroller: " + kDir + "/controllers/pd_robust.yaml\n" +
             "scenario: " + kDir + "/scenarios/paper_nominal.yaml\ncontroller_overrides: { wavelet: { gian: 3 } }\n", "r.yaml");
  expect_config_error([&] { load_run_config(g.path()); }, {"controller_overrides.wavelet.gian", "unknown key"});
}

}  // namespace
}  // namespace adaptarm::config
