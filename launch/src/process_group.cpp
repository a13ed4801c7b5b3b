#include "adaptarm/launch/process_group.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace adaptarm::launch {

std::string ProcessResult::describe() const {
  if (killed_after_grace) return name + ": did not stop after SIGTERM, killed";
  if (signal != 0) return name + ": killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return name + ": exit code " + std::to_string(exit_code) + (failure.empty() ? "" : ": " + failure);
}

struct ProcessGroup::Child {
  ProcessSpec spec;
  pid_t pid = -1;
  int fd = -1;  // read end of its stdout+stderr
  std::string pending;
  bool exited = false;
  bool term_sent = false;
  std::chrono::steady_clock::time_point term_at{};
  ProcessResult result;
};

ProcessGroup::ProcessGroup(std::ostream& out) : out_(out) {}

ProcessGroup::~ProcessGroup() {
  for (Child* c : children_) {
    if (!c->exited && c->pid > 0) {
      ::kill(c->pid, SIGKILL);
      ::waitpid(c->pid, nullptr, 0);
    }
    if (c->fd >= 0) ::close(c->fd);
    delete c;
  }
}

void ProcessGroup::start(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw std::runtime_error("launch: process '" + spec.name + "' has no command");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("launch: pipe for '" + spec.name + "': " + strerror(errno));
  // Everything exec needs is built before fork: the child only calls async-signal-safe functions.
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const auto eq = kv.find('=');
    if (eq != std::string::npos && spec.env.count(kv.substr(0, eq))) continue;
    env_strings.push_back(kv);
  }
  for (const auto& [k, v] : spec.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = spec.argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);

  const pid_t launcher = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("launch: fork for '" + spec.name + "': " + strerror(errno));
  if (pid == 0) {
    // A launcher killed outright (SIGKILL, a caller's timeout) still stops its stack: orphans
    // would stay on the domain and disturb the next run there. SIGTERM: a clean stop (the
    // recorder closes its file). The launcher forks from its main thread, which lives until it exits.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != launcher) ::_exit(127);  // the launcher died before prctl
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::setpgid(0, 0);  // own group: a terminal Ctrl-C reaches the launcher, which stops children in order
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "launch: exec failed\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fds[1]);
  auto* c = new Child{};
  c->spec = spec;
  c->pid = pid;
  c->fd = fds[0];
  c->result.name = spec.name;
  children_.push_back(c);
  name_width_ = std::max(name_width_, spec.name.size());
}

void ProcessGroup::pump_output(int timeout_ms) {
  std::vector<pollfd> pfds;
  std::vector<Child*> owners;
  for (Child* c : children_) {
    if (c->fd >= 0) {
      pfds.push_back({c->fd, POLLIN, 0});
      owners.push_back(c);
    }
  }
  if (pfds.empty()) {
    ::poll(nullptr, 0, timeout_ms);
    return;
  }
  if (::poll(pfds.data(), pfds.size(), timeout_ms) <= 0) return;
  for (std::size_t i = 0; i < pfds.size(); ++i) {
    if (!(pfds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    Child* c = owners[i];
    char buf[4096];
    const ssize_t n = ::read(c->fd, buf, sizeof buf);
    if (n > 0) c->pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = c->pending.find('\n')) != std::string::npos) {
      const std::string line = c->pending.substr(0, nl);
      out_ << '[' << c->spec.name << std::string(name_width_ - c->spec.name.size(), ' ') << "] " << line << '\n';
      if (const auto at = line.find(kRunFailedMarker); at != std::string::npos) {
        c->result.failure = line.substr(at + std::strlen(kRunFailedMarker));
      }
      c->pending.erase(0, nl + 1);
    }
    if (n <= 0) {  // EOF: flush a last partial line
      if (!c->pending.empty()) out_ << '[' << c->spec.name << "] " << c->pending << '\n';
      c->pending.clear();
      ::close(c->fd);
      c->fd = -1;
    }
  }
  out_.flush();
}

std::vector<ProcessResult> ProcessGroup::wait(const std::atomic<bool>& stop, std::chrono::milliseconds grace) {
  using Clock = std::chrono::steady_clock;
  bool stopping = false;
  Clock::time_point stop_since{};
  auto begin_stop = [&] {
    if (!stopping) {
      stopping = true;
      stop_since = Clock::now();
    }
  };
  for (;;) {
    pump_output(50);
    bool all_done = true;
    for (Child* c : children_) {
      if (c->exited) continue;
      int status = 0;
      const pid_t r = ::waitpid(c->pid, &status, WNOHANG);
      if (r == c->pid) {
        c->exited = true;
        if (WIFEXITED(status)) c->result.exit_code = WEXITSTATUS(status);
        // A process we asked to stop and that then died of SIGTERM did what we asked.
        if (WIFSIGNALED(status)) {
          c->result.signal = WTERMSIG(status);
          if (c->term_sent && c->result.signal == SIGTERM) {
            c->result.signal = 0;
            c->result.exit_code = 0;
          }
          if (c->result.signal == SIGKILL && c->term_sent) {
            c->result.signal = 0;
            c->result.killed_after_grace = true;
          }
        }
        if (c->spec.ends_run || !c->result.ok()) begin_stop();
      } else {
        all_done = false;
      }
    }
    if (all_done) break;
    if (stop) begin_stop();
    if (stopping) {
      const auto elapsed = Clock::now() - stop_since;
      for (Child* c : children_) {
        if (c->exited) continue;
        // Ctrl-C: SIGTERM at once; run over: first let them finish on their own.
        if (!c->term_sent && (elapsed >= grace || stop)) {
          ::kill(c->pid, SIGTERM);
          c->term_sent = true;
          c->term_at = Clock::now();
        } else if (c->term_sent && Clock::now() - c->term_at >= grace) {
          ::kill(c->pid, SIGKILL);
        }
      }
    }
  }
  while ([&] {
    for (Child* c : children_) if (c->fd >= 0) return true;
    return false;
  }()) {
    pump_output(50);
  }
  std::vector<ProcessResult> results;
  for (Child* c : children_) results.push_back(c->result);
  return results;
}

}  // namespace adaptarm::launch
