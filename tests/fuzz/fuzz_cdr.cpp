// libFuzzer target: the XCDR1 codec as every reader meets it — samples from the network (the
// Cyclone DDS backend decodes every topic with it) and from recordings, with the schema text a
// recording carries (cdr_fields_absent_from, cdr_upgrade: replay of an older recording).
// Input: [selector][rest]. selector % 8 picks the topic type (msg::TopicTypes order). With
// selector bit 3 clear, rest is a sample of that type; set, rest is "IDL text NUL sample", the
// sample written by a build whose IDL is that text.
// Properties: what decodes also encodes (the decoder enforces the bounds and enum ranges the
// encoder does), the encoding decodes to a sample that encodes to the same bytes, and an upgraded
// sample decodes as today's type. A crash, a sanitizer report or a broken property is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <tuple>
#include <vector>

#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"

namespace {

using namespace adaptarm;

[[noreturn]] void finding(const char* type, const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s: %s%s%s\n", type, what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

template <class T>
void check_round_trip(const T& sample, const char* type) {
  std::vector<std::uint8_t> bytes, again;
  if (transport::Status s = transport::cdr_encode(sample, bytes); !s) finding(type, "decoded but does not encode", s.message());
  T decoded;
  if (transport::Status s = transport::cdr_decode(bytes, decoded); !s) finding(type, "its encoding does not decode", s.message());
  if (!transport::cdr_encode(decoded, again) || again != bytes) finding(type, "re-encoding differs", "");
}

template <class T>
void run(const std::uint8_t* data, std::size_t size, bool with_schema) {
  const std::string type(transport::TopicTraits<T>::kTypeName);
  if (!with_schema) {
    T sample;
    if (transport::cdr_decode(data, size, sample)) check_round_trip(sample, type.c_str());
    return;
  }
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  if (!nul) return;
  const std::string_view idl(reinterpret_cast<const char*>(data), static_cast<std::size_t>(nul - data));
  const transport::AbsentFields absent = transport::cdr_fields_absent_from(idl);
  const std::uint8_t* sample_bytes = nul + 1;
  const std::size_t sample_size = size - static_cast<std::size_t>(sample_bytes - data);
  std::vector<std::uint8_t> upgraded;
  if (!transport::cdr_upgrade(type, absent, sample_bytes, sample_size, upgraded)) return;
  T sample;
  if (transport::Status s = transport::cdr_decode(upgraded, sample); !s) finding(type.c_str(), "upgraded bytes do not decode", s.message());
  check_round_trip(sample, type.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::size_t pick = data[0] % std::tuple_size_v<msg::TopicTypes>;
  const bool with_schema = (data[0] & 8) != 0;
  std::size_t index = 0;
  std::apply([&](const auto&... type) {
    ((index++ == pick ? run<std::decay_t<decltype(type)>>(data + 1, size - 1, with_schema) : void()), ...);
  }, msg::TopicTypes{});
  return 0;
}
