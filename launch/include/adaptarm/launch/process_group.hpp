#pragma once
// Starting a stack's processes locally (SPEC §5 `adaptarm launch`): fork/exec each, prefix every
// output line with the process name, stop them all on request or when the run ends, and report
// who failed. POSIX only.
#include <atomic>
#include <chrono>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace adaptarm::launch {

/// A process that ends a run as failed (SPEC §11: diverged, e-stopped) prints one line containing
/// this marker followed by the reason; the launcher keeps the last such reason per process.
inline constexpr const char* kRunFailedMarker = "run failed: ";
/// The exit code of a run that failed (an error of the process itself exits 1).
inline constexpr int kRunFailedExitCode = 2;

struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;            ///< argv[0] is the executable path
  std::map<std::string, std::string> env;   ///< added to (overriding) the launcher's environment
  bool ends_run = false;                    ///< its exit ends the run for everyone
};

struct ProcessResult {
  std::string name;
  int exit_code = -1;       ///< when it exited normally
  int signal = 0;           ///< when a signal ended it
  bool killed_after_grace = false;  ///< did not stop on SIGTERM in time
  std::string failure;      ///< the text after its last kRunFailedMarker line, if any
  bool ok() const { return signal == 0 && exit_code == 0 && !killed_after_grace; }
  std::string describe() const;
};

class ProcessGroup {
 public:
  /// Prefixed output goes to `out` (one writer thread: this one, inside wait()).
  explicit ProcessGroup(std::ostream& out);
  ~ProcessGroup();  ///< kills whatever still runs
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// Starts one process; throws std::runtime_error (naming it) if fork/exec set-up fails.
  void start(const ProcessSpec& spec);

  /// Runs until every process has exited. When `stop` becomes true, or a process with
  /// ends_run exits, the others get `grace` to finish on their own, then SIGTERM, then after
  /// another `grace` SIGKILL. A process that fails ends the run for the others too.
  std::vector<ProcessResult> wait(const std::atomic<bool>& stop, std::chrono::milliseconds grace);

 private:
  struct Child;
  void pump_output(int timeout_ms);
  std::ostream& out_;
  std::vector<Child*> children_;
  std::size_t name_width_ = 0;
};

}  // namespace adaptarm::launch
