#pragma once
// Chunk compression codecs: zstd and the LZ4 frame format (internal).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder::detail {

/// Reusable compressor (keeps the codec context between chunks).
class Compressor {
 public:
  /// Throws std::invalid_argument for a zstd level outside the library's range.
  Compressor(Compression compression, int zstd_level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  /// Compresses `input` into `output` (replacing its content). Throws std::runtime_error with the
  /// codec's message on failure. For Compression::None, copies.
  void compress(const std::vector<uint8_t>& input, std::vector<uint8_t>& output);

 private:
  struct Codec;
  Compression compression_;
  int zstd_level_;
  std::unique_ptr<Codec> codec_;
};

/// Decompresses exactly `uncompressed_size` bytes; throws std::runtime_error naming the codec
/// problem (a size mismatch, a corrupt frame, an unknown compression string).
void decompress(const std::string& compression, const uint8_t* input, uint64_t input_size,
                uint64_t uncompressed_size, std::vector<uint8_t>& output);

}  // namespace adaptarm::recorder::detail
