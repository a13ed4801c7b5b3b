#include "adaptarm/metrics/tables.hpp"

#include <cstdio>
#include <sstream>

namespace adaptarm::metrics {

std::string format_number(double v, const char* spec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

std::string markdown_cell(const std::string& v) {
  std::string out;
  for (char c : v) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string to_csv(const std::vector<RunMetrics>& runs) {
  std::ostringstream os;
  os << "controller,scenario,joint,sample_period_s,window_start_s,duration_s,rms_error_rad,"
        "rms_error_after_rad,max_error_rad,max_error_after_rad,iae_rad_s,rms_torque_Nm,"
        "torque_tv_Nm_per_s,peak_torque_Nm,failure\n";
  for (const auto& r : runs) {
    for (size_t i = 0; i < r.joints.size(); ++i) {
      const auto& j = r.joints[i];
      os << r.controller << ',' << r.scenario << ',' << i + 1 << ',' << format_number(r.sample_period, "%.6g")
         << ',' << format_number(r.window_start, "%.6g") << ',' << format_number(r.duration, "%.6g") << ','
         << format_number(j.rms_error, "%.9g") << ',' << format_number(j.rms_error_after, "%.9g") << ','
         << format_number(j.max_error, "%.9g") << ',' << format_number(j.max_error_after, "%.9g") << ','
         << format_number(j.iae, "%.9g") << ',' << format_number(j.rms_torque, "%.9g") << ','
         << format_number(j.torque_tv, "%.9g") << ',' << format_number(j.peak_torque, "%.9g") << ','
         << csv_field(r.failure) << '\n';
    }
  }
  return os.str();
}

std::string to_markdown(const std::vector<RunMetrics>& runs) {
  std::ostringstream os;
  if (runs.empty()) return "(no runs)\n";
  const double window = runs.front().window_start;
  os << "| scenario | controller | joint | RMS e, t≥" << format_number(window, "%g")
     << " s [rad] | max |e| [rad] | max |e|, t≥" << format_number(window, "%g")
     << " s [rad] | IAE [rad·s] | RMS τ [N·m] | peak τ [N·m] | τ TV [N·m/s] | dt [ms] |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    for (size_t i = 0; i < r.joints.size(); ++i) {
      const auto& j = r.joints[i];
      os << "| " << r.scenario << " | " << r.controller << (r.failed() ? " **FAILED**" : "") << " | " << i + 1
         << " | " << format_number(j.rms_error_after) << " | " << format_number(j.max_error) << " | "
         << format_number(j.max_error_after) << " | " << format_number(j.iae) << " | " << format_number(j.rms_torque)
         << " | " << format_number(j.peak_torque) << " | " << format_number(j.torque_tv) << " | "
         << format_number(r.sample_period * 1e3, "%g") << " |\n";
    }
  }
  // A failed run's figures cover only what it ran before it failed: say so under the table.
  bool any_failed = false;
  for (const auto& r : runs) {
    if (!r.failed()) continue;
    if (!any_failed) os << "\n**Failed runs** (diverged or e-stopped; metrics up to the failure):\n";
    any_failed = true;
    os << "- " << r.scenario << " × " << r.controller << ": " << r.failure << '\n';
  }
  return os.str();
}

}  // namespace adaptarm::metrics
