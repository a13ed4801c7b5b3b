#pragma once
#include <string>

#include "adaptarm/nodes/arm_node.hpp"

namespace adaptarm::cli {

/// Loop statistics of a plant run as JSON: steps, deadline misses, safe-mode entries, and in
/// realtime mode state→command latency and period jitter (median, p99, max, in µs).
void write_plant_stats(const std::string& path, const nodes::ArmNodeStats& stats, double period);

}  // namespace adaptarm::cli
