#include "latency_report.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace adaptarm::cli {
namespace {

struct Summary {
  double median_us = 0, p99_us = 0, max_us = 0;
  std::size_t count = 0;
};

Summary summarize(std::vector<std::int64_t> v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return static_cast<double>(v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]) / 1e3; };
  s.median_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = static_cast<double>(v.back()) / 1e3;
  return s;
}

}  // namespace

void write_plant_stats(const std::string& path, const nodes::ArmNodeStats& stats, double period) {
  const Summary lat = summarize(stats.latency_ns);
  const Summary jit = summarize(stats.period_error_ns);
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\n  \"period_s\": %g,\n  \"steps\": %llu,\n  \"commands_applied\": %llu,\n  \"deadline_misses\": %llu,\n"
                "  \"held_periods\": %llu,\n  \"safe_mode_entries\": %llu,\n  \"commands_dropped\": %llu,\n"
                "  \"states_resent\": %llu,\n  \"reader_waits\": %llu,\n  \"reader_waits_timed_out\": %llu,\n"
                "  \"periods_skipped\": %llu,\n  \"periods_before_first_command\": %llu,\n"
                "  \"latency_us\": {\"count\": %zu, \"median\": %.1f, \"p99\": %.1f, \"max\": %.1f},\n"
                "  \"period_jitter_us\": {\"count\": %zu, \"median\": %.1f, \"p99\": %.1f, \"max\": %.1f}\n}\n",
                period, static_cast<unsigned long long>(stats.steps),
                static_cast<unsigned long long>(stats.commands_applied),
                static_cast<unsigned long long>(stats.deadline_misses),
                static_cast<unsigned long long>(stats.held_periods),
                static_cast<unsigned long long>(stats.safe_mode_entries),
                static_cast<unsigned long long>(stats.commands_dropped),
                static_cast<unsigned long long>(stats.states_resent), static_cast<unsigned long long>(stats.ack_waits),
                static_cast<unsigned long long>(stats.ack_waits_timed_out),
                static_cast<unsigned long long>(stats.periods_skipped),
                static_cast<unsigned long long>(stats.periods_before_first_command), lat.count, lat.median_us, lat.p99_us,
                lat.max_us, jit.count, jit.median_us, jit.p99_us, jit.max_us);
  out << buf;
}

}  // namespace adaptarm::cli
