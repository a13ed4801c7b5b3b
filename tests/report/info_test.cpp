// adaptarm info: stack time, gap source, and what a truncated file still holds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/recording_info.hpp"
#include "synthetic_recording.hpp"

namespace adaptarm::report {
namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Info, CompleteFileShowsStackTimeAndTheRecorderGapCounts) {
  const std::string path = testing::fresh_test_dir() + "/complete.mcap";
  const testing::SyntheticRun run;
  testing::write_synthetic_recording(path, run);
  const RecordingInfo info = inspect_recording(recorder::McapReader::open(path));
  EXPECT_EQ(info.mcap.mode, recorder::ReadMode::Indexed);
  EXPECT_EQ(info.gap_source, GapSource::kRecorderMetadata);
  EXPECT_EQ(info.gaps.at("adaptarm/joint_state").missing, 0u);
  const StackTimeRange& states = info.stack_time.at("adaptarm/joint_state");
  EXPECT_EQ(states.first_ns, 0u);
  EXPECT_EQ(states.last_ns, testing::synthetic_stamp(run, run.steps - 1));
  EXPECT_EQ(states.messages, static_cast<std::uint64_t>(run.steps));
  EXPECT_EQ(info.stack_time.count("adaptarm/param_event"), 0u);  // ParamEvent has no stamp
  const std::string text = format_recording_info(info);
  EXPECT_NE(text.find("stack time (stamp_ns):"), std::string::npos) << text;
  EXPECT_NE(text.find("adaptarm/joint_state  0.000000 .. 1.990000 s"), std::string::npos) << text;
  EXPECT_NE(text.find("from the recorder's live counts (adaptarm.recording): nothing lost"), std::string::npos) << text;
  EXPECT_EQ(text.find("recoverable:"), std::string::npos) << text;
}

TEST(Info, TruncatedFileSaysWhatIsRecoverable) {
  const std::string dir = testing::fresh_test_dir();
  const std::string whole = dir + "/whole.mcap";
  testing::SyntheticRun run;
  run.chunk_size = 16 * 1024;  // several chunks, so a cut keeps some of them
  testing::write_synthetic_recording(whole, run);
  const recorder::McapReader complete = recorder::McapReader::open(whole);
  const std::size_t chunks = complete.chunk_indexes().size();
  ASSERT_GE(chunks, 3u);
  // Cut in the middle of the third chunk, as a SIGKILL during its write would leave the file.
  const recorder::ChunkIndex& third = complete.chunk_indexes()[2];
  std::vector<std::uint8_t> bytes = file_bytes(whole);
  bytes.resize(third.chunk_start_offset + third.chunk_length / 2);

  const RecordingInfo info = inspect_recording(recorder::McapReader::read(bytes));
  EXPECT_EQ(info.mcap.mode, recorder::ReadMode::Recovered);
  EXPECT_EQ(info.complete_chunks, 2u);
  EXPECT_EQ(info.gap_source, GapSource::kRecomputed);
  EXPECT_GT(info.mcap.message_count, 0u);
  EXPECT_LE(info.mcap.recovery.valid_bytes, third.chunk_start_offset);
  const std::string text = format_recording_info(info);
  const std::string expected = "recoverable: " + std::to_string(info.mcap.recovery.valid_bytes) + " of " +
                               std::to_string(bytes.size()) + " bytes";
  EXPECT_NE(text.find(expected), std::string::npos) << text;
  EXPECT_NE(text.find("2 complete chunks, " + std::to_string(info.mcap.message_count) + " messages"), std::string::npos) << text;
  EXPECT_NE(text.find("recomputed from Message.sequence"), std::string::npos) << text;
}

TEST(Info, NonMcapFileIsAnError) {
  const std::string path = testing::fresh_test_dir() + "/text.mcap";
  std::ofstream(path) << "hello";
  EXPECT_THROW(recorder::McapReader::open(path), recorder::McapError);
}

}  // namespace
}  // namespace adaptarm::report
