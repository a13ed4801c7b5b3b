#pragma once
// What the recorder writes beside the messages so a recording describes its run (SPEC §12):
// the QoS each topic's writers offer and its DDS type (Channel.metadata), the run's files
// (Attachments) and the stack settings (the "adaptarm.run" Metadata record). `adaptarm replay`
// reads the QoS back, `adaptarm sim --from` the files and settings.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"
#include "adaptarm/transport/qos.hpp"

namespace adaptarm::recorder {

/// Channel.metadata keys.
inline constexpr char kDdsTypeKey[] = "dds_type";
inline constexpr char kQosReliabilityKey[] = "qos.reliability";  ///< reliable | best_effort
inline constexpr char kQosDurabilityKey[] = "qos.durability";    ///< volatile | transient_local
inline constexpr char kQosHistoryKey[] = "qos.history";          ///< keep_last | keep_all
inline constexpr char kQosDepthKey[] = "qos.depth";
inline constexpr char kQosDeadlineKey[] = "qos.deadline_s";      ///< absent: no deadline

/// The Channel.metadata of a topic whose writers offer `offered`, of DDS type `dds_type`.
recorder::KeyValueMap channel_metadata(const transport::QosProfile& offered, const std::string& dds_type);

/// The offered QoS channel_metadata() stored, or nullopt for a channel without it (files older
/// than the QoS keys). Throws std::invalid_argument naming the key and value of a malformed entry.
std::optional<transport::QosProfile> offered_qos_of(const recorder::KeyValueMap& channel_metadata);

/// Name of the Metadata record describing the run.
inline constexpr char kRunMetadataName[] = "adaptarm.run";
/// Run metadata key: the plant backend that stepped the arm (rk4 | mujoco), the robot file's
/// plant.backend or the `--plant` flag's; `sim --from` steps the same one.
inline constexpr char kPlantBackendKey[] = "plant_backend";
/// Roles of the attached run files. The run metadata maps "file.<role>" to the attachment name
/// (and "path.<role>" to where it was read from).
inline constexpr const char* kRunFileRoles[] = {"run", "robot", "urdf", "controller", "scenario"};
/// The run's `extends:` chain: "file.run.<k>" (k = 1, 2, …) names the attachment of the file the
/// (k-1)-th extends (the 0-th being "file.run"), "path.run.<k>" where it was read from.
std::string run_chain_key(const char* prefix, std::size_t level);

/// One file to attach; `name` is "<role>/<file name>" (a URDF: "robot/<its path relative to the
/// robot file>", so extracting every attachment under one directory keeps the robot file's
/// reference to it valid).
struct AttachedFile {
  std::string role;
  std::string name;
  std::string media_type;
  std::vector<std::uint8_t> data;
};

struct RunDescription {
  std::vector<AttachedFile> files;
  recorder::KeyValueMap metadata;  ///< the "adaptarm.run" record
};

/// The run's files as given to a process (empty = not given).
struct RunFiles {
  std::string run, robot, controller, scenario;
  std::vector<std::string> run_extends;  ///< the file `run` extends, then the one that one extends, …
};

/// Reads the given files (and the URDF the robot file names) into attachments, and fills the run
/// metadata with `settings` plus the version, git describe and "file.<role>" entries. The files
/// of the run's chain are attached as "run/extends/<file>", "run/extends/extends/<file>", …. Throws
/// std::runtime_error naming a file that cannot be read.
RunDescription describe_run(const RunFiles& files, const recorder::KeyValueMap& settings);

}  // namespace adaptarm::recorder
