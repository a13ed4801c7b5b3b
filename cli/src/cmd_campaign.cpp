// adaptarm campaign CAMPAIGN.yaml [-j N] -o OUT/: the held-out campaign (docs/control-law.md) —
// every controller file of the campaign on its arms, friction levels, random trajectories and
// start states and plant backends, in-process (the `adaptarm sim` loop). Writes OUT/campaign.csv
// (one row per run) and OUT/campaign.md (per controller: runs, failures, median and max; per arm ×
// friction × plant: each controller's worst). Exit 0 once every run was evaluated: the tables say
// what passed.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <unistd.h>

#include "adaptarm/config/campaign_config.hpp"
#include "adaptarm/sim/campaign.hpp"
#include "commands.hpp"

namespace adaptarm::cli {

void register_campaign(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string file, output;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "campaign",
      "Run the held-out campaign of a campaign file (config/campaign/*.yaml): every controller file on arms, "
      "friction levels, random trajectories and start states (fixed seed) and plant backends nobody tuned on, "
      "in-process (no DDS). Writes OUT/campaign.csv and OUT/campaign.md");
  cmd->add_option("campaign", o->file, "Campaign file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-j,--jobs", o->jobs, "Parallel runs (default: all cores)")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output directory")->required();
  cmd->callback([o, &run] {
    run = [o]() -> int {
      const config::CampaignConfig campaign = config::load_campaign_config(o->file);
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
      std::ofstream(out / "campaign.md") << "# adaptarm campaign " << o->file << "\n\n- seed " << campaign.seed << ", "
                                         << cases << " cases, " << wall << " s wall on " << o->jobs << " threads\n\n"
                                         << table;
      std::cout << table << "- wrote " << (out / "campaign.csv").string() << ", " << (out / "campaign.md").string() << "\n";
      return 0;
    };
  });
}

}  // namespace adaptarm::cli
