#pragma once
// Little-endian serialization helpers for MCAP records (internal).

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder::detail {

/// Appends little-endian fields to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}

  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { little_endian(v); }
  void u32(uint32_t v) { little_endian(v); }
  void u64(uint64_t v) { little_endian(v); }
  void raw(const uint8_t* data, size_t size) { out_.insert(out_.end(), data, data + size); }
  /// u32 byte length + bytes.
  void string(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  }
  /// Map<string,string>: u32 byte length of the entries, then key, value, key, value...
  void string_map(const KeyValueMap& map);
  /// Reserves a u64 at the current end; returns its position for patch_u64().
  size_t reserve_length_u64() {
    const size_t at = out_.size();
    u64(0);
    return at;
  }
  void patch_u64(size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) out_[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
  void patch_u32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
  size_t size() const { return out_.size(); }

 private:
  template <typename T>
  void little_endian(T v) {
    uint8_t bytes[sizeof(T)];
    for (size_t i = 0; i < sizeof(T); ++i) bytes[i] = static_cast<uint8_t>(v >> (8 * i));
    raw(bytes, sizeof(T));
  }
  std::vector<uint8_t>& out_;
};

/// A byte range with a file offset.
struct ByteView {
  const uint8_t* data = nullptr;
  uint64_t size = 0;
  uint64_t file_offset = 0;  ///< offset of data[0] in the file (or in the chunk, see ByteReader)
};

/// Reads little-endian fields from a bounded range; every read checks the bytes left first and
/// throws McapError naming the byte offset, the record and the field.
class ByteReader {
 public:
  /// `where` is the record name used in errors ("Chunk record", "Message in chunk at 1234"...).
  ByteReader(ByteView view, std::string where) : view_(view), where_(std::move(where)) {}

  uint8_t u8(const char* field) { return static_cast<uint8_t>(fixed<uint8_t>(field)); }
  uint16_t u16(const char* field) { return fixed<uint16_t>(field); }
  uint32_t u32(const char* field) { return fixed<uint32_t>(field); }
  uint64_t u64(const char* field) { return fixed<uint64_t>(field); }
  std::string string(const char* field);
  /// `size` bytes as a view into the underlying range (no copy).
  ByteView bytes(uint64_t size, const char* field);
  /// u32-prefixed bytes.
  ByteView bytes_u32(const char* field) { return bytes(u32(field), field); }
  /// u64-prefixed bytes.
  ByteView bytes_u64(const char* field) { return bytes(u64(field), field); }
  KeyValueMap string_map(const char* field);
  /// The rest of the range.
  ByteView rest() { return bytes(remaining(), "data"); }

  uint64_t remaining() const { return view_.size - pos_; }
  uint64_t position() const { return pos_; }
  uint64_t file_offset() const { return view_.file_offset + pos_; }
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  void need(uint64_t size, const char* field) const;
  template <typename T>
  T fixed(const char* field) {
    need(sizeof(T), field);
    T v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(view_.data[pos_ + i]) << (8 * i));
    pos_ += sizeof(T);
    return v;
  }

  ByteView view_;
  std::string where_;
  uint64_t pos_ = 0;
};

}  // namespace adaptarm::recorder::detail
