#include "adaptarm/sim/tune.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "adaptarm/metrics/tables.hpp"

namespace adaptarm::sim {
namespace {

using metrics::csv_field;
using metrics::markdown_cell;

std::string fmt(double v) { return metrics::format_number(v); }

std::string score_text(const TuneScore& s) { return s.failed() ? "FAILED" : fmt(s.worst_rms_after); }

std::optional<double> as_number(const std::string& text) {
  std::istringstream is(text);
  double v;
  is >> v;
  if (is.fail() || !is.eof()) return std::nullopt;
  return v;
}

}  // namespace

TuneScore score_run(const RunResult& result, std::string case_name) {
  TuneScore s;
  s.case_name = std::move(case_name);
  s.failure = result.metrics.failure;
  if (s.failed()) return s;
  double worst = -1;
  for (std::size_t j = 0; j < result.metrics.joints.size(); ++j) {
    const auto& m = result.metrics.joints[j];
    s.peak_torque = std::max(s.peak_torque, m.peak_torque);
    // NaN never compares greater: a non-finite metric is a failure, not a winner.
    if (!std::isfinite(m.rms_error_after)) {
      s.failure = "non-finite RMS error on joint " + std::to_string(j + 1);
      return s;
    }
    if (m.rms_error_after > worst) {
      worst = m.rms_error_after;
      s.worst_joint = static_cast<int>(j);
    }
  }
  if (result.metrics.joints.empty() || result.metrics.samples == 0) {
    s.failure = "no samples";
    return s;
  }
  s.worst_rms_after = worst;
  return s;
}

std::vector<TunePoint> evaluate_grid(const std::vector<std::vector<config::RunConfig>>& runs,
                                  const std::vector<std::string>& case_names, int jobs, const TuneProgress& progress) {
  const std::size_t n_cases = case_names.size();
  std::vector<TunePoint> results(runs.size());
  for (std::size_t p = 0; p < runs.size(); ++p) {
    if (runs[p].size() != n_cases) {
      throw std::invalid_argument("sim::evaluate_grid: point " + std::to_string(p) + " has " + std::to_string(runs[p].size()) +
                                  " cases, expected " + std::to_string(n_cases));
    }
    results[p].index = p;
    results[p].cases.resize(n_cases);
  }
  const std::size_t total = runs.size() * n_cases;
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex m;
  std::condition_variable cv;
  // Each worker takes the next (point, case) and writes only its own slot: the results are the
  // same for any number of threads and any scheduling.
  auto worker = [&] {
    for (std::size_t task; (task = next.fetch_add(1)) < total;) {
      const std::size_t p = task / n_cases, c = task % n_cases;
      TuneScore score;
      try {
        score = score_run(run_closed_loop(runs[p][c]), case_names[c]);
      } catch (const std::exception& e) {
        score.case_name = case_names[c];
        score.failure = std::string("refused: ") + e.what();
      }
      results[p].cases[c] = std::move(score);
      {
        std::lock_guard<std::mutex> lock(m);
        ++done;
      }
      cv.notify_one();
    }
  };
  const std::size_t threads = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), 1, std::max<std::size_t>(total, 1));
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < threads; ++i) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(m);
    std::size_t reported = static_cast<std::size_t>(-1);
    while (reported != total) {
      if (done < total) cv.wait_for(lock, std::chrono::milliseconds(250));
      if (!progress) {
        reported = done;
      } else if (done != reported) {
        reported = done;
        const std::size_t now = done;
        lock.unlock();
        progress(now, total);
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  return results;
}

std::vector<std::size_t> rank_points(const std::vector<TunePoint>& results) {
  std::vector<std::size_t> order(results.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const TuneScore& x = results[a].tuning();
    const TuneScore& y = results[b].tuning();
    if (x.failed() != y.failed()) return !x.failed();
    if (x.failed()) return false;  // failed ones keep index order
    return x.worst_rms_after < y.worst_rms_after;
  });
  return order;
}

namespace {
// Why `p` does not pass (empty: it passes): a failed case, or a held-out case over the limit.
std::string pass_failure(const config::TuneGrid& grid, const TunePoint& p) {
  for (std::size_t c = 0; c < p.cases.size(); ++c) {
    const TuneScore& s = p.cases[c];
    if (s.failed()) return s.case_name + ": " + s.failure;
    if (c > 0 && !(s.worst_rms_after <= grid.robustness.held_out_limit))
      return s.case_name + ": worst RMS e " + fmt(s.worst_rms_after) + " rad > " + fmt(grid.robustness.held_out_limit);
  }
  return "";
}
}  // namespace

std::string robustness_failure(const config::TuneGrid& grid, const std::vector<TunePoint>& results, std::size_t point) {
  if (!grid.robustness.enabled) return "";
  if (std::string own = pass_failure(grid, results[point]); !own.empty()) return own;
  for (const std::string& key : grid.robustness.margin) {
    // Mixed-radix digits, the last param fastest (config::grid_point's order).
    std::size_t stride = 1, param = 0;
    for (std::size_t i = grid.params.size(); i-- > 0;) {
      if (grid.params[i].key == key) {
        param = i;
        break;
      }
      stride *= grid.params[i].values.size();
    }
    const auto& values = grid.params[param].values;
    const std::size_t digit = (results[point].index / stride) % values.size();
    const double current = as_number(values[digit]).value_or(NAN);
    std::optional<std::size_t> next;
    for (std::size_t j = 0; j < values.size(); ++j) {
      const double v = as_number(values[j]).value_or(NAN);
      if (v > current && (!next || v < *as_number(values[*next]))) next = j;
    }
    if (!next) return key + " = " + values[digit] + " is the largest value tried: no margin known";
    const std::size_t neighbour = results[point].index + (*next - digit) * stride;
    for (const TunePoint& r : results) {
      if (r.index != neighbour) continue;
      if (std::string f = pass_failure(grid, r); !f.empty()) return "next larger " + key + " = " + values[*next] + " fails (" + f + ")";
    }
  }
  return "";
}

std::vector<std::size_t> rank_points(const config::TuneGrid& grid, const std::vector<TunePoint>& results) {
  std::vector<std::size_t> order = rank_points(results);
  std::vector<bool> robust(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) robust[i] = robustness_failure(grid, results, i).empty();
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return robust[i] && !results[i].tuning().failed(); });
  return order;
}

std::vector<std::string> grid_edge_notes(const config::TuneGrid& grid, std::size_t point) {
  std::vector<std::string> notes;
  const auto settings = config::grid_point(grid, point);
  for (std::size_t i = 0; i < grid.params.size(); ++i) {
    const auto& p = grid.params[i];
    if (p.values.size() < 2) continue;
    const std::string& value = settings[i].value;
    bool lowest = value == p.values.front(), highest = value == p.values.back();
    // Numbers are ordered by value whatever order the file lists them in.
    std::vector<double> numbers;
    for (const auto& v : p.values) {
      if (const auto d = as_number(v)) numbers.push_back(*d);
    }
    if (numbers.size() == p.values.size()) {
      const double v = *as_number(value);
      lowest = v == *std::min_element(numbers.begin(), numbers.end());
      highest = v == *std::max_element(numbers.begin(), numbers.end());
    }
    if (lowest || highest) {
      notes.push_back(p.key + " = " + value + " is the " + (highest ? "largest" : "smallest") +
                      " value tried: the optimum may lie beyond it, extend the grid");
    }
  }
  return notes;
}

std::string tune_table_csv(const config::TuneGrid& grid, const std::vector<TunePoint>& results,
                   const std::vector<std::size_t>& ranking) {
  std::ostringstream os;
  os << "rank,point";
  for (const auto& p : grid.params) os << ',' << p.key;
  os << ",worst_rms_e_after_rad,worst_joint,peak_torque_Nm";
  if (!results.empty()) {
    for (std::size_t c = 1; c < results.front().cases.size(); ++c) os << ",held_out_" << results.front().cases[c].case_name << "_rad";
  }
  os << ",failure" << (grid.robustness.enabled ? ",robustness" : "") << '\n';
  for (std::size_t r = 0; r < ranking.size(); ++r) {
    const TunePoint& pr = results[ranking[r]];
    os << r + 1 << ',' << pr.index + 1;
    const auto settings = config::grid_point(grid, pr.index);
    for (std::size_t i = 0; i < grid.params.size(); ++i) os << ',' << csv_field(settings[i].value);
    const TuneScore& t = pr.tuning();
    os << ',' << (t.failed() ? "" : fmt(t.worst_rms_after)) << ',' << (t.failed() ? "" : std::to_string(t.worst_joint + 1))
       << ',' << (t.failed() ? "" : fmt(t.peak_torque));
    std::string failure = t.failure;
    for (std::size_t c = 1; c < pr.cases.size(); ++c) {
      os << ',' << (pr.cases[c].failed() ? "FAILED" : fmt(pr.cases[c].worst_rms_after));
      if (failure.empty() && pr.cases[c].failed()) failure = pr.cases[c].case_name + ": " + pr.cases[c].failure;
    }
    os << ',' << csv_field(failure);
    if (grid.robustness.enabled) {
      const std::string verdict = robustness_failure(grid, results, ranking[r]);
      os << ',' << csv_field(verdict.empty() ? "robust" : verdict);
    }
    os << '\n';
  }
  return os.str();
}

std::string tune_table_markdown(const config::TuneGrid& grid, const std::vector<TunePoint>& results,
                        const std::vector<std::size_t>& ranking) {
  std::ostringstream os;
  os << "| rank | point |";
  for (const auto& p : grid.params) os << ' ' << p.key << " |";
  os << " worst-joint RMS e, t ≥ window [rad] | joint | peak τ [N·m] |";
  const std::size_t n_cases = results.empty() ? 1 : results.front().cases.size();
  for (std::size_t c = 1; c < n_cases; ++c) os << " held out: " << results.front().cases[c].case_name << " [rad] |";
  os << " failure |" << (grid.robustness.enabled ? " robustness |" : "") << "\n|";
  for (std::size_t i = 0; i < grid.params.size() + 5 + (n_cases - 1) + 1 + (grid.robustness.enabled ? 1 : 0); ++i) os << "---|";
  os << '\n';
  for (std::size_t r = 0; r < ranking.size(); ++r) {
    const TunePoint& pr = results[ranking[r]];
    os << "| " << r + 1 << " | " << pr.index + 1 << " |";
    const auto settings = config::grid_point(grid, pr.index);
    for (std::size_t i = 0; i < grid.params.size(); ++i) os << ' ' << settings[i].value << " |";
    const TuneScore& t = pr.tuning();
    os << ' ' << score_text(t) << " | " << (t.failed() ? "" : std::to_string(t.worst_joint + 1)) << " | "
       << (t.failed() ? "" : fmt(t.peak_torque)) << " |";
    std::string failure = t.failure;
    for (std::size_t c = 1; c < pr.cases.size(); ++c) {
      os << ' ' << score_text(pr.cases[c]) << " |";
      if (failure.empty() && pr.cases[c].failed()) failure = pr.cases[c].case_name + ": " + pr.cases[c].failure;
    }
    os << ' ' << markdown_cell(failure) << " |";
    if (grid.robustness.enabled) {
      const std::string verdict = robustness_failure(grid, results, ranking[r]);
      os << ' ' << markdown_cell(verdict.empty() ? "robust" : verdict) << " |";
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace adaptarm::sim
