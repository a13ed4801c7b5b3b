#pragma once
// Shared by `adaptarm launch` and `adaptarm demo`: a stack file turned into processes and run.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "adaptarm/config/stack_config.hpp"
#include "adaptarm/launch/process_group.hpp"

namespace adaptarm::cli {

/// This executable's path (children run `adaptarm <verb>` of the same build).
std::string self_executable();
/// The shipped config/ directory: <prefix>/share/adaptarm/config when installed, else the sources'.
std::string config_root();
/// argv/env of each process: the verb, the stack's shared flags (overridden by `overrides`),
/// then its own args.
std::vector<launch::ProcessSpec> stack_processes(const config::StackConfig& stack,
                                                 const std::map<std::string, std::string>& overrides);
struct StackOutcome {
  /// 0: every process succeeded; launch::kRunFailedExitCode: the run failed (a process reported
  /// an e-stop or a divergence, SPEC §11) and nothing else did; 1: a process failed otherwise.
  int exit_code = 0;
  std::string failure;  ///< which process failed and why (the run's verdict first), empty if none
};
/// Runs them to the end. Every failed process is reported on `out`.
StackOutcome run_stack(const std::vector<launch::ProcessSpec>& specs, std::ostream& out, double grace_s);

}  // namespace adaptarm::cli
