#pragma once
// Figures of recorded runs with gnuplot (pngcairo): per run the paper's Fig. 4 set, per scenario
// an overlay of the controllers. Each figure set is a CSV of the data, a .gp script and the PNGs,
// side by side, so a figure can be restyled and redrawn with `gnuplot NAME.gp`.
#include <string>
#include <vector>

#include "adaptarm/report/recording_series.hpp"

namespace adaptarm::report {

/// The gnuplot executable on PATH; throws ReportError saying how to get it if there is none.
std::string find_gnuplot();

/// Runs `gnuplot script` in `dir` (script relative to it); throws ReportError with gnuplot's
/// error output if it fails.
void run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script);

/// Writes NAME_series.csv (t, q, q_d, e, τ, ‖M̂‖, ‖Ĉ‖, ‖Ĝ‖, s, robust term, V, ‖Ŵ_i‖ per step),
/// NAME_truth.csv, NAME.gp and NAME_positions.png, NAME_errors.png, NAME_torques.png,
/// NAME_sliding.png (s), NAME_robust.png, NAME_lyapunov.png (V(t), log axis when V > 0), and
/// when recorded NAME_weights.png (‖Ŵ_i‖_F) and NAME_norms.png (estimates or truth) into `dir`,
/// with the markers drawn; NAME = series.name. Returns the PNG paths.
std::vector<std::string> write_run_figures(const RunSeries& series, const std::string& dir, const std::string& gnuplot);

/// One figure per quantity with a line per run: SCENARIO_compare_errors.png,
/// SCENARIO_compare_log_errors.png (|e| on a log axis, where the best controllers differ) and
/// SCENARIO_compare_torques.png, from the NAME_series.csv files write_run_figures() wrote into
/// `dir`. Runs must share the joint count. Returns the PNG paths.
std::vector<std::string> write_scenario_overlay(const std::string& scenario, const std::vector<const RunSeries*>& runs,
                                                const std::string& dir, const std::string& gnuplot);

}  // namespace adaptarm::report
