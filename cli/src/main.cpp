// adaptarm: one CLI for every verb (SPEC §5). Thin: parse, dispatch, map exceptions to exit codes.
#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

#include "adaptarm/version.hpp"
#include "commands.hpp"

// Built twice: as `adaptarm` (every verb) and, with ADAPTARM_SINGLE_VERB="plant" etc., as the
// process executables adaptarm-plant, …, which behave exactly like `adaptarm plant …`.
int main(int argc, char** argv) {
  CLI::App app{"adaptarm: adaptive RBF-SMC robot-arm control stack over DDS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("adaptarm ") + adaptarm::version_string());
  app.fallthrough();  // before the verbs, which inherit it: `adaptarm plant --version` works too
  std::function<int()> run;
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
    return app.exit(e);
  }
  try {
    return run ? run() : 0;
  } catch (const std::exception& e) {
    std::cerr << "adaptarm: error: " << e.what() << '\n';
    return 1;
  }
}
