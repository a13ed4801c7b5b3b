// adaptarm: one CLI for every verb (SPEC §5). Thin: parse, dispatch, map exceptions to exit codes.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"adaptarm: adaptive RBF-SMC robot-arm control stack over DDS"};
  app.require_subcommand(1);
  std::function<int()> run;
  for (auto reg : {adaptarm::cli::register_sim}) reg(app, run);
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
