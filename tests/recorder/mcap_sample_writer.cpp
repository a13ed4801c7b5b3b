// Writes the MCAP files that tests/recorder/mcap_js/validate.mjs reads with @mcap/core, each with
// a <name>.expected.json of what a reader must find:
//   none.mcap, zstd.mcap, lz4.mcap   complete recordings of three topics, several chunks each
//   killed.mcap                      a zstd recording cut in the middle of its last chunk, as a
//                                    SIGKILL during a chunk write would leave it
// Usage: mcap_sample_writer OUT_DIR

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "cdr_samples.hpp"
#include "output_dir.hpp"

namespace rec = adaptarm::recorder;

namespace {

constexpr uint64_t kMessagesPerTopic = 400;
const char* const kTopics[] = {"adaptarm/joint_state", "adaptarm/joint_command", "adaptarm/event"};
// What a recorder attaches: a run's files (text here, so the expected JSON can carry them).
const std::pair<const char*, const char*> kAttachments[] = {
    {"controller/rbf_smc.yaml", "type: rbf_smc\nframe: { lambda: 5.0, K: 20.0, Ks: 1.0 }\n"},
    {"robot/two_link_paper.urdf", "<robot name=\"two_link_paper\"><link name=\"base_link\"/></robot>\n"}};
const rec::KeyValueMap kRunMetadata = {{"mode", "lockstep"}, {"domain", "7"}, {"adaptarm_version", "0.1.0"}};
const rec::KeyValueMap kChannelMetadata = {{"dds_type", "adaptarm::msg::JointState"}, {"qos.reliability", "reliable"},
                                           {"qos.durability", "transient_local"}, {"qos.depth", "16384"}};

/// A JSON string literal of `text` (quotes, backslashes and newlines escaped).
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

struct Written {
  std::vector<uint8_t> bytes;
  std::map<std::string, uint64_t> per_topic;
  uint64_t chunks = 0;
  uint64_t messages_before_last_chunk = 0;
  uint64_t last_chunk_offset = 0;  // file offset where the last chunk starts
  uint64_t last_chunk_end = 0;     // and where its message indexes end
};

Written write_sample(rec::Compression compression) {
  rec::MemorySink sink;
  rec::McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = 16 * 1024;
  options.library = "adaptarm mcap_sample_writer";
  Written out;
  {
    rec::McapWriter writer(sink, options);
    const std::string idl(rec::adaptarm_idl_text());
    const std::vector<uint8_t> schema(idl.begin(), idl.end());
    const uint16_t state_schema = writer.add_schema(rec::schema_name_of("JointState"), rec::kSchemaEncoding, schema);
    const uint16_t command_schema = writer.add_schema(rec::schema_name_of("JointCommand"), rec::kSchemaEncoding, schema);
    const uint16_t event_schema = writer.add_schema(rec::schema_name_of("Event"), rec::kSchemaEncoding, schema);
    for (const auto& [name, text] : kAttachments) {
      const std::string body(text);
      if (!writer.add_attachment(name, "application/yaml", std::vector<uint8_t>(body.begin(), body.end()), 1000, 2000)) {
        throw std::runtime_error("sample attachment failed");
      }
    }
    if (!writer.add_metadata("adaptarm.run", kRunMetadata)) throw std::runtime_error("sample metadata failed");
    const uint16_t channels[] = {writer.add_channel(kTopics[0], state_schema, rec::kMessageEncoding, kChannelMetadata),
                                 writer.add_channel(kTopics[1], command_schema, rec::kMessageEncoding),
                                 writer.add_channel(kTopics[2], event_schema, rec::kMessageEncoding)};
    writer.add_metadata("sample", {{"writer", "mcap_sample_writer"}});
    for (uint64_t seq = 1; seq <= kMessagesPerTopic; ++seq) {
      for (int topic = 0; topic < 3; ++topic) {
        // The event topic is sparse: every 10th sample.
        if (topic == 2 && seq % 10 != 0) continue;
        const uint64_t t = 1'000'000'000 + seq * 1'000'000 + topic * 1000;
        const std::vector<uint8_t> data = rec::testing::joint_state_cdr(t, seq, 2 + topic);
        const uint32_t chunks_before = writer.chunk_count();
        const uint64_t offset_before = writer.bytes_written();
        if (!writer.write(channels[topic], static_cast<uint32_t>(seq), t, t - 500, data.data(), data.size())) {
          throw std::runtime_error("sample write failed");
        }
        if (writer.chunk_count() != chunks_before) {  // this message closed a chunk
          out.messages_before_last_chunk = writer.message_count();
          out.last_chunk_offset = offset_before;
        }
        ++out.per_topic[kTopics[topic]];
      }
    }
    const uint64_t before_final_flush = writer.bytes_written();
    if (!writer.flush_chunk()) throw std::runtime_error("sample flush failed");
    out.last_chunk_offset = before_final_flush;
    out.last_chunk_end = writer.bytes_written();
    out.chunks = writer.chunk_count();
    if (!writer.close()) throw std::runtime_error("sample close failed");
  }
  out.bytes = sink.bytes();
  return out;
}

void save(const std::string& path, const std::vector<uint8_t>& bytes, size_t size) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!file) throw std::runtime_error("cannot write " + path);
}

void save_expected(const std::string& path, const Written& written, uint64_t messages, bool complete) {
  std::ofstream file(path, std::ios::trunc);
  file << "{\"complete\": " << (complete ? "true" : "false") << ", \"messages\": " << messages
       << ", \"chunks\": " << written.chunks << ", \"topics\": {";
  const char* separator = "";
  for (const auto& [topic, count] : written.per_topic) {
    file << separator << "\"" << topic << "\": " << count;
    separator = ", ";
  }
  file << "}, \"attachments\": {";
  separator = "";
  for (const auto& [name, text] : kAttachments) {
    file << separator << json_string(name) << ": " << json_string(text);
    separator = ", ";
  }
  file << "}, \"metadata\": {\"adaptarm.run\": {";
  separator = "";
  for (const auto& [key, value] : kRunMetadata) {
    file << separator << json_string(key) << ": " << json_string(value);
    separator = ", ";
  }
  file << "}, \"sample\": {\"writer\": \"mcap_sample_writer\"}}, \"channel_metadata\": {" << json_string(kTopics[0]) << ": {";
  separator = "";
  for (const auto& [key, value] : kChannelMetadata) {
    file << separator << json_string(key) << ": " << json_string(value);
    separator = ", ";
  }
  file << "}}}\n";
  if (!file) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = adaptarm::test_support::output_dir_argument(argc, argv);
  ::mkdir(dir.c_str(), 0755);
  try {
    uint64_t total = 0;
    for (const auto& [name, compression] : {std::pair{"none", rec::Compression::None},
                                            std::pair{"zstd", rec::Compression::Zstd},
                                            std::pair{"lz4", rec::Compression::Lz4}}) {
      const Written written = write_sample(compression);
      total = 0;
      for (const auto& entry : written.per_topic) total += entry.second;
      save(dir + "/" + name + ".mcap", written.bytes, written.bytes.size());
      save_expected(dir + "/" + name + ".expected.json", written, total, true);
      if (compression == rec::Compression::Zstd) {
        // Cut half-way through the last chunk: everything before it must still be readable.
        const uint64_t cut = written.last_chunk_offset + (written.last_chunk_end - written.last_chunk_offset) / 2;
        save(dir + "/killed.mcap", written.bytes, cut);
        save_expected(dir + "/killed.expected.json", written, written.messages_before_last_chunk, false);
      }
    }
    std::cout << "wrote samples to " << dir << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mcap_sample_writer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
