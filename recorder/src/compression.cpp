#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <stdexcept>

namespace adaptarm::recorder::detail {

struct Compressor::Codec {
  ZSTD_CCtx* zstd = nullptr;
  ~Codec() { ZSTD_freeCCtx(zstd); }
};

Compressor::Compressor(Compression compression, int zstd_level)
    : compression_(compression), zstd_level_(zstd_level), codec_(std::make_unique<Codec>()) {
  if (compression_ == Compression::Zstd) {
    if (zstd_level < ZSTD_minCLevel() || zstd_level > ZSTD_maxCLevel()) {
      throw std::invalid_argument("zstd_level " + std::to_string(zstd_level) + " is outside [" +
                                  std::to_string(ZSTD_minCLevel()) + ", " +
                                  std::to_string(ZSTD_maxCLevel()) + "]");
    }
    codec_->zstd = ZSTD_createCCtx();
    if (codec_->zstd == nullptr) throw std::runtime_error("ZSTD_createCCtx failed");
  }
}

Compressor::~Compressor() = default;

void Compressor::compress(const std::vector<uint8_t>& input, std::vector<uint8_t>& output) {
  switch (compression_) {
    case Compression::None:
      output.assign(input.begin(), input.end());
      return;
    case Compression::Zstd: {
      output.resize(ZSTD_compressBound(input.size()));
      const size_t written = ZSTD_compressCCtx(codec_->zstd, output.data(), output.size(),
                                               input.data(), input.size(), zstd_level_);
      if (ZSTD_isError(written)) {
        throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(written));
      }
      output.resize(written);
      return;
    }
    case Compression::Lz4: {
      LZ4F_preferences_t preferences{};
      preferences.frameInfo.blockSizeID = LZ4F_max4MB;
      preferences.frameInfo.contentSize = input.size();
      output.resize(LZ4F_compressFrameBound(input.size(), &preferences));
      const size_t written = LZ4F_compressFrame(output.data(), output.size(), input.data(),
                                                input.size(), &preferences);
      if (LZ4F_isError(written)) {
        throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(written));
      }
      output.resize(written);
      return;
    }
  }
  throw std::logic_error("unhandled Compression value");
}

namespace {

void decompress_zstd(const uint8_t* input, uint64_t input_size, std::vector<uint8_t>& output) {
  const size_t got = ZSTD_decompress(output.data(), output.size(), input, input_size);
  if (ZSTD_isError(got)) {
    throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(got));
  }
  if (got != output.size()) {
    throw std::runtime_error("zstd: decompressed " + std::to_string(got) + " bytes, expected " +
                             std::to_string(output.size()));
  }
}

void decompress_lz4(const uint8_t* input, uint64_t input_size, std::vector<uint8_t>& output) {
  LZ4F_dctx* context = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
    throw std::runtime_error("lz4: cannot create a decompression context");
  }
  size_t in_pos = 0;
  size_t out_pos = 0;
  size_t hint = 1;
  std::string problem;
  while (hint != 0) {  // 0: the frame is complete
    size_t in_size = input_size - in_pos;
    size_t out_size = output.size() - out_pos;
    hint = LZ4F_decompress(context, output.data() + out_pos, &out_size, input + in_pos, &in_size,
                           nullptr);
    if (LZ4F_isError(hint)) {
      problem = std::string("lz4: ") + LZ4F_getErrorName(hint);
      break;
    }
    in_pos += in_size;
    out_pos += out_size;
    if (hint != 0 && in_size == 0 && out_size == 0) {
      problem = in_pos == input_size ? "lz4: the frame is truncated"
                                     : "lz4: the frame decompresses to more than the stated size";
      break;
    }
  }
  LZ4F_freeDecompressionContext(context);
  if (!problem.empty()) throw std::runtime_error(problem);
  if (out_pos != output.size()) {
    throw std::runtime_error("lz4: decompressed " + std::to_string(out_pos) + " bytes, expected " +
                             std::to_string(output.size()));
  }
}

}  // namespace

void decompress(const std::string& compression, const uint8_t* input, uint64_t input_size,
                uint64_t uncompressed_size, std::vector<uint8_t>& output) {
  // A declared size the data contradicts is refused before the output is allocated for it.
  if (compression.empty() && input_size != uncompressed_size) {
    throw std::runtime_error("uncompressed chunk holds " + std::to_string(input_size) +
                             " bytes but states " + std::to_string(uncompressed_size));
  }
  if (compression == "zstd") {
    const unsigned long long framed = ZSTD_getFrameContentSize(input, input_size);
    if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != ZSTD_CONTENTSIZE_ERROR && framed != uncompressed_size) {
      throw std::runtime_error("zstd: frame holds " + std::to_string(framed) + " bytes but the chunk states " +
                               std::to_string(uncompressed_size));
    }
  }
  output.resize(uncompressed_size);
  if (compression.empty()) {
    std::copy(input, input + input_size, output.begin());
  } else if (compression == "zstd") {
    decompress_zstd(input, input_size, output);
  } else if (compression == "lz4") {
    decompress_lz4(input, input_size, output);
  } else {
    throw std::runtime_error("unsupported compression '" + compression + "'");
  }
}

}  // namespace adaptarm::recorder::detail
