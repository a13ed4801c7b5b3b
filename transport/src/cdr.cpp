// XCDR1 little-endian codec of today's types (cdr_codec.hpp); older layouts: cdr_layout.cpp.

#include "adaptarm/transport/cdr.hpp"

#include "adaptarm/transport/ros2_joint_state.hpp"
#include "cdr_codec.hpp"

namespace adaptarm::transport {
namespace {

struct MaxSampleFiller {
  static constexpr bool kMaySkip = false;
  template <class S>
  void scalar(const char*, S&) {}
  template <class E>
  void enumeration(const char*, E&, std::uint32_t) {}
  void string(const char*, std::string& value, std::size_t bound) { value.assign(bound, 'x'); }
  void sequence(const char*, std::vector<double>& values, std::size_t bound) {
    values.assign(bound, 0.0);
  }
  template <class S>
  void sequence(const char*, std::vector<S>& elements, std::size_t bound) {
    elements.resize(bound);
    for (S& element : elements) detail::visit_fields(element, *this);
  }
};

template <class T>
std::size_t max_encoded_size() {
  T sample;
  MaxSampleFiller filler;
  detail::visit_fields(sample, filler);
  std::vector<std::uint8_t> bytes;
  (void)cdr_encode(sample, bytes);
  return bytes.size();
}

}  // namespace

template <class T>
Status cdr_encode(const T& msg, std::vector<std::uint8_t>& out) {
  CdrWriter<false> writer(detail::kTypeLabel<T>, out);
  detail::visit_fields(msg, writer);
  return writer.status();
}

template <class T>
Status cdr_decode(const std::uint8_t* data, std::size_t size, T& out) {
  CdrReader<false> reader(detail::kTypeLabel<T>, data, size);
  detail::visit_fields(out, reader);
  return reader.status();
}

#define ADAPTARM_CDR_INSTANTIATE(Type)                                                        \
  template Status cdr_encode<msg::Type>(const msg::Type&, std::vector<std::uint8_t>&);       \
  template Status cdr_decode<msg::Type>(const std::uint8_t*, std::size_t, msg::Type&);
ADAPTARM_FOR_EACH_CDR_TYPE(ADAPTARM_CDR_INSTANTIATE)
#undef ADAPTARM_CDR_INSTANTIATE

const std::vector<std::string_view>& topic_type_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> out;
    detail::for_each_topic_type([&](const auto* t) { out.push_back(TopicTraits<std::decay_t<decltype(*t)>>::kTypeName); });
    return out;
  }();
  return names;
}

std::optional<std::size_t> cdr_max_encoded_size(std::string_view type_name) {
  if (type_name == ros2::kJointStateTypeName) return ros2::max_encoded_size();
  // Computed once per type from a bound-filled sample (exact, alignment included).
  static const std::vector<std::pair<std::string_view, std::size_t>> sizes = [] {
    std::vector<std::pair<std::string_view, std::size_t>> out;
    detail::for_each_topic_type([&](const auto* t) {
      using T = std::decay_t<decltype(*t)>;
      out.emplace_back(TopicTraits<T>::kTypeName, max_encoded_size<T>());
    });
    return out;
  }();
  for (const auto& [name, size] : sizes) {
    if (name == type_name) return size;
  }
  return std::nullopt;
}

std::optional<std::size_t> cdr_seq_offset(std::string_view type_name) {
  std::optional<std::size_t> found;
  detail::for_each_topic_type([&](const auto* t) {
    using T = std::decay_t<decltype(*t)>;
    if (TopicTraits<T>::kTypeName != type_name) return;
    std::size_t pos = 0;  // after the encapsulation header
    bool fixed = true;    // every field before this one has a fixed size
    msg::for_each_field<T>([&](const auto& f) {
      using F = typename std::decay_t<decltype(f)>::Type;
      constexpr std::size_t size = std::is_enum_v<F> ? 4 : sizeof(F);
      if (!fixed || found) return;
      if constexpr (std::is_arithmetic_v<F> || std::is_enum_v<F>) {
        pos = (pos + size - 1) / size * size;
        if (std::string_view(f.name) == "seq" && std::is_same_v<F, std::uint64_t>) found = kEncapsulationHeaderSize + pos;
        pos += size;
      } else {
        fixed = false;
      }
    });
  });
  return found;
}

}  // namespace adaptarm::transport
