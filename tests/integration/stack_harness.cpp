#include "stack_harness.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/transport/cdr.hpp"

extern char** environ;

namespace adaptarm::testing {

std::string adaptarm_exe() { return ADAPTARM_EXE; }
std::string config_dir() { return ADAPTARM_CONFIG_DIR; }

TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("adaptarm_it_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

Child::Child(const std::vector<std::string>& args, const std::map<std::string, std::string>& env, const std::string& log) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + log);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(fd);
  if (pid_ < 0) throw std::runtime_error("fork failed");
}

Child::~Child() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

void Child::signal(int sig) {
  if (!reaped_) ::kill(pid_, sig);
}

int Child::wait(double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!reaped_) {
    const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      break;
    }
    if (std::chrono::steady_clock::now() > end) return -1;
    // Polling a child's exit: waitpid has no timeout; 10 ms granularity costs nothing here.
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
}

int run_adaptarm(const std::vector<std::string>& args, const std::string& log, double timeout_s,
                 const std::map<std::string, std::string>& env) {
  std::vector<std::string> full{adaptarm_exe()};
  full.insert(full.end(), args.begin(), args.end());
  Child c(full, env, log);
  const int rc = c.wait(timeout_s);
  if (rc == -1) c.signal(SIGKILL);
  return rc;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class T>
std::vector<T> read_topic(const std::string& mcap_path, const std::string& topic) {
  const recorder::McapReader reader = recorder::McapReader::open(mcap_path);
  std::vector<T> out;
  recorder::MessageFilter filter;
  filter.topics = {topic};
  reader.read_messages(filter, [&](const recorder::MessageView& m) {
    T msg;
    const auto s = transport::cdr_decode(m.data, m.size, msg);
    if (!s) throw std::runtime_error(topic + ": " + s.message());
    out.push_back(std::move(msg));
  });
  return out;
}

template std::vector<msg::JointState> read_topic(const std::string&, const std::string&);
template std::vector<msg::JointCommand> read_topic(const std::string&, const std::string&);
template std::vector<msg::Event> read_topic(const std::string&, const std::string&);
template std::vector<msg::ParamEvent> read_topic(const std::string&, const std::string&);
template std::vector<msg::ControllerStatus> read_topic(const std::string&, const std::string&);

}  // namespace adaptarm::testing
