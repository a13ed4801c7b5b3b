// adaptarm replay FILE.mcap: republishes a recording on DDS with its original timing (ros2 bag play).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/replayer.hpp"
#include "commands.hpp"
#include "stack_options.hpp"

namespace adaptarm::cli {

void register_replay(CLI::App& app, std::function<int()>& run) {
  struct Options {
    StackOptions stack;
    std::string file;
    report::ReplayOptions replay;
    bool wait_for_readers = false;
    double reader_timeout = 10.0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("replay", "Publish a recording's messages on their topics with the recorded timing");
  cmd->add_option("file", o->file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rate", o->replay.rate, "Speed factor (2 = twice as fast)")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--loop", o->replay.loop, "Start over at the end until Ctrl-C");
  cmd->add_option("--topics", o->replay.topics, "Only these topics (suffix like joint_state, or the recorded name)");
  cmd->add_option("--start-offset", o->replay.start_offset_s, "Skip the first S seconds of the recording")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--wait-for-readers", o->wait_for_readers, "Wait until every replayed topic has a matched reader, and it acknowledged the topic's first sample");
  cmd->add_option("--reader-timeout", o->reader_timeout, "How long --wait-for-readers waits [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  // DDS vendor, domain, prefix, partition; mode and period give the QoS of a file without recorded QoS.
  o->stack.add_to(*cmd, "", StackOptions::Verb::kTool);
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      const recorder::McapReader reader = recorder::McapReader::open(o->file);
      if (reader.mode() == recorder::ReadMode::Recovered) {
        spdlog::warn("{}: index unusable ({}); replaying the {} recoverable bytes", o->file, reader.index_error(),
                     reader.recovery().valid_bytes);
      }
      auto participant = o->stack.participant();
      report::SteadyReplayClock clock;
      // With --wait-for-readers, also until the readers acknowledged each topic's first sample.
      if (o->wait_for_readers) o->replay.first_ack_timeout_s = o->reader_timeout;
      report::Replayer replayer(reader, *participant, o->stack.stack(), o->replay, clock);
      for (const std::string& why : replayer.skipped()) spdlog::warn("not replayed: {}", why);
      for (const report::ReplayTopic& t : replayer.topics()) {
        spdlog::info("{} -> {} [{}]: {} messages; offering reliable, transient-local, depth {} ({})", t.recorded_topic,
                     participant->topic_name(t.suffix), t.type_name, t.messages, t.qos.depth,
                     t.qos_recorded ? "raised from the recorded QoS" : "no recorded QoS: from the stack defaults");
        for (const std::string& field : t.absent_fields) {
          spdlog::info("{}: recorded by an older build without {}: re-encoded with it empty", t.recorded_topic, field);
        }
      }
      const auto& stop = stack::ShutdownFlag::flag();
      if (o->wait_for_readers) {
        const auto timeout = std::chrono::milliseconds(std::llround(o->reader_timeout * 1e3));
        const std::vector<std::string> unmatched = replayer.wait_for_readers(timeout, stop);
        if (stop) return 0;
        if (!unmatched.empty()) {
          std::string list;
          for (const std::string& t : unmatched) list += (list.empty() ? "" : ", ") + t;
          std::cerr << "adaptarm replay: no reader matched within " << o->reader_timeout << " s on: " << list << '\n';
          return 1;
        }
      }
      // One progress line per second of wall time, rewritten in place.
      auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(1);
      const std::uint64_t published = replayer.run(stop, [&](const report::ReplayProgress& p) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_print < std::chrono::seconds(1)) return;
        last_print = now;
        std::fprintf(stderr, "\r[replay] loop %d  %.1f / %.1f s  %llu messages", p.loop + 1, p.log_time_s, p.duration_s,
                     static_cast<unsigned long long>(p.published));
      });
      std::fprintf(stderr, "\n");
      if (!stop && !replayer.flush(std::chrono::seconds(5))) {
        spdlog::warn("not every reader acknowledged the last samples within 5 s");
      }
      spdlog::info("{} messages published{}", published, stop ? " (stopped)" : "");
      return 0;
    };
  });
}

}  // namespace adaptarm::cli
