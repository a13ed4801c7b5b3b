#pragma once
// Byte sinks an McapWriter writes to.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder {

/// Where an McapWriter's bytes go. The writer hands over each record group (a whole closed
/// chunk with its message indexes, a schema, the summary...) in one write() call.
class McapSink {
 public:
  virtual ~McapSink() = default;
  virtual Status write(const uint8_t* data, size_t size) = 0;
  /// Makes everything written durable where the medium allows it; further writes are errors.
  virtual Status close() = 0;
};

/// A file written with POSIX write(2) and no user-space buffer, so every completed write() is in
/// the kernel at once and survives a SIGKILL of the process.
class FileSink final : public McapSink {
 public:
  /// Creates `path`, truncating an existing file only if `overwrite`; throws std::runtime_error
  /// naming the path and errno text (an existing file without `overwrite`: "File exists").
  explicit FileSink(const std::string& path, bool overwrite = true);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  Status write(const uint8_t* data, size_t size) override;
  /// fsync(2) then close(2).
  Status close() override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// An in-memory sink (tests, benchmarks).
class MemorySink final : public McapSink {
 public:
  Status write(const uint8_t* data, size_t size) override;
  Status close() override;
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  bool closed_ = false;
};

}  // namespace adaptarm::recorder
