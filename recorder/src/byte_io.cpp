#include "byte_io.hpp"

namespace adaptarm::recorder::detail {

void ByteWriter::string_map(const KeyValueMap& map) {
  const size_t length_at = out_.size();
  u32(0);
  for (const auto& [key, value] : map) {
    string(key);
    string(value);
  }
  patch_u32(length_at, static_cast<uint32_t>(out_.size() - length_at - 4));
}

void ByteReader::fail(const std::string& problem) const {
  throw McapError(file_offset(), where_, problem);
}

void ByteReader::need(uint64_t size, const char* field) const {
  if (size > remaining()) {
    fail("field '" + std::string(field) + "' needs " + std::to_string(size) + " bytes but only " +
         std::to_string(remaining()) + " are left in the record");
  }
}

std::string ByteReader::string(const char* field) {
  const ByteView view = bytes_u32(field);
  return std::string(reinterpret_cast<const char*>(view.data), view.size);
}

ByteView ByteReader::bytes(uint64_t size, const char* field) {
  need(size, field);
  ByteView view{view_.data + pos_, size, view_.file_offset + pos_};
  pos_ += size;
  return view;
}

KeyValueMap ByteReader::string_map(const char* field) {
  ByteReader entries(bytes_u32(field), where_);
  KeyValueMap map;
  while (entries.remaining() > 0) {
    std::string key = entries.string(field);
    map[std::move(key)] = entries.string(field);
  }
  return map;
}

}  // namespace adaptarm::recorder::detail
