// The recording core: gap counting, metadata at close, thread safety, survival of SIGKILL.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "adaptarm/recorder/mcap_info.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/recorder/recording.hpp"
#include "adaptarm/recorder/sequence_gaps.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "cdr_samples.hpp"

namespace adaptarm::recorder {
namespace {

using testing::joint_state_cdr;

const std::string kState = "adaptarm/joint_state";
const std::string kCommand = "adaptarm/joint_command";

std::string temp_path(const std::string& name) { return ::testing::TempDir() + name; }

void record(Recording& recording, const std::string& topic, uint64_t seq, uint64_t t) {
  const std::vector<uint8_t> data = joint_state_cdr(t, seq, 2);
  ASSERT_TRUE(recording.on_message(topic, seq, t, t, data.data(), data.size()));
}

TEST(SequenceGapCounter, CountsSkippedAndLateNumbers) {
  SequenceGapCounter counter;
  for (uint64_t seq : {7, 8, 9, 11, 12, 10, 12, 16}) counter.add(seq);
  EXPECT_EQ(counter.count(), 8u);
  EXPECT_EQ(counter.missing(), 1u + 3u);  // 10 (later arrived late), 13..15
  EXPECT_EQ(counter.reordered(), 2u);     // 10, the second 12
}

TEST(SequenceGapCounter, AFirstNumberIsNeverAGap) {
  SequenceGapCounter counter;
  counter.add(1000);
  EXPECT_EQ(counter.missing(), 0u);
  EXPECT_EQ(counter.reordered(), 0u);
}

TEST(Recording, CountsGapsPerTopicAndStoresThemAtClose) {
  const std::string path = temp_path("recording_gaps.mcap");
  {
    Recording recording(path);
    recording.add_topic(kState, "JointState", std::string(adaptarm_idl_text()));
    recording.add_topic(kCommand, "JointCommand", std::string(adaptarm_idl_text()));
    // Log time = arrival time: 5 arrives after 7.
    uint64_t arrival = 0;
    for (uint64_t seq : {1, 2, 3, 6, 7, 5, 8}) record(recording, kState, seq, ++arrival * 1000);
    for (uint64_t seq = 1; seq <= 5; ++seq) record(recording, kCommand, seq, seq * 1000 + 1);
    const RecordingStats stats = recording.stats();
    ASSERT_EQ(stats.topics.size(), 2u);
    EXPECT_EQ(stats.topics[0].topic, kState);
    EXPECT_EQ(stats.topics[0].count, 7u);
    EXPECT_EQ(stats.topics[0].missing, 2u);
    EXPECT_EQ(stats.topics[0].reordered, 1u);
    EXPECT_EQ(stats.topics[0].bytes, 7 * joint_state_cdr(0, 0, 2).size());
    EXPECT_EQ(stats.topics[1].missing, 0u);
    ASSERT_TRUE(recording.close());
  }
  const McapReader reader = McapReader::open(path);
  ASSERT_EQ(reader.mode(), ReadMode::Indexed) << reader.index_error();
  EXPECT_EQ(reader.schemas().size(), 2u);  // one per type
  ASSERT_EQ(reader.metadata().size(), 1u);
  const Metadata& metadata = reader.metadata()[0];
  EXPECT_EQ(metadata.name, kRecordingMetadataName);
  EXPECT_EQ(metadata.metadata.at(kState + ".received"), "7");
  EXPECT_EQ(metadata.metadata.at(kState + ".missing"), "2");
  EXPECT_EQ(metadata.metadata.at(kState + ".reordered"), "1");
  EXPECT_EQ(metadata.metadata.at(kCommand + ".missing"), "0");
  EXPECT_EQ(metadata.metadata.at("total.missing"), "2");

  // info finds the same gaps from Message.sequence, read in log-time (arrival) order.
  const McapInfo info = summarize(reader);
  ASSERT_EQ(info.channels.size(), 2u);
  EXPECT_EQ(info.channels[0].topic, kState);
  EXPECT_EQ(info.channels[0].schema_name, "adaptarm::msg::JointState");
  EXPECT_EQ(info.channels[0].message_count, 7u);
  EXPECT_EQ(info.channels[0].missing, 2u);
  EXPECT_EQ(info.channels[0].reordered, 1u);
  EXPECT_EQ(info.message_count, 12u);
  EXPECT_EQ(info.start_time, 1000u);
  EXPECT_EQ(info.end_time, 7000u);
  EXPECT_EQ(info.chunk_count, 1u);
  EXPECT_EQ(info.chunks_by_compression.at("zstd"), 1u);
  const std::string text = format_info(info);
  EXPECT_NE(text.find("adaptarm/joint_state  [adaptarm::msg::JointState, cdr]  7 msgs"), std::string::npos) << text;
  EXPECT_NE(text.find("index:       complete"), std::string::npos) << text;
  std::remove(path.c_str());
}

TEST(Recording, AttachmentsMetadataAndChannelMetadataShowInInfo) {
  const std::string path = temp_path("recording_described.mcap");
  const std::string yaml = "type: rbf_smc\n";
  {
    Recording recording(path);
    recording.add_topic(kState, "JointState", std::string(adaptarm_idl_text()),
                        {{"dds_type", "adaptarm::msg::JointState"}, {"qos.reliability", "reliable"}});
    ASSERT_TRUE(recording.add_attachment("controller/rbf_smc.yaml", "application/yaml",
                                         std::vector<uint8_t>(yaml.begin(), yaml.end()), 5));
    ASSERT_TRUE(recording.add_metadata("adaptarm.run", {{"mode", "lockstep"}}));
    record(recording, kState, 1, 1000);
    ASSERT_TRUE(recording.close());
  }
  const McapReader reader = McapReader::open(path);
  EXPECT_EQ(reader.mode(), ReadMode::Indexed);
  const std::string info = format_info(summarize(reader));
  for (const char* expected : {"attachments:\n  controller/rbf_smc.yaml  [application/yaml]  14 B, crc ",
                               " ok\n", "metadata 'adaptarm.run':\n  mode = lockstep\n",
                               "      dds_type=adaptarm::msg::JointState qos.reliability=reliable\n",
                               "metadata 'adaptarm.recording':"}) {
    EXPECT_NE(info.find(expected), std::string::npos) << "no '" << expected << "' in\n" << info;
  }
}

TEST(Recording, RefusesToReplaceAFileUnlessAskedTo) {
  const std::string path = temp_path("recording_exists.mcap");
  { Recording first(path); }
  RecordingOptions keep;
  keep.overwrite = false;
  try {
    Recording second(path, keep);
    FAIL() << "an existing file was replaced";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exists"), std::string::npos) << e.what();
  }
  RecordingOptions replace;
  replace.overwrite = true;
  EXPECT_NO_THROW(Recording(path, replace));
}

TEST(Recording, RefusesUnknownTopicsAndDuplicateRegistrations) {
  Recording recording(std::make_unique<MemorySink>());
  recording.add_topic(kState, "JointState", "idl");
  EXPECT_THROW(recording.add_topic(kState, "JointState", "idl"), std::invalid_argument);
  EXPECT_THROW(recording.add_topic("x", "", "idl"), std::invalid_argument);
  const uint8_t byte = 0;
  const Status status = recording.on_message("adaptarm/nope", 1, 1, 1, &byte, 1);
  EXPECT_FALSE(status);
  EXPECT_NE(status.message().find("unregistered topic 'adaptarm/nope'"), std::string::npos);
  EXPECT_EQ(recording.stats().dropped, 1u);
  ASSERT_TRUE(recording.close());
  EXPECT_FALSE(recording.on_message(kState, 1, 1, 1, &byte, 1));
  EXPECT_EQ(recording.stats().dropped, 2u);
}

TEST(Recording, ConcurrentCallbacksLoseNothing) {
  const std::string path = temp_path("recording_threads.mcap");
  constexpr uint64_t kPerThread = 20000;
  {
    RecordingOptions options;
    options.writer.chunk_size = 64 * 1024;
    Recording recording(path, options);
    recording.add_topic(kState, "JointState", "idl");
    recording.add_topic(kCommand, "JointCommand", "idl");
    const auto publisher = [&](const std::string& topic) {
      for (uint64_t seq = 1; seq <= kPerThread; ++seq) {
        const std::vector<uint8_t> data = joint_state_cdr(seq, seq, 2);
        recording.on_message(topic, seq, seq * 1000, seq * 1000, data.data(), data.size());
      }
    };
    std::thread a(publisher, kState);
    std::thread b(publisher, kCommand);
    a.join();
    b.join();
    const RecordingStats stats = recording.stats();
    EXPECT_EQ(stats.dropped, 0u) << stats.first_error;
    for (const TopicStats& topic : stats.topics) {
      EXPECT_EQ(topic.count, kPerThread);
      EXPECT_EQ(topic.missing, 0u);
      EXPECT_EQ(topic.reordered, 0u);
    }
    ASSERT_TRUE(recording.close());
  }
  const McapInfo info = summarize(McapReader::open(path));
  EXPECT_EQ(info.mode, ReadMode::Indexed);
  EXPECT_EQ(info.message_count, 2 * kPerThread);
  for (const ChannelInfo& channel : info.channels) {
    EXPECT_EQ(channel.missing, 0u);
    EXPECT_EQ(channel.reordered, 0u);
  }
  std::remove(path.c_str());
}

TEST(Recording, SigkillLosesOnlyTheOpenChunk) {
  const std::string path = temp_path("recording_killed.mcap");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the "recorder": 100 messages in a closed chunk, 50 in the open one
    Recording recording(path);
    recording.add_topic(kState, "JointState", std::string(adaptarm_idl_text()));
    for (uint64_t seq = 1; seq <= 150; ++seq) {
      const std::vector<uint8_t> data = joint_state_cdr(seq, seq, 2);
      recording.on_message(kState, seq, seq * 1'000'000, seq * 1'000'000, data.data(), data.size());
      if (seq == 100) recording.close_chunk_if_older(seq * 1'000'000 + 10'000'000'000ull);
    }
    ::raise(SIGKILL);
    ::_exit(3);  // not reached
  }
  int wait_status = 0;
  ASSERT_EQ(::waitpid(child, &wait_status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGKILL);

  const McapReader reader = McapReader::open(path);
  EXPECT_EQ(reader.mode(), ReadMode::Recovered);
  EXPECT_NE(reader.index_error().find("no closing magic"), std::string::npos) << reader.index_error();
  EXPECT_EQ(reader.recovery().valid_bytes, reader.file_size());  // nothing half-written
  const McapInfo info = summarize(reader);
  EXPECT_EQ(info.message_count, 100u);
  ASSERT_EQ(info.channels.size(), 1u);
  EXPECT_EQ(info.channels[0].schema_name, "adaptarm::msg::JointState");
  EXPECT_EQ(info.channels[0].missing, 0u);
  EXPECT_NE(format_info(info).find("recovered:"), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace adaptarm::recorder
