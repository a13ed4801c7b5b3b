#pragma once
// What a recording says about the software that wrote it (Header.library, the run metadata).

#include <string>

namespace adaptarm::recorder {

/// The project version (CMake project(VERSION)), e.g. "0.1.0".
std::string adaptarm_version();
/// `git describe --always --dirty` of the source tree when the build was configured; empty when
/// the sources are not a git checkout.
std::string adaptarm_git_describe();
/// The MCAP Header.library of adaptarm's files: "adaptarm 0.1.0" (+ " (git DESCRIBE)").
std::string mcap_library_string();

}  // namespace adaptarm::recorder
