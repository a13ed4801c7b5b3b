#pragma once
// Per-step CSV of a closed-loop run (for plots of an in-process run; numbers read back exactly).
#include <fstream>
#include <string>

#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::cli {

class SeriesWriter {
 public:
  SeriesWriter(const std::string& path, int dof);
  void write(const sim::StepView& v);

 private:
  std::ofstream out_;
  int dof_;
};

}  // namespace adaptarm::cli
