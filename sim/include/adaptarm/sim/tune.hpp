#pragma once
// `adaptarm tune`: a declared grid of controller gains evaluated in-process (the `adaptarm sim`
// loop, no DDS) on the user's arm and scenario, ranked by one stated objective. Pure: run
// configurations in, scores and tables out; the CLI does the files.
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/config/tune_grid.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::sim {

/// The objective of one run: the worst joint's RMS tracking error over t ≥ the scenario's
/// metrics window start (5 s in the shipped scenarios). Lower is better. A failed run (diverged,
/// broke a safety limit, or a controller that refused its gains) has no score.
struct TuneScore {
  std::string case_name;
  std::string failure;  ///< empty when the run completed
  double worst_rms_after = std::numeric_limits<double>::infinity();  ///< [rad]
  int worst_joint = -1;                                               ///< 0-based
  double peak_torque = 0;                                             ///< max |τ| over joints [N·m]
  bool failed() const { return !failure.empty(); }
};

TuneScore score_run(const RunResult& result, std::string case_name);

/// One grid point: cases[0] is the tuning case (the only one ranked on), then the held-out ones.
struct TunePoint {
  std::size_t index = 0;
  std::vector<TuneScore> cases;
  const TuneScore& tuning() const { return cases.front(); }
};

/// (done, total) runs; called on the thread that called evaluate_grid().
using TuneProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs runs[p][c] (point p, case c; every point has the same cases, named case_names) on `jobs`
/// threads. Each result depends only on its own configuration, so the output does not depend on
/// `jobs`. A run whose controller refuses its configuration counts as failed ("refused: …").
std::vector<TunePoint> evaluate_grid(const std::vector<std::vector<config::RunConfig>>& runs,
                                  const std::vector<std::string>& case_names, int jobs, const TuneProgress& progress = {});

/// Point indices best first: completed tuning runs by score (ties: lower index first), then
/// failed ones in index order. A failed point is never ahead of a completed one.
std::vector<std::size_t> rank_points(const std::vector<TunePoint>& results);

/// The grid's robustness pass (config::TuneRobustness) on `point`: empty when the point is
/// robust (or the grid has no pass), else why not ("start_far: worst RMS e 0.135 rad > 0.05",
/// "next larger rbf_smc.gain_mass = 1000: …", "… is the largest value tried: no margin known").
std::string robustness_failure(const config::TuneGrid& grid, const std::vector<TunePoint>& results, std::size_t point);

/// As rank_points, with the robust points (robustness_failure empty) ahead of the others: the
/// winner is the best robust point when there is one.
std::vector<std::size_t> rank_points(const config::TuneGrid& grid, const std::vector<TunePoint>& results);

/// "rbf_smc.gain_mass = 500 is the largest value tried: extend the grid" for every param whose
/// value at `point` is the smallest or largest of its list (numbers: by value; lists: by position).
std::vector<std::string> grid_edge_notes(const config::TuneGrid& grid, std::size_t point);

/// Everything tried, in rank order: rank, point, each param's value, the tuning score (worst
/// joint), peak τ, each held-out case's score, the failure if any, and (with a robustness pass)
/// the robustness verdict.
std::string tune_table_csv(const config::TuneGrid& grid, const std::vector<TunePoint>& results,
                   const std::vector<std::size_t>& ranking);
std::string tune_table_markdown(const config::TuneGrid& grid, const std::vector<TunePoint>& results,
                        const std::vector<std::size_t>& ranking);

}  // namespace adaptarm::sim
