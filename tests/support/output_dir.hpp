#pragma once
// The command line of the tests' file generators (fuzz seed makers, sample writers):
// PROGRAM OUT_DIR.
#include <cstdlib>
#include <iostream>
#include <string>

namespace adaptarm::test_support {

/// OUT_DIR, the one argument; anything else prints the usage and exits 2.
inline std::string output_dir_argument(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << (argc > 0 ? argv[0] : "generator") << " OUT_DIR\n";
    std::exit(2);
  }
  return argv[1];
}

}  // namespace adaptarm::test_support
