// Recorder throughput: JointState-sized CDR messages (5 joints, 164 B) written to an MCAP file in
// the temp directory, per compression, directly through McapWriter and through the thread-safe
// Recording (1 and 2 publishing threads). Counters: items_per_second = messages/s,
// file_bytes_per_msg = final file size / messages.
//   bench_recorder --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/recorder/recording.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "cdr_samples.hpp"

namespace rec = adaptarm::recorder;

namespace {

constexpr uint32_t kJoints = 5;
constexpr uint64_t kPeriodNs = 1'000'000;  // 1 kHz log times

/// Distinct messages (values change with seq), so compression sees realistic variety.
const std::vector<std::vector<uint8_t>>& message_pool() {
  static const std::vector<std::vector<uint8_t>> pool = [] {
    std::vector<std::vector<uint8_t>> messages;
    for (uint64_t seq = 0; seq < 4096; ++seq) {
      messages.push_back(rec::testing::joint_state_cdr(seq * kPeriodNs, seq, kJoints));
    }
    return messages;
  }();
  return pool;
}

std::string bench_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("bench_recorder_" + name + ".mcap")).string();
}

void BM_McapWriter(benchmark::State& state, rec::Compression compression) {
  const std::string path = bench_path(rec::compression_name(compression));
  const auto& pool = message_pool();
  uint64_t messages = 0;
  uint64_t file_bytes = 0;
  {
    rec::FileSink sink(path);
    rec::McapWriterOptions options;
    options.compression = compression;
    rec::McapWriter writer(sink, options);
    const std::string idl(rec::adaptarm_idl_text());
    const uint16_t schema = writer.add_schema(rec::schema_name_of("JointState"), rec::kSchemaEncoding,
                                              std::vector<uint8_t>(idl.begin(), idl.end()));
    const uint16_t channel = writer.add_channel("adaptarm/joint_state", schema, rec::kMessageEncoding);
    for (auto _ : state) {
      const std::vector<uint8_t>& data = pool[messages % pool.size()];
      const uint64_t t = messages * kPeriodNs;
      if (!writer.write(channel, static_cast<uint32_t>(messages), t, t, data.data(), data.size())) {
        state.SkipWithError("write failed");
        break;
      }
      ++messages;
    }
    if (!writer.close()) state.SkipWithError("close failed");
    file_bytes = writer.bytes_written();
  }
  std::remove(path.c_str());
  state.SetItemsProcessed(static_cast<int64_t>(messages));
  state.counters["file_bytes_per_msg"] = messages ? static_cast<double>(file_bytes) / messages : 0.0;
  state.counters["msg_bytes"] = static_cast<double>(pool[0].size());
}
BENCHMARK_CAPTURE(BM_McapWriter, zstd, rec::Compression::Zstd)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_McapWriter, lz4, rec::Compression::Lz4)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_McapWriter, none, rec::Compression::None)->Unit(benchmark::kMicrosecond);

/// Discards bytes, so BM_ChunkFlush times compression and framing only.
class NullSink final : public rec::McapSink {
 public:
  rec::Status write(const uint8_t*, size_t) override { return rec::Status::ok(); }
  rec::Status close() override { return rec::Status::ok(); }
};

/// How long closing one full (1 MiB) chunk takes: with Recording's mutex this is the longest a
/// middleware callback can wait.
void BM_ChunkFlush(benchmark::State& state, rec::Compression compression) {
  const auto& pool = message_pool();
  NullSink sink;
  rec::McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = 1u << 30;  // only flush_chunk() closes a chunk here
  options.chunk_max_age_ns = 0;
  rec::McapWriter writer(sink, options);
  const uint16_t channel = writer.add_channel("adaptarm/joint_state", 0, rec::kMessageEncoding);
  const uint64_t per_chunk = (1024 * 1024) / (pool[0].size() + 31);
  uint64_t seq = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (uint64_t i = 0; i < per_chunk; ++i, ++seq) {
      const auto& data = pool[seq % pool.size()];
      writer.write(channel, static_cast<uint32_t>(seq), seq * kPeriodNs, 0, data.data(), data.size());
    }
    state.ResumeTiming();
    writer.flush_chunk();
  }
  state.counters["msgs_per_chunk"] = static_cast<double>(per_chunk);
}
BENCHMARK_CAPTURE(BM_ChunkFlush, zstd, rec::Compression::Zstd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ChunkFlush, lz4, rec::Compression::Lz4)->Unit(benchmark::kMillisecond);

/// The recorder process's path: on_message() from middleware threads, one topic per thread.
void BM_Recording(benchmark::State& state, rec::Compression compression) {
  static std::unique_ptr<rec::Recording> recording;
  static std::string path;
  if (state.thread_index() == 0) {
    path = bench_path(std::string("recording_") + rec::compression_name(compression));
    rec::RecordingOptions options;
    options.writer.compression = compression;
    recording = std::make_unique<rec::Recording>(path, options);
    for (int thread = 0; thread < state.threads(); ++thread) {
      recording->add_topic("adaptarm/topic_" + std::to_string(thread), "JointState",
                           std::string(rec::adaptarm_idl_text()));
    }
  }
  const auto& pool = message_pool();
  const std::string topic = "adaptarm/topic_" + std::to_string(state.thread_index());
  uint64_t seq = 0;
  for (auto _ : state) {  // the loop starts and ends with a barrier across threads
    const std::vector<uint8_t>& data = pool[seq % pool.size()];
    const uint64_t t = seq * kPeriodNs;
    recording->on_message(topic, seq, t, t, data.data(), data.size());
    ++seq;
  }
  state.SetItemsProcessed(static_cast<int64_t>(seq));
  if (state.thread_index() == 0) {
    recording->close();
    const rec::RecordingStats stats = recording->stats();
    uint64_t messages = 0;
    for (const rec::TopicStats& topic_stats : stats.topics) messages += topic_stats.count;
    if (stats.dropped != 0) state.SkipWithError(stats.first_error.c_str());
    state.counters["file_bytes_per_msg"] = messages ? static_cast<double>(stats.file_bytes) / messages : 0.0;
    recording.reset();
    std::remove(path.c_str());
  }
}
BENCHMARK_CAPTURE(BM_Recording, zstd, rec::Compression::Zstd)
    ->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Recording, lz4, rec::Compression::Lz4)
    ->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
