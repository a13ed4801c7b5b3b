// adaptarm launch STACK.yaml: the stack's processes on this machine, like docker compose up.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/stack_config.hpp"
#include "adaptarm/launch/process_group.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "commands.hpp"
#include "launch_stack.hpp"

namespace adaptarm::cli {

std::string self_executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the adaptarm executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string config_root() {
  namespace fs = std::filesystem;
  // Installed: <prefix>/share/adaptarm/config beside <prefix>/bin (cmake --install, the .deb),
  // whatever the working directory. A build tree copies nothing: the sources' config/.
  const fs::path installed = fs::path(self_executable()).parent_path() / "../share/adaptarm/config";
  const fs::path sources = fs::path(ADAPTARM_SOURCE_DIR) / "config";
  for (const fs::path& p : {installed, sources}) {
    if (fs::exists(p / "runs")) return fs::canonical(p).string();
  }
  throw config::ConfigError("no config/ directory at " + installed.lexically_normal().string() + " (installed) or " +
                            sources.string() + " (build tree)");
}

std::vector<launch::ProcessSpec> stack_processes(const config::StackConfig& stack,
                                                 const std::map<std::string, std::string>& overrides) {
  std::map<std::string, std::string> defaults = stack.defaults;
  for (const auto& [k, v] : overrides) defaults[k] = v;
  const std::string exe = self_executable();
  // Every process learns which vendor each one runs (the recorder writes it into the recording).
  transport::register_builtin_backends();
  std::string vendors;
  for (const auto& p : stack.processes) {
    std::string vendor = std::string(transport::to_string(transport::default_vendor()));  // $ADAPTARM_DDS or the first built
    for (const auto* env : {&stack.environment, &p.env}) {
      if (env->count("ADAPTARM_DDS")) vendor = env->at("ADAPTARM_DDS");
    }
    if (defaults.count("dds")) vendor = defaults.at("dds");  // --dds beats $ADAPTARM_DDS
    vendors += (vendors.empty() ? "" : ",") + p.name + "=" + vendor;
  }
  // The stack's roster, from its process list: what each process waits for derives from it.
  stack::Roster roster;
  for (const auto& p : stack.processes) {
    stack::Role role;
    if (stack::Roster::role_of_verb(p.verb, role)) roster.add(role);
  }
  std::vector<launch::ProcessSpec> out;
  for (const auto& p : stack.processes) {
    launch::ProcessSpec spec;
    spec.name = p.name;
    spec.argv = {exe, p.verb};
    for (const auto& [k, v] : defaults) {
      spec.argv.push_back("--" + k);
      spec.argv.push_back(v);
    }
    spec.argv.insert(spec.argv.end(), p.args.begin(), p.args.end());
    spec.env = stack.environment;
    for (const auto& [k, v] : p.env) spec.env[k] = v;
    spec.env["ADAPTARM_STACK_VENDORS"] = vendors;
    if (!spec.env.count(stack::kRosterEnv)) spec.env[stack::kRosterEnv] = roster.to_string();
    spec.ends_run = p.ends_run;
    out.push_back(std::move(spec));
  }
  return out;
}

StackOutcome run_stack(const std::vector<launch::ProcessSpec>& specs, std::ostream& out, double grace_s) {
  launch::ProcessGroup group(out);
  for (const auto& s : specs) group.start(s);
  const auto results = group.wait(stack::ShutdownFlag::flag(), std::chrono::milliseconds(std::llround(grace_s * 1e3)));
  StackOutcome outcome;
  std::string verdict, other;  // the run's verdict (e-stop, divergence) explains more than a stopped process
  for (const auto& r : results) {
    if (r.ok()) continue;
    out << "[launch] FAILED " << r.describe() << '\n';
    std::string& slot = r.failure.empty() ? other : verdict;
    if (slot.empty()) slot = r.describe();
  }
  outcome.failure = verdict.empty() ? other : verdict;
  const bool process_failed = !other.empty(), run_failed = !verdict.empty();
  outcome.exit_code = process_failed ? 1 : run_failed ? launch::kRunFailedExitCode : 0;
  return outcome;
}

void register_launch(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string stack_file;
    std::vector<std::string> sets;
    double grace = 5.0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("launch", "Start the processes of a stack file locally (config/stacks/*.yaml)");
  cmd->add_option("stack", o->stack_file, "Stack file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", o->sets, "Override a shared flag for every process: KEY=VALUE (e.g. domain=7, dds=fastdds)");
  cmd->add_option("--grace", o->grace, "Seconds a process gets to stop on its own, then after SIGTERM")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      stack::ShutdownFlag::install();
      const config::StackConfig stack = config::load_stack_config(o->stack_file);
      std::map<std::string, std::string> overrides;
      for (const auto& s : o->sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set expects KEY=VALUE, got '" + s + "'");
        overrides[s.substr(0, eq)] = s.substr(eq + 1);
      }
      // Like a process's --domain: --set domain=N, else $ADAPTARM_DOMAIN_ID, else the stack's.
      if (const auto env_domain = transport::environment_domain_id(); env_domain && overrides.count("domain") == 0) {
        overrides["domain"] = std::to_string(*env_domain);
      }
      std::cout << "[launch] stack '" << stack.name << "': " << stack.processes.size() << " processes\n";
      const StackOutcome outcome = run_stack(stack_processes(stack, overrides), std::cout, o->grace);
      if (outcome.exit_code != 0) std::cout << "[launch] run failed: " << outcome.failure << '\n';
      return outcome.exit_code;
    };
  });
}

}  // namespace adaptarm::cli
