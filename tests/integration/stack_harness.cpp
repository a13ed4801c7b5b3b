#include "stack_harness.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/cdr.hpp"

extern char** environ;

namespace adaptarm::testing {

std::string adaptarm_exe() { return ADAPTARM_EXE; }
std::string config_dir() { return ADAPTARM_CONFIG_DIR; }

std::unique_ptr<transport::Participant> cyclone_participant(int domain) {
  transport::register_builtin_backends();
  transport::TransportConfig t;
  t.vendor = transport::Vendor::kCycloneDds;
  t.domain_id = test_domain(domain);
  return transport::make_participant(t);
}

std::vector<std::string> cyclone_process(const std::string& verb, const std::string& run, int domain,
                                         const std::vector<std::string>& extra) {
  std::vector<std::string> args{adaptarm_exe(), verb, "--run", run, "--dds", "cyclonedds", "--domain", test_domain_text(domain)};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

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
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0) {
    // A test killed by ctest's timeout takes its stack with it: orphaned processes would stay on
    // the test's domain and partition and disturb the next run there.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the test died before prctl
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

int run_adaptarm(const std::vector<std::string>& args, const std::string& log, double timeout_s, std::string& output) {
  const int rc = run_adaptarm(args, log, timeout_s);
  output = read_file(log);
  return rc;
}

long long json_int(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\":");
  return at == std::string::npos ? -1 : std::stoll(text.substr(at + key.size() + 3));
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

std::string SimComparison::summary() const {
  std::ostringstream max_q;
  max_q << max_q_error;
  return "states=" + std::to_string(states) + " expected=" + std::to_string(expected) + " mismatches=" +
         std::to_string(mismatches) + " missing=" + std::to_string(missing) + " duplicates=" + std::to_string(duplicates) +
         " beyond=" + std::to_string(beyond) + " first_mismatch=" + first_mismatch +
         " max_q_error=" + max_q.str();
}

SimComparison compare_with_sim(const std::string& run_file, const std::string& mcap_path, double duration_s) {
  config::RunConfig run = config::load_run_config(run_file);
  run.scenario.duration = duration_s;
  std::vector<std::vector<double>> q_ref, qd_ref;
  const sim::RunResult ref = sim::run_closed_loop(run, [&](const sim::StepView& v) {
    q_ref.emplace_back(v.plant.q().data(), v.plant.q().data() + v.plant.q().size());
    qd_ref.emplace_back(v.plant.qd().data(), v.plant.qd().data() + v.plant.qd().size());
  });
  q_ref.emplace_back(ref.final_q.data(), ref.final_q.data() + ref.final_q.size());
  qd_ref.emplace_back(ref.final_qd.data(), ref.final_qd.data() + ref.final_qd.size());

  SimComparison r;
  r.expected = q_ref.size();
  std::map<std::uint64_t, msg::JointState> states;
  const recorder::McapReader reader = recorder::McapReader::open(mcap_path);
  reader.read_messages({}, [&](const recorder::MessageView& m) {
    if (m.schema == nullptr || m.schema->name != "adaptarm::msg::JointState") return;
    msg::JointState s;
    const auto status = transport::cdr_decode(m.data, m.size, s);
    if (!status) throw std::runtime_error(mcap_path + ": joint_state: " + status.message());
    const auto [it, fresh] = states.emplace(s.seq, s);
    if (!fresh) {
      ++r.duplicates;
      if (!(it->second == s)) ++r.mismatches;
    }
  });
  r.states = states.size();
  for (std::uint64_t k = 0; k < q_ref.size(); ++k) {
    const auto it = states.find(k);
    if (it == states.end()) {
      ++r.missing;
      continue;
    }
    for (std::size_t j = 0; j < it->second.q.size() && j < q_ref[k].size(); ++j) {
      r.max_q_error = std::max(r.max_q_error, std::abs(it->second.q[j] - q_ref[k][j]));
    }
    if (it->second.q != q_ref[k] || it->second.qd != qd_ref[k]) {
      if (r.first_mismatch == "-") r.first_mismatch = std::to_string(k);
      ++r.mismatches;
    }
  }
  for (auto it = states.lower_bound(q_ref.size()); it != states.end(); ++it) ++r.beyond;
  return r;
}

template std::vector<msg::JointState> read_topic(const std::string&, const std::string&);
template std::vector<msg::JointCommand> read_topic(const std::string&, const std::string&);
template std::vector<msg::Event> read_topic(const std::string&, const std::string&);
template std::vector<msg::ParamEvent> read_topic(const std::string&, const std::string&);
template std::vector<msg::ControllerStatus> read_topic(const std::string&, const std::string&);

}  // namespace adaptarm::testing
