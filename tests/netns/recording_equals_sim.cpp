// recording_equals_sim RUN.yaml RECORDING.mcap DURATION_S
// Every recorded JointState against `adaptarm sim` of the run file cut to DURATION_S, bit for
// bit (testing::compare_with_sim). Prints one summary line and exits 0 only when every state of
// the run was recorded and equals the in-process run; 2 on bad input.
#include <cstdio>
#include <exception>
#include <string>

#include "stack_harness.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s RUN.yaml RECORDING.mcap DURATION_S\n", argv[0]);
    return 2;
  }
  try {
    const adaptarm::testing::SimComparison r = adaptarm::testing::compare_with_sim(argv[1], argv[2], std::stod(argv[3]));
    std::printf("%s\n", r.summary().c_str());
    return r.equal() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recording_equals_sim: %s\n", e.what());
    return 2;
  }
}
