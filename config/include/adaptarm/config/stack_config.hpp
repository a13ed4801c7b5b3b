#pragma once
// Stack files (config/stacks/*.yaml): the processes `adaptarm launch` starts, like a compose file.
#include <map>
#include <string>
#include <vector>

namespace adaptarm::config {

struct StackProcess {
  std::string name;                         ///< prefix of its output lines
  std::string verb;                         ///< plant | controller | supervisor | record | any adaptarm verb
  std::vector<std::string> args;            ///< extra arguments, passed as written
  std::map<std::string, std::string> env;   ///< added to the stack's environment
  /// When this process exits, the run is over: the others get a grace period to finish on their
  /// own (they see run_end), then SIGTERM.
  bool ends_run = false;
};

struct StackConfig {
  std::string name;
  std::string source_file;
  std::map<std::string, std::string> environment;  ///< for every process
  /// Shared flags (`--key value`) given to every process verb: run, dds, domain, prefix,
  /// partition, mode, period, log-level. A `run` path is resolved against the stack file.
  std::map<std::string, std::string> defaults;
  std::vector<StackProcess> processes;
};

StackConfig load_stack_config(const std::string& path);

}  // namespace adaptarm::config
