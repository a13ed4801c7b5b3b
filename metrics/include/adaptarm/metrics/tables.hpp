#pragma once
// The comparison table (controller × scenario × joint) as CSV and as markdown.
#include <string>
#include <vector>

#include "adaptarm/metrics/run_metrics.hpp"

namespace adaptarm::metrics {

/// One row per run and joint, every metric, machine-readable.
std::string to_csv(const std::vector<RunMetrics>& runs);
/// The human table: RMS |e| after the window per joint, max |e|, RMS τ, torque TV, with dt.
std::string to_markdown(const std::vector<RunMetrics>& runs);

}  // namespace adaptarm::metrics
