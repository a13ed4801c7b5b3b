// Truncated, corrupt and foreign input: clear McapErrors naming the offset, never a crash.

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/recorder/mcap_writer.hpp"
#include "cdr_samples.hpp"
#include "compression_param.hpp"
#include "records.hpp"

namespace adaptarm::recorder {
namespace {

/// A small file: 2 channels, 90 messages in several chunks, one metadata record.
std::vector<uint8_t> small_recording(Compression compression) {
  MemorySink sink;
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = 1500;
  McapWriter writer(sink, options);
  const std::string text = "module m { struct T { long x; }; };";
  const uint16_t schema = writer.add_schema("m::T", "omgidl", std::vector<uint8_t>(text.begin(), text.end()));
  const uint16_t a = writer.add_channel("a", schema, "cdr");
  const uint16_t b = writer.add_channel("b", schema, "cdr");
  for (uint64_t i = 0; i < 45; ++i) {
    const std::vector<uint8_t> data = testing::joint_state_cdr(i, i, 1);
    EXPECT_TRUE(writer.write(a, static_cast<uint32_t>(i), 100 + 2 * i, 0, data.data(), data.size()));
    EXPECT_TRUE(writer.write(b, static_cast<uint32_t>(i), 101 + 2 * i, 0, data.data(), data.size()));
  }
  EXPECT_TRUE(writer.add_metadata("m", {{"k", "v"}}));
  EXPECT_TRUE(writer.close());
  return sink.bytes();
}

size_t count_messages(const McapReader& reader) {
  size_t n = 0;
  reader.read_messages({}, [&](const MessageView&) { ++n; });
  return n;
}

std::string what_of(const std::vector<uint8_t>& bytes) {
  try {
    McapReader::read(bytes);
  } catch (const McapError& e) {
    return e.what();
  }
  return "";
}

class Corruption : public ::testing::TestWithParam<Compression> {};

TEST_P(Corruption, TruncatedAtEveryOffsetRecoversEveryCompleteChunk) {
  const std::vector<uint8_t> file = small_recording(GetParam());
  const McapReader whole = McapReader::read_indexed(file);
  const auto& chunks = whole.chunk_indexes();
  ASSERT_GE(chunks.size(), 4u);
  std::vector<size_t> messages_in_chunk;
  for (const ChunkIndex& chunk : chunks) {
    size_t n = 0;
    for (const MessageIndex& index : whole.read_message_indexes(chunk)) n += index.records.size();
    messages_in_chunk.push_back(n);
  }
  const uint64_t header_end = 8 + 9 + 4 + 4 + mcap_library_string().size();  // magic + Header
  for (uint64_t cut = 0; cut < file.size(); ++cut) {
    const std::vector<uint8_t> truncated(file.begin(), file.begin() + cut);
    if (cut < 8 + 9) {  // not even a Header record prefix
      EXPECT_THROW(McapReader::read(truncated), McapError) << "cut " << cut;
      continue;
    }
    std::optional<McapReader> reader;
    try {
      reader.emplace(McapReader::read(truncated));
    } catch (const McapError& e) {
      // Only a cut inside the Header itself may be refused outright.
      EXPECT_LT(cut, header_end) << "cut " << cut << ": " << e.what();
      continue;
    }
    ASSERT_EQ(reader->mode(), ReadMode::Recovered) << "cut " << cut;
    EXPECT_FALSE(reader->recovery().complete);
    EXPECT_LE(reader->recovery().valid_bytes, cut);
    EXPECT_FALSE(reader->recovery().stop_reason.empty());
    size_t expected = 0;
    for (size_t c = 0; c < chunks.size(); ++c) {
      if (chunks[c].chunk_start_offset + chunks[c].chunk_length <= cut) expected += messages_in_chunk[c];
    }
    size_t got = 0;
    ASSERT_NO_THROW(got = count_messages(*reader)) << "cut " << cut;
    EXPECT_EQ(got, expected) << "cut " << cut;
  }
}

TEST_P(Corruption, EveryFlippedByteIsAnErrorOrHarmlessNeverACrash) {
  const std::vector<uint8_t> file = small_recording(GetParam());
  size_t refused_indexed = 0;
  for (size_t at = 0; at < file.size(); ++at) {
    std::vector<uint8_t> damaged = file;
    damaged[at] ^= 0x5A;
    try {
      const McapReader reader = McapReader::read(damaged);
      if (reader.mode() == ReadMode::Recovered) ++refused_indexed;
      count_messages(reader);
    } catch (const McapError&) {
      // Refused with a clear error: fine.
    }
    if (at >= 8 && at < file.size() - 8) {
      // Every byte is covered by a CRC: the indexed read must refuse the damaged file.
      EXPECT_THROW(McapReader::read_indexed(damaged), McapError) << "flipped byte " << at;
    }
  }
  EXPECT_GT(refused_indexed, file.size() / 2);
}

INSTANTIATE_TEST_SUITE_P(Compressions, Corruption, testing::kAllCompressions, testing::compression_test_name);

TEST(McapCorruption, FlippedChunkByteIsAChunkCrcErrorAtThatChunk) {
  const std::vector<uint8_t> file = small_recording(Compression::None);
  const McapReader whole = McapReader::read_indexed(file);
  const ChunkIndex& second = whole.chunk_indexes()[1];
  std::vector<uint8_t> damaged = file;
  damaged[second.chunk_start_offset + second.chunk_length - 10] ^= 0x01;  // a message byte

  try {
    McapReader::read_indexed(damaged);
    FAIL() << "damaged file read as indexed";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("data section CRC mismatch"), std::string::npos) << e.what();
  }
  const McapReader recovered = McapReader::read(damaged);
  EXPECT_EQ(recovered.mode(), ReadMode::Recovered);
  EXPECT_EQ(recovered.recovery().valid_bytes, second.chunk_start_offset);
  const std::string& reason = recovered.recovery().stop_reason;
  EXPECT_NE(reason.find("uncompressed CRC mismatch"), std::string::npos) << reason;
  EXPECT_NE(reason.find("offset " + std::to_string(second.chunk_start_offset)), std::string::npos) << reason;
  size_t first_chunk_messages = 0;
  for (const MessageIndex& index : whole.read_message_indexes(whole.chunk_indexes()[0])) {
    first_chunk_messages += index.records.size();
  }
  EXPECT_EQ(count_messages(recovered), first_chunk_messages);
}

TEST(McapCorruption, FlippedSummaryByteIsASummaryCrcError) {
  std::vector<uint8_t> file = small_recording(Compression::Zstd);
  file[file.size() - 37 - 20] ^= 0x10;  // inside the summary, before the footer
  const std::string what = [&] {
    try {
      McapReader::read_indexed(file);
    } catch (const McapError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(what.find("summary CRC mismatch"), std::string::npos) << what;
  // The data section is intact: a linear read still finds every message.
  EXPECT_EQ(count_messages(McapReader::read(file)), 90u);
}

TEST(McapCorruption, EmptyGarbageAndWrongMagicAreClearErrors) {
  EXPECT_NE(what_of({}).find("MCAP offset 0 (magic): empty file"), std::string::npos) << what_of({});
  std::vector<uint8_t> garbage(1000);
  std::mt19937 random(7);
  for (uint8_t& byte : garbage) byte = static_cast<uint8_t>(random());
  EXPECT_NE(what_of(garbage).find("not an MCAP file"), std::string::npos) << what_of(garbage);
  std::vector<uint8_t> wrong_version = small_recording(Compression::None);
  wrong_version[5] = '1';
  EXPECT_NE(what_of(wrong_version).find("not an MCAP file"), std::string::npos);
  const std::vector<uint8_t> magic_only(std::begin(kMagic), std::end(kMagic));
  EXPECT_NE(what_of(magic_only).find("truncated record prefix"), std::string::npos) << what_of(magic_only);
  std::vector<uint8_t> not_header(std::begin(kMagic), std::end(kMagic));
  detail::append_data_end(not_header, 0);
  EXPECT_NE(what_of(not_header).find("first record must be a Header"), std::string::npos);
}

TEST(McapCorruption, HugeLengthsAreRefusedBeforeAllocating) {
  std::vector<uint8_t> file(std::begin(kMagic), std::end(kMagic));
  detail::append_header(file, Header{"", "test"});
  const uint64_t record_at = file.size();
  // A Schema record claiming 2^62 bytes.
  file.push_back(static_cast<uint8_t>(Opcode::Schema));
  for (int i = 0; i < 8; ++i) file.push_back(i == 7 ? 0x40 : 0);
  file.resize(file.size() + 64, 0xFF);
  const McapReader reader = McapReader::read(file);
  EXPECT_EQ(reader.recovery().valid_bytes, record_at);
  EXPECT_NE(reader.recovery().stop_reason.find("MCAP offset " + std::to_string(record_at) + " (Schema record): truncated"),
            std::string::npos)
      << reader.recovery().stop_reason;

  // A field length inside a record that is longer than the record.
  std::vector<uint8_t> bad_string(std::begin(kMagic), std::end(kMagic));
  detail::append_header(bad_string, Header{"", "test"});
  detail::append_channel(bad_string, Channel{1, 0, "topic", "cdr", {}});
  const size_t topic_length_at = bad_string.size() - (4 + 4 + 3 + 4 + 5);  // the u32 before "topic"
  bad_string[topic_length_at + 3] = 0x7F;
  const McapReader string_reader = McapReader::read(bad_string);
  EXPECT_NE(string_reader.recovery().stop_reason.find("field 'topic' needs"), std::string::npos)
      << string_reader.recovery().stop_reason;

  // A chunk claiming a 1 TiB uncompressed size.
  std::vector<uint8_t> big_chunk(std::begin(kMagic), std::end(kMagic));
  detail::append_header(big_chunk, Header{"", "test"});
  const uint64_t chunk_at = big_chunk.size();
  const uint8_t payload[16] = {};
  detail::append_chunk(big_chunk, detail::ChunkRecord{0, 0, 1ull << 40, 0, "zstd", {payload, sizeof payload, 0}});
  const McapReader chunk_reader = McapReader::read(big_chunk);
  EXPECT_EQ(chunk_reader.recovery().valid_bytes, chunk_at);
  EXPECT_NE(chunk_reader.recovery().stop_reason.find("exceeds the reader's limit"), std::string::npos)
      << chunk_reader.recovery().stop_reason;
}

TEST(McapCorruption, CorruptCompressedDataIsACodecError) {
  for (const char* compression : {"zstd", "lz4"}) {
    std::vector<uint8_t> file(std::begin(kMagic), std::end(kMagic));
    detail::append_header(file, Header{"", "test"});
    const uint8_t junk[32] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    detail::append_chunk(file, detail::ChunkRecord{0, 0, 100, 0, compression, {junk, sizeof junk, 0}});
    const McapReader reader = McapReader::read(file);
    EXPECT_NE(reader.recovery().stop_reason.find("cannot decompress"), std::string::npos)
        << compression << ": " << reader.recovery().stop_reason;
  }
}

TEST(McapCorruption, FileWithoutSummaryIsRecoveredAndSaysWhy) {
  std::vector<uint8_t> file = small_recording(Compression::Lz4);
  const McapReader whole = McapReader::read_indexed(file);
  const ChunkIndex& last = whole.chunk_indexes().back();
  file.resize(last.chunk_start_offset + last.chunk_length + last.message_index_length);
  const McapReader reader = McapReader::read(file);
  EXPECT_EQ(reader.mode(), ReadMode::Recovered);
  EXPECT_NE(reader.index_error().find("no closing magic"), std::string::npos) << reader.index_error();
  EXPECT_EQ(reader.recovery().valid_bytes, file.size());
  EXPECT_EQ(count_messages(reader), 90u);
  EXPECT_EQ(reader.chunk_indexes().size(), whole.chunk_indexes().size());
}

}  // namespace
}  // namespace adaptarm::recorder
