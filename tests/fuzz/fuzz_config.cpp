// libFuzzer target: the strict YAML loaders (SPEC §7, §11). The first byte picks the loader, the
// rest is the file's text. A bad file must end in config::ConfigError (file, key, value) or the
// std::invalid_argument of a constructor; anything else escaping, or a crash, is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/controller_config.hpp"
#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/config/stack_config.hpp"

namespace {

namespace fs = std::filesystem;

// The loaders read files, and resolve references (../robots/two_link_paper.urdf) against the
// file's folder. So each input is written to inputs/ of a scratch folder whose siblings link to
// the repository's config/ folders: references resolve as in a real file, nothing is written
// into the repository.
// The pid keeps parallel runs apart; padded to pid_max's 7 digits, every run's paths have the same
// length (a reproducible run, run_fuzz.sh --runs, must not depend on how many digits a pid has).
fs::path scratch_root() {
  char pid[16];
  std::snprintf(pid, sizeof pid, "%07d", static_cast<int>(::getpid()));
  return fs::temp_directory_path() / (std::string("adaptarm_fuzz_config.") + pid);
}

const fs::path& inputs_dir() {
  static const fs::path dir = [] {
    const fs::path root = scratch_root();
    fs::create_directories(root / "inputs");
    for (const char* sub : {"robots", "controllers", "scenarios", "runs", "stacks", "qos"}) {
      std::error_code ignored;  // exists already: fine
      fs::create_directory_symlink(fs::path(ADAPTARM_CONFIG_DIR) / sub, root / sub, ignored);
    }
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_root(), ignored);  // removes the links, not what they point to
    });
    return root / "inputs";
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kLoaders[] = {"controller", "robot", "scenario", "run", "stack"};
  const int loader = data[0] % 5;
  const std::string path = (inputs_dir() / (std::string(kLoaders[loader]) + ".yaml")).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    switch (loader) {
      case 0: adaptarm::config::load_controller_config(path, 2); break;
      case 1: adaptarm::config::load_robot_config(path); break;
      case 2: adaptarm::config::bind_scenario(adaptarm::config::load_scenario_config(path), 2); break;
      case 3: adaptarm::config::load_run_config(path); break;
      case 4: adaptarm::config::load_stack_config(path); break;
    }
  } catch (const adaptarm::config::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
