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
/// argv/env of each process: the verb, the stack's shared flags (overridden by `overrides`),
/// then its own args.
std::vector<launch::ProcessSpec> stack_processes(const config::StackConfig& stack,
                                                 const std::map<std::string, std::string>& overrides);
/// Runs them to the end; 0 when every process succeeded. Failures are reported on `out`.
int run_stack(const std::vector<launch::ProcessSpec>& specs, std::ostream& out, double grace_s);

}  // namespace adaptarm::cli
