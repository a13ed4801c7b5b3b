#include "adaptarm/recorder/build_info.hpp"

namespace adaptarm::recorder {

std::string adaptarm_version() { return ADAPTARM_VERSION; }

std::string adaptarm_git_describe() { return ADAPTARM_GIT_DESCRIBE; }

std::string mcap_library_string() {
  const std::string describe = adaptarm_git_describe();
  return "adaptarm " + adaptarm_version() + (describe.empty() ? "" : " (git " + describe + ")");
}

}  // namespace adaptarm::recorder
