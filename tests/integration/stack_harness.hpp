#pragma once
// Helpers for tests that run real adaptarm processes over real DDS on this machine: temporary
// directories, child processes we can kill, stack files, and reading recordings back.
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/stack/settings.hpp"
#include "adaptarm/stack/stack_qos.hpp"
#include "adaptarm/transport/messages.hpp"
#include "adaptarm/transport/participant.hpp"
#include "test_domain.hpp"  // test_domain(): the domains a test may use (tests/support)

namespace adaptarm::testing {

/// The adaptarm executable under test and the repository's config/ directory.
std::string adaptarm_exe();
std::string config_dir();

/// A fresh directory removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// One child process with its output in a log file; killed (SIGKILL) at destruction if running.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::map<std::string, std::string>& env, const std::string& log);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  void signal(int sig);
  /// Waits for exit; returns the exit code, or 128 + signal. -1 if still running after timeout_s.
  int wait(double timeout_s);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

/// Runs `adaptarm args…` to completion (timeout_s), output to `log`; returns its exit code.
int run_adaptarm(const std::vector<std::string>& args, const std::string& log, double timeout_s,
                 const std::map<std::string, std::string>& env = {});
/// The same, with `output` set to what it wrote to `log`.
int run_adaptarm(const std::vector<std::string>& args, const std::string& log, double timeout_s, std::string& output);

std::string read_file(const std::string& path);
/// The integer `"key": N` of a stats JSON text (the plant's --stats); -1 when absent.
long long json_int(const std::string& text, const std::string& key);

/// A Cyclone DDS participant of the test process itself on `domain` (to watch or feed a stack).
std::unique_ptr<transport::Participant> cyclone_participant(int domain);

/// The test's own peer on `domain`: a Cyclone participant (cyclone_participant) that reads and
/// writes with the stack's QoS of `mode`, to watch or feed a stack of processes.
struct Peer {
  Peer(int domain_id, transport::ClockMode mode) : domain(domain_id), participant(cyclone_participant(domain_id)) {
    stack.mode = mode;
  }
  template <class T>
  auto subscribe(std::string_view topic) {
    return participant->create_subscriber<T>(adaptarm::stack::stack_qos(topic, stack));
  }
  template <class T>
  auto publisher(std::string_view topic) {
    return participant->create_publisher<T>(adaptarm::stack::stack_qos(topic, stack));
  }
  int domain;
  adaptarm::stack::StackSettings stack;
  std::unique_ptr<transport::Participant> participant;
};

/// `adaptarm VERB --run RUN --dds cyclonedds --domain DOMAIN EXTRA…`: one process of a Cyclone stack.
std::vector<std::string> cyclone_process(const std::string& verb, const std::string& run, int domain,
                                         const std::vector<std::string>& extra = {});

/// Waits (bounded) until `pred` holds on a message of `sub`, feeding every message taken to `seen`.
template <class T, class Pred>
bool wait_for(transport::Subscriber<T>& sub, Pred pred, std::chrono::seconds timeout, std::vector<T>* seen = nullptr) {
  using namespace std::chrono_literals;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    sub.wait_for_data(20ms);
    for (auto& m : sub.take_all()) {
      if (seen) seen->push_back(m);
      if (pred(m)) return true;
    }
  }
  return false;
}

/// A lockstep recording against `adaptarm sim` of the same run file cut to `duration_s`.
struct SimComparison {
  std::size_t states = 0, expected = 0;  ///< distinct recorded seqs; sim steps + 1
  std::size_t mismatches = 0;            ///< recorded q/q̇ ≠ sim's, or repeated copies that differ
  std::size_t missing = 0, beyond = 0;   ///< seqs of the run not recorded; recorded past its end
  std::size_t duplicates = 0;            ///< repeated copies (the plant re-sends an unanswered state)
  std::string first_mismatch = "-";
  double max_q_error = 0;                ///< max |q − q_sim| over the recorded seqs of the run
  bool equal() const { return mismatches == 0 && missing == 0 && beyond == 0 && states > 0; }
  std::string summary() const;
};
/// Every JointState of the recording (channels recognised by schema, any prefix) compared bit for
/// bit with the in-process run.
SimComparison compare_with_sim(const std::string& run_file, const std::string& mcap_path, double duration_s);

/// Every decoded message of one topic type in a recording, in log-time order.
template <class T>
std::vector<T> read_topic(const std::string& mcap_path, const std::string& topic);

}  // namespace adaptarm::testing
