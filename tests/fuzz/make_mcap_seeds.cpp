// Writes the small MCAP seeds of tests/fuzz/corpus/fuzz_mcap/ (committed; rerun after a format
// change): each compression, two chunks of joint states, a Metadata record, and a file cut in
// the middle of its second chunk (what a SIGKILL leaves).
//   make_mcap_seeds OUTDIR
#include <fstream>
#include <stdexcept>
#include <string>

#include "adaptarm/recorder/mcap_sink.hpp"
#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"
#include "output_dir.hpp"

namespace {

using namespace adaptarm;

std::vector<uint8_t> small_recording(recorder::Compression compression) {
  recorder::MemorySink sink;
  recorder::McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = 200;  // a few messages per chunk: several chunks in a small file
  recorder::McapWriter writer(sink, options);
  const std::string idl = "module adaptarm { module msg { @final struct JointState { uint64 stamp_ns; }; }; };";
  const uint16_t schema = writer.add_schema("adaptarm::msg::JointState", "omgidl", {idl.begin(), idl.end()});
  const uint16_t channel = writer.add_channel("adaptarm/joint_state", schema, "cdr", {{"dds", "fuzz-seed"}});
  writer.add_metadata("run", {{"scenario", "paper_nominal"}});
  for (uint32_t seq = 0; seq < 6; ++seq) {
    msg::JointState state;
    state.stamp_ns = 1'000'000ull * seq;
    state.seq = seq;
    state.q = {0.1 * seq, -0.1};
    state.qd = {0.0, 0.0};
    state.tau = {1.5, -2.5};
    std::vector<uint8_t> bytes;
    if (!transport::cdr_encode(state, bytes)) throw std::runtime_error("cdr_encode(JointState) failed");
    writer.write(channel, seq, state.stamp_ns, state.stamp_ns, bytes.data(), bytes.size());
  }
  writer.close();
  return sink.bytes();
}

void save(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = adaptarm::test_support::output_dir_argument(argc, argv);
  save(dir + "/none.mcap", small_recording(recorder::Compression::None));
  save(dir + "/zstd.mcap", small_recording(recorder::Compression::Zstd));
  const auto lz4 = small_recording(recorder::Compression::Lz4);
  save(dir + "/lz4.mcap", lz4);
  save(dir + "/lz4_truncated.mcap", std::vector<uint8_t>(lz4.begin(), lz4.begin() + static_cast<long>(lz4.size() * 2 / 3)));
  return 0;
}
