// adaptarm campaign CAMPAIGN.yaml [-j N] -o OUT/: the held-out campaign (docs/control-law.md) —
// every controller file of the campaign on its arms, friction levels, random trajectories and
// start states and plant backends, in-process (the `adaptarm sim` loop). Writes OUT/campaign.csv
// (one row per run) and OUT/campaign.md (per controller: runs, failures, median and max; per arm ×
// friction × plant: each controller's worst). Exit 0 once every run was evaluated: the tables say
// what passed. With --case ARM/LEVEL/DRAW/PLANT (a row of campaign.csv) and --controller, runs that
// one case as `adaptarm sim` does: its metrics table, and with --series the per-step series.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <unistd.h>

#include "adaptarm/config/campaign_config.hpp"
#include "adaptarm/sim/campaign.hpp"
#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "commands.hpp"
#include "series_writer.hpp"

namespace adaptarm::cli {
namespace {

// "kinova_gen3/low/13/rk4": the draw as a number (campaign.csv's column), 13 or 013 alike.
std::string canonical_case_name(const config::CampaignConfig& campaign, const std::string& name) {
  const auto slash = name.find('/'), second = name.find('/', slash + 1), third = name.find('/', second + 1);
  if (slash == std::string::npos || second == std::string::npos || third == std::string::npos)
    throw std::runtime_error("--case '" + name + "': expected ARM/LEVEL/DRAW/PLANT, e.g. kinova_gen3/low/13/rk4");
  const std::string draw = name.substr(second + 1, third - second - 1);
  int number = 0;
  try {
    number = std::stoi(draw);
  } catch (const std::exception&) {
    throw std::runtime_error("--case '" + name + "': draw '" + draw + "' is not a number");
  }
  for (const sim::CampaignCase& c : sim::campaign_cases(campaign)) {
    const auto cs = c.name.find('/'), c2 = c.name.find('/', cs + 1), c3 = c.name.find('/', c2 + 1);
    if (c.name.substr(0, c2) == name.substr(0, second) && c.draw + 1 == number && c.name.substr(c3) == name.substr(third))
      return c.name;
  }
  throw std::runtime_error("--case '" + name + "': no such case in " + campaign.source_file + " (arms, levels, draws 1.." +
                           std::to_string(campaign.cases_per_arm) + ", plants as campaign.csv lists them)");
}

int run_one_case(const config::CampaignConfig& campaign, const std::string& case_name, const std::string& controller,
                 const std::string& output, bool with_series) {
  if (controller.empty()) throw std::runtime_error("--case needs --controller (rbf_smc, wavelet, ... or a file)");
  std::string controller_file = controller;
  for (const std::string& file : campaign.controllers)
    if (std::filesystem::path(file).stem() == controller) controller_file = file;
  if (!std::filesystem::exists(controller_file))
    throw std::runtime_error("--controller '" + controller + "': neither a controller of " + campaign.source_file +
                             " nor a file");
  const std::string name = canonical_case_name(campaign, case_name);
  for (const sim::CampaignCase& c : sim::campaign_cases(campaign)) {
    if (c.name != name) continue;
    const config::RunConfig run = sim::campaign_run(campaign, c, controller_file);
    std::filesystem::create_directories(output);
    std::unique_ptr<SeriesWriter> series;
    if (with_series) series = std::make_unique<SeriesWriter>(output + "/series.csv", run.robot.dof);
    const sim::RunResult result = sim::run_closed_loop(run, [&](const sim::StepView& v) {
      if (series) series->write(v);
    });
    const std::vector<metrics::RunMetrics> runs{result.metrics};
    std::cout << "campaign case " << name << " (draw " << c.draw + 1 << "), " << controller_file << "\n"
              << metrics::to_markdown(runs);
    std::ofstream(output + "/metrics.csv") << metrics::to_csv(runs);
    std::ofstream(output + "/metrics.md") << metrics::to_markdown(runs);
    if (result.failed()) std::cerr << "adaptarm campaign: FAILED: " << name << ": " << result.metrics.failure << '\n';
    return result.failed() ? 2 : 0;
  }
  return 1;  // unreachable: canonical_case_name found it
}

}  // namespace

void register_campaign(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string file, output, case_name, controller;
    bool series = false;
    int jobs = 1;  // add_jobs_option: every core
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "campaign",
      "Run the held-out campaign of a campaign file (config/campaign/*.yaml): every controller file on arms, "
      "friction levels, random trajectories and start states (fixed seed) and plant backends nobody tuned on, "
      "in-process (no DDS). Writes OUT/campaign.csv and OUT/campaign.md");
  cmd->add_option("campaign", o->file, "Campaign file")->required()->check(CLI::ExistingFile);
  add_jobs_option(*cmd, o->jobs);
  cmd->add_option("-o,--output", o->output, "Output directory")->required();
  cmd->add_option("--case", o->case_name,
                  "Run one case only, as campaign.csv names it: ARM/LEVEL/DRAW/PLANT (e.g. kinova_gen3/low/13/rk4)");
  cmd->add_option("--controller", o->controller,
                  "With --case: the controller (a campaign controller's stem, e.g. rbf_smc, or a controller file)");
  cmd->add_flag("--series", o->series, "With --case: also write the per-step time series (OUT/series.csv)");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      const config::CampaignConfig campaign = config::load_campaign_config(o->file);
      if (!o->case_name.empty()) return run_one_case(campaign, o->case_name, o->controller, o->output, o->series);
      if (!o->controller.empty() || o->series) throw std::runtime_error("--controller and --series need --case");
      const std::size_t cases = sim::campaign_cases(campaign).size();
      std::cerr << "[campaign] " << o->file << ": " << campaign.controllers.size() << " controllers x " << cases
                << " cases = " << campaign.controllers.size() * cases << " runs of " << campaign.duration << " s on "
                << o->jobs << " threads\n";
      const auto start = std::chrono::steady_clock::now();
      const bool tty = ::isatty(STDERR_FILENO) != 0;
      int last_decile = -1;
      const auto progress = [&](std::size_t done, std::size_t total) {
        const int decile = total ? static_cast<int>(10 * done / total) : 10;
        if (decile == last_decile && done != total) return;
        last_decile = decile;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "%s[campaign] %zu/%zu runs, %.0f s elapsed%s", tty ? "\r" : "", done, total, elapsed,
                     tty && done != total ? "" : "\n");
      };
      const sim::CampaignResult result = sim::run_campaign(campaign, o->jobs, progress);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::filesystem::path out = o->output;
      std::filesystem::create_directories(out);
      std::ofstream(out / "campaign.csv") << sim::campaign_csv(campaign, result);
      const std::string table = sim::campaign_markdown(campaign, result);
      const config::CampaignRange& error = campaign.nominal_friction_error;
      std::ofstream(out / "campaign.md")
          << "# adaptarm campaign " << o->file << "\n\n- seed " << campaign.seed << ", " << cases << " cases, " << wall
          << " s wall on " << o->jobs << " threads\n"
          << (error.low != 0 || error.high != 0
                  ? "- the controllers' nominal friction = the plant's x (1 + u), u in [" + metrics::format_number(error.low) +
                        ", " + metrics::format_number(error.high) + "] per joint and component\n"
                  : std::string())
          << "\n" << table;
      std::cout << table << "- wrote " << (out / "campaign.csv").string() << ", " << (out / "campaign.md").string() << "\n";
      return 0;
    };
  });
}

}  // namespace adaptarm::cli
