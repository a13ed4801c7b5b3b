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

// The cells of these tables, for other tables written the same way (adaptarm tune's).
/// A number as printf(spec) writes it.
std::string format_number(double v, const char* spec = "%.4g");
/// A CSV field (RFC 4180): quoted when it holds a comma, quote or newline.
std::string csv_field(const std::string& v);
/// A markdown table cell: '|' (as in "|τ|") escaped, as it would end the cell.
std::string markdown_cell(const std::string& v);

}  // namespace adaptarm::metrics
