// adaptarm info FILE.mcap: what a recording holds, and for a killed recorder's file what is recoverable.
#include <iostream>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/recording_info.hpp"
#include "commands.hpp"

namespace adaptarm::cli {

void register_info(CLI::App& app, std::function<int()>& run) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("info", "Summarize an MCAP recording: topics, counts, time ranges, gaps, recoverability");
  cmd->add_option("file", *file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  cmd->callback([file, &run] {
    run = [file] {
      try {
        const recorder::McapReader reader = recorder::McapReader::open(*file);
        std::cout << *file << "\n" << report::format_recording_info(report::inspect_recording(reader));
        return 0;
      } catch (const recorder::McapError& e) {
        std::cerr << "adaptarm info: " << *file << ": not a readable MCAP file: " << e.what() << '\n';
        return 1;
      }
    };
  });
}

}  // namespace adaptarm::cli
