// Writer -> reader round trips: records, chunking, indexes, ordering, filters.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "adaptarm/recorder/build_info.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "cdr_samples.hpp"
#include "compression_param.hpp"
#include "compression.hpp"
#include "crc32.hpp"

namespace adaptarm::recorder {
namespace {

using testing::joint_state_cdr;
using testing::joint_state_seq;

std::vector<uint8_t> idl_bytes() {
  const std::string_view idl = adaptarm_idl_text();
  return std::vector<uint8_t>(idl.begin(), idl.end());
}

/// What a sample recording wrote, message by message.
struct Sent {
  uint16_t channel;
  uint64_t seq;
  uint64_t log_time;
};

/// Two topics at 1 kHz (log times 1 ms apart, interleaved) and a sparse third.
std::vector<Sent> write_sample(McapWriter& writer, uint64_t count) {
  const std::vector<uint8_t> schema = idl_bytes();
  const uint16_t state = writer.add_schema(schema_name_of("JointState"), kSchemaEncoding, schema);
  const uint16_t command = writer.add_schema(schema_name_of("JointCommand"), kSchemaEncoding, schema);
  const uint16_t channels[] = {writer.add_channel("adaptarm/joint_state", state, kMessageEncoding),
                               writer.add_channel("adaptarm/joint_command", command, kMessageEncoding),
                               writer.add_channel("adaptarm/event", 0, "cdr", {{"qos", "reliable"}})};
  std::vector<Sent> sent;
  for (uint64_t seq = 1; seq <= count; ++seq) {
    for (int topic = 0; topic < 3; ++topic) {
      if (topic == 2 && seq % 25 != 0) continue;
      const uint64_t t = seq * 1'000'000 + static_cast<uint64_t>(topic);
      const std::vector<uint8_t> data = joint_state_cdr(t, seq, 2);
      EXPECT_TRUE(writer.write(channels[topic], static_cast<uint32_t>(seq), t, t - 7, data.data(), data.size()));
      sent.push_back({channels[topic], seq, t});
    }
  }
  return sent;
}

/// A closed in-memory recording of write_sample(count) and what it wrote.
struct SampleFile {
  std::vector<uint8_t> bytes;
  std::vector<Sent> sent;
};
SampleFile sample_file(Compression compression, uint64_t chunk_size, uint64_t count) {
  MemorySink sink;
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = chunk_size;
  McapWriter writer(sink, options);
  SampleFile file;
  file.sent = write_sample(writer, count);
  EXPECT_TRUE(writer.close());
  file.bytes = sink.bytes();
  return file;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(file), {});
}

void expect_sample_read_back(const McapReader& reader, const std::vector<Sent>& sent) {
  ASSERT_EQ(reader.schemas().size(), 2u);
  EXPECT_EQ(reader.schemas().at(1).name, "adaptarm::msg::JointState");
  EXPECT_EQ(reader.schemas().at(1).encoding, "omgidl");
  EXPECT_EQ(reader.schemas().at(1).data, idl_bytes());
  ASSERT_EQ(reader.channels().size(), 3u);
  EXPECT_EQ(reader.channels().at(2).topic, "adaptarm/joint_command");
  EXPECT_EQ(reader.channels().at(2).schema_id, 2);
  EXPECT_EQ(reader.channels().at(3).schema_id, 0);
  EXPECT_EQ(reader.channels().at(3).metadata.at("qos"), "reliable");

  size_t i = 0;
  reader.read_messages({}, [&](const MessageView& m) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(m.channel.id, sent[i].channel) << "message " << i;
    EXPECT_EQ(m.log_time, sent[i].log_time) << "message " << i;
    EXPECT_EQ(m.publish_time, sent[i].log_time - 7);
    EXPECT_EQ(m.sequence, sent[i].seq);
    ASSERT_EQ(m.size, joint_state_cdr(0, 0, 2).size());
    EXPECT_EQ(std::memcmp(m.data, joint_state_cdr(sent[i].log_time, sent[i].seq, 2).data(), m.size), 0);
    EXPECT_EQ(m.schema == nullptr, m.channel.schema_id == 0);
    ++i;
  });
  EXPECT_EQ(i, sent.size());
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, InMemoryEveryRecordReadsBack) {
  MemorySink sink;
  McapWriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 4096;
  McapWriter writer(sink, options);
  const std::vector<Sent> sent = write_sample(writer, 300);
  ASSERT_TRUE(writer.add_metadata("run", {{"scenario", "paper_nominal"}}));
  ASSERT_TRUE(writer.close());

  const McapReader reader = McapReader::read_indexed(sink.bytes());
  EXPECT_EQ(reader.mode(), ReadMode::Indexed);
  EXPECT_EQ(reader.header().library, mcap_library_string());
  EXPECT_EQ(reader.header().library.rfind("adaptarm " + adaptarm_version(), 0), 0u) << reader.header().library;
  expect_sample_read_back(reader, sent);
  ASSERT_TRUE(reader.statistics().has_value());
  const Statistics& stats = *reader.statistics();
  EXPECT_EQ(stats.message_count, sent.size());
  EXPECT_EQ(stats.channel_message_counts.at(1), 300u);
  EXPECT_EQ(stats.channel_message_counts.at(3), 12u);
  EXPECT_EQ(stats.schema_count, 2);
  EXPECT_EQ(stats.channel_count, 3u);
  EXPECT_EQ(stats.metadata_count, 1u);
  EXPECT_EQ(stats.message_start_time, sent.front().log_time);
  EXPECT_EQ(stats.message_end_time, sent.back().log_time);
  EXPECT_GT(reader.chunk_indexes().size(), 3u);
  EXPECT_EQ(stats.chunk_count, reader.chunk_indexes().size());
  for (const ChunkIndex& chunk : reader.chunk_indexes()) {
    EXPECT_EQ(chunk.compression, compression_name(GetParam()));
  }
  ASSERT_EQ(reader.metadata().size(), 1u);
  EXPECT_EQ(reader.metadata()[0].metadata.at("scenario"), "paper_nominal");

  // The linear walk of a whole file finds the same.
  const McapReader walked = McapReader::read_recovering(sink.bytes());
  EXPECT_TRUE(walked.recovery().complete) << walked.recovery().stop_reason;
  EXPECT_EQ(walked.recovery().valid_bytes, sink.bytes().size());
  expect_sample_read_back(walked, sent);
  EXPECT_EQ(walked.chunk_indexes().size(), reader.chunk_indexes().size());
  ASSERT_EQ(walked.metadata().size(), 1u);
}

TEST_P(RoundTrip, OnDiskThroughFileSink) {
  const std::string path = ::testing::TempDir() + "roundtrip_" + compression_name(GetParam()) + ".mcap";
  std::vector<Sent> sent;
  {
    FileSink sink(path);
    McapWriterOptions options;
    options.compression = GetParam();
    options.chunk_size = 8192;
    McapWriter writer(sink, options);
    sent = write_sample(writer, 500);
    ASSERT_TRUE(writer.close());
    EXPECT_EQ(writer.bytes_written(), file_bytes(path).size());
  }
  const McapReader reader = McapReader::open(path);
  EXPECT_EQ(reader.mode(), ReadMode::Indexed) << reader.index_error();
  expect_sample_read_back(reader, sent);
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, testing::kAllCompressions, testing::compression_test_name);

TEST(McapWriter, AttachmentsReadBackIndexedAndRecoveredWithTheirCrc) {
  MemorySink sink;
  McapWriterOptions options;
  options.chunk_size = 4096;
  McapWriter writer(sink, options);
  const std::string yaml = "type: rbf_smc\nframe: { lambda: 5.0 }\n";
  const std::vector<uint8_t> controller(yaml.begin(), yaml.end());
  const std::vector<uint8_t> urdf(300, 'u');
  ASSERT_TRUE(writer.add_attachment("controller/rbf_smc.yaml", "application/yaml", controller, 11, 12));
  const std::vector<Sent> sent = write_sample(writer, 100);  // chunks between the attachments
  ASSERT_TRUE(writer.add_attachment("robot/arm.urdf", "application/xml", urdf, 21, 22));
  ASSERT_TRUE(writer.close());

  const McapReader indexed = McapReader::read_indexed(sink.bytes());
  ASSERT_EQ(indexed.attachments().size(), 2u);
  const Attachment* a = indexed.attachment("controller/rbf_smc.yaml");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->media_type, "application/yaml");
  EXPECT_EQ(a->data, controller);
  EXPECT_EQ(a->log_time, 11u);
  EXPECT_EQ(a->create_time, 12u);
  EXPECT_NE(a->crc, 0u);
  EXPECT_EQ(indexed.attachment("robot/arm.urdf")->data, urdf);
  EXPECT_EQ(indexed.attachment("nothing"), nullptr);
  EXPECT_EQ(indexed.statistics()->attachment_count, 2u);
  expect_sample_read_back(indexed, sent);

  // A file cut before the summary still yields every complete attachment.
  std::vector<uint8_t> cut = sink.bytes();
  cut.resize(cut.size() - 40);
  const McapReader recovered = McapReader::read(cut);
  EXPECT_EQ(recovered.mode(), ReadMode::Recovered);
  ASSERT_EQ(recovered.attachments().size(), 2u);
  EXPECT_EQ(recovered.attachments()[1].data, urdf);

  // A flipped byte in the attachment's data is a CRC error naming it.
  std::vector<uint8_t> flipped = sink.bytes();
  const auto at = std::search(flipped.begin(), flipped.end(), controller.begin(), controller.end());
  ASSERT_NE(at, flipped.end());
  *at ^= 0x20;
  const McapReader damaged = McapReader::read_recovering(flipped);
  EXPECT_TRUE(damaged.attachments().empty());
  EXPECT_NE(damaged.recovery().stop_reason.find("Attachment 'controller/rbf_smc.yaml'"), std::string::npos)
      << damaged.recovery().stop_reason;
  EXPECT_NE(damaged.recovery().stop_reason.find("CRC mismatch"), std::string::npos) << damaged.recovery().stop_reason;
}

TEST(McapWriter, ChunksCloseAtChunkSizeAndCoverTheirMessages) {
  constexpr uint64_t kChunkSize = 2000;
  const SampleFile file = sample_file(Compression::Zstd, kChunkSize, 200);
  const McapReader reader = McapReader::read_indexed(file.bytes);
  const auto& chunks = reader.chunk_indexes();
  ASSERT_GT(chunks.size(), 5u);
  for (size_t c = 0; c < chunks.size(); ++c) {
    if (c + 1 < chunks.size()) {
      EXPECT_GE(chunks[c].uncompressed_size, kChunkSize) << "chunk " << c;
    }
    // Only the message that crosses the limit is added past it (chunks 0 and 1 also carry
    // the first appearance of a 4 kB schema each).
    if (c > 1) {
      EXPECT_LT(chunks[c].uncompressed_size, kChunkSize + 200) << "chunk " << c;
    }
    if (c > 0) {
      EXPECT_GT(chunks[c].message_start_time, chunks[c - 1].message_end_time);
    }
    EXPECT_EQ(chunks[c].chunk_start_offset + chunks[c].chunk_length,
              chunks[c].message_index_offsets.begin()->second);
    uint64_t in_chunk = 0;
    MessageFilter window;
    window.start_time = chunks[c].message_start_time;
    window.end_time = chunks[c].message_end_time;
    reader.read_messages(window, [&](const MessageView&) { ++in_chunk; });
    EXPECT_GT(in_chunk, 0u);
  }
}

TEST(McapWriter, MessageIndexesPointAtTheirMessages) {
  const SampleFile sample = sample_file(Compression::Lz4, 3000, 150);
  const McapReader reader = McapReader::read_indexed(sample.bytes);
  const std::vector<uint8_t>& file = sample.bytes;
  size_t entries = 0;
  for (const ChunkIndex& chunk : reader.chunk_indexes()) {
    // Chunk content: the records after the fixed fields and the compression string.
    const uint64_t records_at = chunk.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + chunk.compression.size() + 8;
    std::vector<uint8_t> records;
    detail::decompress(chunk.compression, file.data() + records_at, chunk.compressed_size,
                       chunk.uncompressed_size, records);
    const std::vector<MessageIndex> indexes = reader.read_message_indexes(chunk);
    ASSERT_EQ(indexes.size(), chunk.message_index_offsets.size());
    uint64_t length = 0;
    for (const MessageIndex& index : indexes) {
      length += 9 + 2 + 4 + index.records.size() * 16;
      for (const MessageIndexEntry& entry : index.records) {
        ASSERT_LT(entry.offset + 9 + 22, records.size());
        EXPECT_EQ(records[entry.offset], static_cast<uint8_t>(Opcode::Message));
        uint16_t channel = 0;
        uint64_t log_time = 0;
        std::memcpy(&channel, &records[entry.offset + 9], 2);
        std::memcpy(&log_time, &records[entry.offset + 9 + 6], 8);
        EXPECT_EQ(channel, index.channel_id);
        EXPECT_EQ(log_time, entry.log_time);
        ++entries;
      }
    }
    EXPECT_EQ(length, chunk.message_index_length);
  }
  EXPECT_EQ(entries, sample.sent.size());
}

TEST(McapWriter, FirstChunkOfAChannelRepeatsItsSchemaAndChannel) {
  MemorySink sink;
  McapWriterOptions options;
  options.compression = Compression::None;
  options.chunk_size = 1 << 20;
  McapWriter writer(sink, options);
  const uint16_t schema = writer.add_schema("adaptarm::msg::Event", "omgidl", idl_bytes());
  const uint16_t channel = writer.add_channel("adaptarm/event", schema, "cdr");
  const std::vector<uint8_t> data = joint_state_cdr(5, 1, 2);
  ASSERT_TRUE(writer.write(channel, 1, 5, 5, data.data(), data.size()));
  ASSERT_TRUE(writer.flush_chunk());
  ASSERT_TRUE(writer.write(channel, 2, 6, 6, data.data(), data.size()));
  ASSERT_TRUE(writer.close());
  const McapReader reader = McapReader::read_indexed(sink.bytes());
  ASSERT_EQ(reader.chunk_indexes().size(), 2u);
  const std::vector<uint8_t>& file = sink.bytes();
  const auto first_record = [&](const ChunkIndex& chunk) {
    return file[chunk.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8];  // uncompressed records
  };
  EXPECT_EQ(first_record(reader.chunk_indexes()[0]), static_cast<uint8_t>(Opcode::Schema));
  EXPECT_EQ(first_record(reader.chunk_indexes()[1]), static_cast<uint8_t>(Opcode::Message));
  // The first chunk alone describes the channel.
  const uint64_t chunk_end = reader.chunk_indexes()[0].chunk_start_offset + reader.chunk_indexes()[0].chunk_length;
  std::vector<uint8_t> header_and_chunk(file.begin(), file.begin() + 8);
  const uint64_t header_end = 8 + 9 + 4 + 0 + 4 + mcap_library_string().size();
  header_and_chunk.insert(header_and_chunk.end(), file.begin() + 8, file.begin() + header_end);
  header_and_chunk.insert(header_and_chunk.end(), file.begin() + reader.chunk_indexes()[0].chunk_start_offset,
                          file.begin() + chunk_end);
  const McapReader chunk_only = McapReader::read_recovering(header_and_chunk);
  EXPECT_EQ(chunk_only.channels().at(channel).topic, "adaptarm/event");
  EXPECT_EQ(chunk_only.schemas().at(schema).name, "adaptarm::msg::Event");
  size_t messages = 0;
  chunk_only.read_messages({}, [&](const MessageView&) { ++messages; });
  EXPECT_EQ(messages, 1u);
}

TEST(McapWriter, ChunkClosesAtMaxAgeOfLogTime) {
  MemorySink sink;
  McapWriterOptions options;
  options.chunk_max_age_ns = 100'000'000;  // 100 ms
  McapWriter writer(sink, options);
  const uint16_t channel = writer.add_channel("slow", 0, "cdr");
  const std::vector<uint8_t> data = joint_state_cdr(0, 0, 2);
  for (uint64_t i = 0; i < 50; ++i) {  // one message per 10 ms: a chunk per 11 messages
    ASSERT_TRUE(writer.write(channel, static_cast<uint32_t>(i), i * 10'000'000, 0, data.data(), data.size()));
  }
  EXPECT_EQ(writer.chunk_count(), 4u);
  const uint64_t bytes_before = writer.bytes_written();
  ASSERT_TRUE(writer.close_chunk_if_older(440'000'000 + 50'000'000));  // the open chunk is 50 ms old
  EXPECT_EQ(writer.chunk_count(), 4u);
  ASSERT_TRUE(writer.close_chunk_if_older(440'000'000 + 100'000'000));
  EXPECT_EQ(writer.chunk_count(), 5u);
  EXPECT_GT(writer.bytes_written(), bytes_before);
  ASSERT_TRUE(writer.close());
}

TEST(McapReader, MessagesComeInLogTimeOrderAcrossOverlappingChunks) {
  MemorySink sink;
  McapWriterOptions options;
  options.chunk_size = 500;
  McapWriter writer(sink, options);
  const uint16_t a = writer.add_channel("a", 0, "cdr");
  const uint16_t b = writer.add_channel("b", 0, "cdr");
  const std::vector<uint8_t> data = joint_state_cdr(0, 0, 1);
  // Topic b arrives late by 25 steps: chunks overlap in log time.
  for (uint64_t i = 0; i < 200; ++i) {
    ASSERT_TRUE(writer.write(a, static_cast<uint32_t>(i), 1000 + i * 10, 0, data.data(), data.size()));
    if (i >= 25) {
      ASSERT_TRUE(writer.write(b, static_cast<uint32_t>(i - 25), 1000 + (i - 25) * 10 + 5, 0, data.data(), data.size()));
    }
  }
  ASSERT_TRUE(writer.close());
  const McapReader reader = McapReader::read_indexed(sink.bytes());
  ASSERT_GT(reader.chunk_indexes().size(), 10u);
  std::vector<uint64_t> times;
  reader.read_messages({}, [&](const MessageView& m) { times.push_back(m.log_time); });
  EXPECT_EQ(times.size(), 375u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));

  MessageFilter only_b;
  only_b.topics = {"b"};
  only_b.start_time = 1005;
  only_b.end_time = 1095;  // inclusive: b's samples 0..9
  std::vector<uint32_t> sequences;
  reader.read_messages(only_b, [&](const MessageView& m) {
    EXPECT_EQ(m.channel.topic, "b");
    sequences.push_back(m.sequence);
  });
  EXPECT_EQ(sequences, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(McapWriter, EmptyRecordingIsAValidIndexedFile) {
  MemorySink sink;
  {
    McapWriter writer(sink, McapWriterOptions{});
    writer.add_channel("unused", 0, "cdr");
    ASSERT_TRUE(writer.close());
  }
  const McapReader reader = McapReader::read_indexed(sink.bytes());
  EXPECT_EQ(reader.statistics()->message_count, 0u);
  EXPECT_TRUE(reader.chunk_indexes().empty());
  size_t n = 0;
  reader.read_messages({}, [&](const MessageView&) { ++n; });
  EXPECT_EQ(n, 0u);
}

TEST(McapWriter, RefusesUnknownIdsAndWritesAfterClose) {
  MemorySink sink;
  McapWriter writer(sink, McapWriterOptions{});
  EXPECT_THROW(writer.add_channel("t", 3, "cdr"), std::invalid_argument);
  EXPECT_THROW(writer.add_schema("", "omgidl", {}), std::invalid_argument);
  const uint8_t byte = 0;
  const Status unknown = writer.write(9, 0, 0, 0, &byte, 1);
  EXPECT_FALSE(unknown);
  EXPECT_NE(unknown.message().find("unknown channel id 9"), std::string::npos) << unknown.message();
  const uint16_t channel = writer.add_channel("t", 0, "cdr");
  ASSERT_TRUE(writer.close());
  EXPECT_FALSE(writer.write(channel, 0, 0, 0, &byte, 1));
  McapWriterOptions bad;
  bad.chunk_size = 0;
  EXPECT_THROW(McapWriter(sink, bad), std::invalid_argument);
}

TEST(McapCrc32, MatchesTheIeeeCheckValue) {
  const std::string check = "123456789";
  const auto* data = reinterpret_cast<const uint8_t*>(check.data());
  EXPECT_EQ(detail::crc32_update(0, data, check.size()), 0xCBF43926u);
  // Incremental updates equal one pass (the data-section CRC is built write by write).
  EXPECT_EQ(detail::crc32_update(detail::crc32_update(0, data, 4), data + 4, 5), 0xCBF43926u);
}

TEST(TopicSchemas, EmbeddedIdlIsTheRepositoryFile) {
  std::ifstream file(ADAPTARM_IDL_PATH, std::ios::binary);
  ASSERT_TRUE(file) << ADAPTARM_IDL_PATH;
  const std::string text((std::istreambuf_iterator<char>(file)), {});
  EXPECT_EQ(std::string(adaptarm_idl_text()), text);
  EXPECT_EQ(schema_name_of("JointState"), "adaptarm::msg::JointState");
}

}  // namespace
}  // namespace adaptarm::recorder
