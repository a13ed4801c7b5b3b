#include "adaptarm/report/plots.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;

/// A gnuplot double-quoted string.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// `name` with every character outside [A-Za-z0-9._-] replaced by '_', for file names.
std::string file_safe(const std::string& name) {
  std::string out = name.empty() ? "unnamed" : name;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return out;
}

std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// Columns of NAME_series.csv (1-based, as gnuplot counts): t, q, q_d, e, τ per joint, then the norms.
int q_column(int j) { return 2 + j; }
int qd_column(int dof, int j) { return 2 + dof + j; }
int e_column(int dof, int j) { return 2 + 2 * dof + j; }
int tau_column(int dof, int j) { return 2 + 3 * dof + j; }
int norm_column(int dof, int k) { return 2 + 4 * dof + k; }  // k: 0 M̂, 1 Ĉ, 2 Ĝ
int s_column(int dof, int j) { return 5 + 4 * dof + j; }
int robust_column(int dof, int j) { return 5 + 5 * dof + j; }
int lyapunov_column(int dof) { return 5 + 6 * dof; }
int weight_column(int dof, int k) { return 6 + 6 * dof + k; }  // k: weight set

/// Weight sets recorded: the most any step has (0 for methods without adaptive weights).
std::size_t weight_set_count(const RunSeries& s) {
  std::size_t n = 0;
  for (const StepSample& step : s.steps) n = std::max(n, step.weight_norms.size());
  return n;
}

double at_or_nan(const std::vector<double>& v, std::size_t i) {
  return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
}

void write_series_csv(const RunSeries& s, const fs::path& path) {
  std::ofstream out(path);
  out << "t";
  for (const char* name : {"q", "q_desired", "e", "tau"}) {
    for (int j = 0; j < s.dof; ++j) out << ',' << name << j + 1;
  }
  out << ",m_hat_norm,c_hat_norm,g_hat_norm";
  for (const char* name : {"s", "robust"}) {
    for (int j = 0; j < s.dof; ++j) out << ',' << name << j + 1;
  }
  out << ",lyapunov";
  const std::size_t weight_sets = weight_set_count(s);
  for (std::size_t k = 0; k < weight_sets; ++k) out << ",weight_norm" << k + 1;
  out << '\n';
  for (const StepSample& step : s.steps) {
    out << number(step.t);
    for (const auto* v : {&step.q, &step.q_desired, &step.error, &step.tau}) {
      for (double x : *v) out << ',' << number(x);
    }
    out << ',' << number(step.m_hat_norm) << ',' << number(step.c_hat_norm) << ',' << number(step.g_hat_norm);
    for (const auto* v : {&step.s, &step.robust}) {
      for (int j = 0; j < s.dof; ++j) out << ',' << number(at_or_nan(*v, static_cast<std::size_t>(j)));
    }
    out << ',' << number(step.lyapunov);
    for (std::size_t k = 0; k < weight_sets; ++k) out << ',' << number(at_or_nan(step.weight_norms, k));
    out << '\n';
  }
  if (!out) throw ReportError("cannot write " + path.string());
}

void write_truth_csv(const RunSeries& s, const fs::path& path) {
  std::ofstream out(path);
  out << "t,m_norm,c_norm,g_norm\n";
  for (const TruthSample& p : s.truth) {
    out << number(p.t) << ',' << number(p.m_norm) << ',' << number(p.c_norm) << ',' << number(p.g_norm) << '\n';
  }
  if (!out) throw ReportError("cannot write " + path.string());
}

const char* marker_colour(MarkerKind kind) {
  switch (kind) {
    case MarkerKind::kParamChange: return "#1f77b4";
    case MarkerKind::kDisturbance: return "#555555";
    case MarkerKind::kEstop:
    case MarkerKind::kEstopClear: return "#d62728";
    case MarkerKind::kSafeModeEnter:
    case MarkerKind::kSafeModeExit: return "#ff7f0e";
    case MarkerKind::kDeadlineMissed:
    case MarkerKind::kInvalidState: return "#9467bd";
  }
  return "#555555";
}

/// Vertical dashed lines with rotated labels at the top of every following panel.
std::string marker_commands(const std::vector<Marker>& markers) {
  std::ostringstream gp;
  gp << "unset arrow\nunset label\n";
  for (const Marker& m : markers) {
    std::string label = m.label.size() > 48 ? m.label.substr(0, 45) + "..." : m.label;
    gp << "set arrow from " << number(m.t) << ", graph 0 to " << number(m.t) << ", graph 1 nohead dt 2 lw 1.2 lc rgb "
       << quoted(marker_colour(m.kind)) << " front\n";
    gp << "set label " << quoted(label) << " at " << number(m.t) << ", graph 0.97 rotate by 90 right offset -1,0 font \",8\" tc rgb "
       << quoted(marker_colour(m.kind)) << " front\n";
  }
  return gp.str();
}

/// Shaded spans behind the curves: violet where no command answered the state, orange where
/// the plant was in safe mode. Spans closer than 1/400 of the run merge, so a bad run of
/// thousands of short gaps stays a drawable figure.
std::string interval_commands(const std::vector<Interval>& intervals) {
  std::ostringstream gp;
  gp << "unset object\n";
  if (intervals.empty()) return gp.str();
  const double merge_gap = (intervals.back().to - intervals.front().from) / 400.0;
  std::vector<Interval> drawn;
  for (const Interval& i : intervals) {
    auto same = std::find_if(drawn.rbegin(), drawn.rend(), [&](const Interval& d) { return d.kind == i.kind; });
    if (same != drawn.rend() && i.from - same->to <= merge_gap) {
      same->to = std::max(same->to, i.to);
    } else {
      drawn.push_back(i);
    }
  }
  int id = 1;
  for (const Interval& i : drawn) {
    gp << "set object " << id++ << " rect from " << number(i.from) << ", graph 0 to " << number(i.to)
       << ", graph 1 behind fc rgb " << quoted(i.kind == IntervalKind::kSafeMode ? "#ffbb78" : "#c5b0d5")
       << " fs solid 0.5 noborder\n";
  }
  return gp.str();
}

/// What the shading means, for the figure title ("" without shading).
std::string interval_legend(const std::vector<Interval>& intervals) {
  bool unanswered = false, safe = false;
  for (const Interval& i : intervals) (i.kind == IntervalKind::kSafeMode ? safe : unanswered) = true;
  if (!unanswered && !safe) return "";
  return std::string(" [shaded:") + (unanswered ? " violet = state not answered" : "") + (unanswered && safe ? "," : "") +
         (safe ? " orange = safe mode" : "") + "]";
}

// 1000 px wide, 280 px per panel row: 12 % fewer bytes than 1200 × 330 (a paper run's 8 figures
// 368 kB instead of 421 kB; the demo's 288 figures 27 MB instead of 30.5), text as legible; the
// figures are most of the demo's results folder (SPEC §12: ≤ 50 MB).
std::string preamble() {
  return "set terminal pngcairo noenhanced size 1000,%H font \"Sans,10\"\n"
         "set datafile separator \",\"\n"
         "set grid lc rgb \"#dddddd\"\n"
         "set key top right box opaque\n"
         "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n"  // a curve on the range edge stays visible
         "set xlabel \"t [s]\"\n";
}

/// Rows and columns of a figure with one panel per joint.
std::pair<int, int> joint_layout(int dof) { return dof <= 2 ? std::pair{dof, 1} : std::pair{(dof + 1) / 2, 2}; }

std::string terminal(int rows) {
  std::string p = preamble();
  p.replace(p.find("%H"), 2, std::to_string(std::max(rows, 1) * 280 + 60));
  return p;
}

std::string run_title(const RunSeries& s) { return s.controller + " / " + s.scenario + " (" + s.name + ")"; }

bool any_finite(const std::vector<StepSample>& steps, double StepSample::*field) {
  for (const StepSample& s : steps) {
    if (std::isfinite(s.*field)) return true;
  }
  return false;
}

}  // namespace

std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw ReportError("gnuplot not found on PATH: the figures need it (Debian: apt-get install gnuplot-nox, "
                    "which has the pngcairo terminal); --no-plots writes the metrics only");
}

void run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script) {
  const fs::path log = fs::path(dir) / (fs::path(script).stem().string() + ".gnuplot.log");
  const pid_t pid = ::fork();
  if (pid < 0) throw ReportError("cannot start gnuplot: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execl(gnuplot.c_str(), gnuplot.c_str(), script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    fs::remove(log);
    return;
  }
  std::ifstream in(log);
  std::stringstream output;
  output << in.rdbuf();
  throw ReportError("gnuplot failed on " + (fs::path(dir) / script).string() + " (exit " +
                    (WIFEXITED(status) ? std::to_string(WEXITSTATUS(status)) : std::string("by signal")) +
                    "): " + output.str());
}

std::vector<std::string> write_run_figures(const RunSeries& s, const std::string& dir, const std::string& gnuplot) {
  fs::create_directories(dir);
  const std::string series_csv = s.name + "_series.csv";
  const std::string truth_csv = s.name + "_truth.csv";
  write_series_csv(s, fs::path(dir) / series_csv);
  if (!s.truth.empty()) write_truth_csv(s, fs::path(dir) / truth_csv);

  const auto [rows, cols] = joint_layout(s.dof);
  std::vector<std::string> pngs;
  std::ostringstream gp;
  gp << "# " << run_title(s) << ": the paper's Fig. 4 set. Data: " << series_csv << "\n";
  auto joint_figure = [&](const std::string& what, const std::string& figure_title, auto&& panel) {
    const std::string png = s.name + "_" + what + ".png";
    pngs.push_back((fs::path(dir) / png).string());
    gp << terminal(rows) << "set output " << quoted(png) << "\n"
       << "set multiplot layout " << rows << "," << cols << " title "
       << quoted(figure_title + ": " + run_title(s) + interval_legend(s.intervals)) << "\n"
       << marker_commands(s.markers) << interval_commands(s.intervals);
    for (int j = 0; j < s.dof; ++j) panel(j);
    gp << "unset multiplot\n\n";
  };
  joint_figure("positions", "Joint positions vs desired", [&](int j) {
    gp << "set title " << quoted("joint " + std::to_string(j + 1)) << "\nset ylabel \"q [rad]\"\n"
       << "plot " << quoted(series_csv) << " using 1:" << qd_column(s.dof, j) << " with lines lw 2 lc rgb \"#888888\" title \"q_d desired\", \\\n"
       << "     \"\" using 1:" << q_column(j) << " with lines lw 1.5 lc rgb \"#1f77b4\" title \"q measured\"\n";
  });
  // One line per joint panel: column(dof, j) of the series, drawn in `style`.
  auto joint_line_figure = [&](const std::string& what, const std::string& figure_title, const std::string& ylabel,
                               int (*column)(int, int), const std::string& style, const std::string& legend) {
    joint_figure(what, figure_title, [&](int j) {
      gp << "set title " << quoted("joint " + std::to_string(j + 1)) << "\nset ylabel " << quoted(ylabel) << "\n"
         << "plot " << quoted(series_csv) << " using 1:" << column(s.dof, j) << " with lines " << style
         << " title " << quoted(legend) << "\n";
    });
  };
  joint_line_figure("errors", "Tracking errors e = q_d - q", "e [rad]", e_column, "lw 1.5 lc rgb \"#d62728\"", "e");
  joint_line_figure("torques", "Control torques", "tau [N m]", tau_column, "lw 1 lc rgb \"#2ca02c\"", "tau commanded");
  // What readers of an adaptive-control paper look for: the sliding variable, the robust term,
  // the weight norms and the Lyapunov function.
  joint_line_figure("sliding", "Sliding variable s = de/dt + lambda e", "s [rad/s]", s_column,
                    "lw 1.2 lc rgb \"#9467bd\"", "s");
  joint_line_figure("robust", "Robust term Ks sw(s)", "robust [N m]", robust_column, "lw 1 lc rgb \"#8c564b\"",
                    "robust term");
  const std::size_t weight_sets = weight_set_count(s);
  if (weight_sets > 0) {
    const std::string png = s.name + "_weights.png";
    pngs.push_back((fs::path(dir) / png).string());
    gp << terminal(1) << "set output " << quoted(png) << "\n" << marker_commands(s.markers)
       << "set title " << quoted("Adaptive weight norms ||W^_i||_F: " + run_title(s)) << "\nset ylabel \"||W^_i||_F\"\nplot ";
    for (std::size_t k = 0; k < weight_sets; ++k) {
      gp << (k ? ", \\\n     " : "") << quoted(series_csv) << " using 1:" << weight_column(s.dof, static_cast<int>(k))
         << " with lines lw 1.2 title " << quoted("||W^_" + std::to_string(k + 1) + "||");
    }
    gp << "\n\n";
  }
  {
    // V > 0 spans decades as the run converges: a log axis when every recorded V is positive.
    bool positive = !s.steps.empty();
    for (const StepSample& step : s.steps) positive = positive && step.lyapunov > 0;
    const std::string png = s.name + "_lyapunov.png";
    pngs.push_back((fs::path(dir) / png).string());
    gp << terminal(1) << "set output " << quoted(png) << "\n" << marker_commands(s.markers)
       << (positive ? "set logscale y\nset format y \"%g\"\n" : "") << "set title " << quoted("Lyapunov function V(t) (paper eq 20): " + run_title(s))
       << "\nset ylabel \"V\"\nplot " << quoted(series_csv) << " using 1:" << lyapunov_column(s.dof)
       << " with lines lw 1.5 lc rgb \"#d62728\" title \"V\"\n"
       << (positive ? "unset logscale y\nset format y\n" : "") << "\n";
  }

  // ‖M̂‖/‖Ĉ‖/‖Ĝ‖ beside the plant's true norms; a curve only if it has data (PD has no estimates).
  const bool has_estimate[3] = {any_finite(s.steps, &StepSample::m_hat_norm), any_finite(s.steps, &StepSample::c_hat_norm),
                                any_finite(s.steps, &StepSample::g_hat_norm)};
  const bool has_truth = !s.truth.empty();
  if (has_truth || has_estimate[0] || has_estimate[1] || has_estimate[2]) {
    const std::string png = s.name + "_norms.png";
    pngs.push_back((fs::path(dir) / png).string());
    const char* names[3] = {"M", "C", "G"};
    const char* units[3] = {"[kg m^2]", "[kg m^2/s]", "[N m]"};
    gp << terminal(3) << "set output " << quoted(png) << "\n"
       << "set multiplot layout 3,1 title " << quoted("Estimated vs true norms: " + run_title(s) + interval_legend(s.intervals)) << "\n"
       << marker_commands(s.markers) << interval_commands(s.intervals);
    for (int k = 0; k < 3; ++k) {
      const std::string n = names[k];
      gp << "set title "
         << quoted(has_estimate[k] ? "||" + n + "^|| estimate vs ||" + n + "|| of the plant"
                                   : "||" + n + "|| of the plant (" + s.controller + " has no ||" + n + "^|| estimate)")
         << "\n"
         << "set ylabel " << quoted("||" + n + "|| " + units[k]) << "\n";
      std::vector<std::string> curves;
      if (has_truth) {
        curves.push_back(quoted(truth_csv) + " using 1:" + std::to_string(2 + k) + " with lines lw 2 lc rgb \"#888888\" title " +
                         quoted("||" + n + "|| true"));
      }
      if (has_estimate[k]) {
        curves.push_back(quoted(series_csv) + " using 1:" + std::to_string(norm_column(s.dof, k)) +
                         " with lines lw 1.5 lc rgb \"#1f77b4\" title " + quoted("||" + n + "^|| estimated"));
      }
      if (curves.empty()) {
        gp << "set label 1000 \"not recorded / no estimate\" at graph 0.5, graph 0.5 center\n"
           << "plot [0:1] [0:1] NaN notitle\nunset label 1000\n";
        continue;
      }
      gp << "plot ";
      for (std::size_t c = 0; c < curves.size(); ++c) gp << (c ? ", \\\n     " : "") << curves[c];
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  const std::string script = s.name + ".gp";
  std::ofstream(fs::path(dir) / script) << gp.str();
  run_gnuplot(gnuplot, dir, script);
  return pngs;
}

std::vector<std::string> write_scenario_overlay(const std::string& scenario, const std::vector<const RunSeries*>& runs,
                                                const std::string& dir, const std::string& gnuplot) {
  if (runs.empty()) return {};
  const int dof = runs.front()->dof;
  for (const RunSeries* r : runs) {
    if (r->dof != dof) {
      throw ReportError("scenario '" + scenario + "': runs have different joint counts (" + runs.front()->name + ": " +
                        std::to_string(dof) + ", " + r->name + ": " + std::to_string(r->dof) + ")");
    }
  }
  // A controller that ran twice in the scenario is told apart by its file name.
  auto label = [&](const RunSeries* r) {
    int same = 0;
    for (const RunSeries* o : runs) same += o->controller == r->controller;
    return same > 1 ? r->controller + " (" + r->name + ")" : r->controller;
  };
  const auto [rows, cols] = joint_layout(dof);
  const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  std::vector<std::string> pngs;
  std::ostringstream gp;
  gp << "# Scenario " << scenario << ": every recorded controller in one figure per quantity.\n";
  // `y(j)`: the gnuplot `using` expression of the y value of joint j.
  auto overlay = [&](const std::string& what, const std::string& title, const std::string& ylabel, auto&& y,
                     bool log_y = false) {
    const std::string png = file_safe(scenario) + "_compare_" + what + ".png";
    pngs.push_back((fs::path(dir) / png).string());
    gp << terminal(rows) << "set output " << quoted(png) << "\n" << (log_y ? "set logscale y\nset format y \"%g\"\n" : "")
       << "set multiplot layout " << rows << "," << cols << " title " << quoted(title + ": scenario " + scenario) << "\n";
    for (int j = 0; j < dof; ++j) {
      gp << "set title " << quoted("joint " + std::to_string(j + 1)) << "\nset ylabel " << quoted(ylabel) << "\nplot ";
      for (std::size_t r = 0; r < runs.size(); ++r) {
        gp << (r ? ", \\\n     " : "") << quoted(runs[r]->name + "_series.csv") << " using 1:" << y(j)
           << " with lines lw 1.2 lc rgb " << quoted(palette[r % std::size(palette)]) << " title " << quoted(label(runs[r]));
      }
      gp << "\n";
    }
    gp << "unset multiplot\n" << (log_y ? "unset logscale y\nset format y\n" : "") << "\n";
  };
  const auto column = [](int c) { return std::to_string(c); };
  overlay("errors", "Tracking errors e = q_d - q", "e [rad]", [&](int j) { return column(e_column(dof, j)); });
  // On a linear axis the best controllers' sub-mrad errors are one flat line at 0; on a log axis
  // of |e| they are decades apart.
  overlay("log_errors", "Tracking error |e| on a log scale", "|e| [rad]",
          [&](int j) { return "(abs($" + column(e_column(dof, j)) + "))"; }, /*log_y=*/true);
  overlay("torques", "Control torques", "tau [N m]", [&](int j) { return column(tau_column(dof, j)); });
  const std::string script = file_safe(scenario) + "_compare.gp";
  std::ofstream(fs::path(dir) / script) << gp.str();
  run_gnuplot(gnuplot, dir, script);
  return pngs;
}

}  // namespace adaptarm::report
