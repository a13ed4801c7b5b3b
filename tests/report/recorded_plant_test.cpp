// A recording names the plant backend that stepped its arm (run metadata "plant_backend": the
// robot file's plant.backend or the stack's --plant), and `sim --from` (load_recorded_run) steps
// that backend again; a recording without the key (older recorders) steps the robot file's.
#include <gtest/gtest.h>

#include <string>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/recorder/recording.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/rerun.hpp"
#include "stack_harness.hpp"

namespace adaptarm::report {
namespace {

using adaptarm::testing::TempDir;
using adaptarm::testing::config_dir;

/// A recording of the 7-DOF run files (no messages: load_recorded_run reads only the files and
/// the run metadata) whose metadata says `backend` (none when empty).
std::string record_seven_dof(const TempDir& dir, const std::string& backend) {
  recorder::RunFiles files;
  files.robot = config_dir() + "/robots/seven_dof.yaml";
  files.controller = config_dir() + "/controllers/rbf_smc.yaml";
  files.scenario = config_dir() + "/scenarios/seven_dof_nominal.yaml";
  recorder::KeyValueMap settings{{"mode", "lockstep"}, {"control_period", "0.001"}, {"plant_substep", "0.0005"}};
  if (!backend.empty()) settings[recorder::kPlantBackendKey] = backend;
  const recorder::RunDescription run = recorder::describe_run(files, settings);
  const std::string path = dir.file("plant_" + (backend.empty() ? std::string("none") : backend) + ".mcap");
  recorder::Recording recording(path);
  for (const recorder::AttachedFile& f : run.files) EXPECT_TRUE(recording.add_attachment(f.name, f.media_type, f.data, 0));
  EXPECT_TRUE(recording.add_metadata(recorder::kRunMetadataName, run.metadata));
  EXPECT_TRUE(recording.close());
  return path;
}

std::string recorded_backend(const TempDir& dir, const std::string& path) {
  const recorder::McapReader reader = recorder::McapReader::open(path);
  return load_recorded_run(reader, path, dir.file("extracted")).run.robot.plant.backend;
}

TEST(RecordedPlant, SimFromStepsThePlantBackendTheRecordingNames) {
  TempDir dir;
  // seven_dof.yaml names no backend (rk4): the metadata decides.
  EXPECT_EQ(recorded_backend(dir, record_seven_dof(dir, "mujoco")), "mujoco");
  EXPECT_EQ(recorded_backend(dir, record_seven_dof(dir, "rk4")), "rk4");
  EXPECT_EQ(recorded_backend(dir, record_seven_dof(dir, "")), "rk4");  // an older recording: the robot file's
}

TEST(RecordedPlant, AnUnknownRecordedBackendIsRefusedNamingTheKeyAndValue) {
  TempDir dir;
  const std::string path = record_seven_dof(dir, "ode");
  try {
    recorded_backend(dir, path);
    FAIL() << "a recording naming plant backend 'ode' was re-run";
  } catch (const ReportError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("plant_backend = 'ode'"), std::string::npos) << message;
    EXPECT_NE(message.find("expected rk4 or mujoco"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace adaptarm::report
