// adaptarm: one CLI for every verb (SPEC §5). Thin: parse, dispatch, map exceptions to exit codes.
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/version.hpp"
#include "commands.hpp"

#ifdef ADAPTARM_SINGLE_VERB
namespace {
/// `adaptarm-recorder --help` shows "Usage: adaptarm-recorder [OPTIONS]", not the verb it runs
/// ("adaptarm-recorder record").
class SingleVerbFormatter : public CLI::Formatter {
 public:
  explicit SingleVerbFormatter(std::string executable) : executable_(std::move(executable)) {}
  std::string make_usage(const CLI::App* app, std::string) const override {
    return CLI::Formatter::make_usage(app, executable_);
  }

 private:
  std::string executable_;
};
}  // namespace
#endif

// Built twice: as `adaptarm` (every verb) and, with ADAPTARM_SINGLE_VERB="plant" etc., as the
// process executables adaptarm-plant, …, which behave exactly like `adaptarm plant …`.
int main(int argc, char** argv) {
  CLI::App app{"adaptarm: adaptive RBF-SMC robot-arm control stack over DDS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("adaptarm ") + adaptarm::version_string());
  app.fallthrough();  // before the verbs, which inherit it: `adaptarm plant --version` works too
  std::function<int()> run;
#ifdef ADAPTARM_SINGLE_VERB
  const std::string executable = argv[0];
  app.formatter(std::make_shared<SingleVerbFormatter>(executable.substr(executable.find_last_of('/') + 1)));
#endif
  for (auto reg : adaptarm::cli::kAllVerbs) reg(app, run);
  std::vector<char*> args(argv, argv + argc);
#ifdef ADAPTARM_SINGLE_VERB
  static char verb[] = ADAPTARM_SINGLE_VERB;
  args.insert(args.begin() + 1, verb);
#endif
  argc = static_cast<int>(args.size());
  argv = args.data();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every bad command line (a missing file, an unknown flag) exits
    // 1 like any other bad input, not with CLI11's own codes (105, 106, …): docs exit codes.
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    return run ? run() : 0;
  } catch (const std::exception& e) {
    std::cerr << "adaptarm: error: " << e.what() << '\n';
    return 1;
  }
}
