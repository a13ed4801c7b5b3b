#pragma once
// Internal: the CDR encoder, decoder and max-size computation walk a message through
// visit_fields(msg, v), which follows the message's describe() list (messages.hpp) and calls,
// per field:
//   v.scalar(name, value)                  integers, doubles, bools
//   v.enumeration(name, value, count)      enums (uint32 on the wire, ordinal < count)
//   v.string(name, value, bound)           bounded strings
//   v.sequence(name, vector, bound)        bounded sequences (of double or of a struct)
// except, when V::kMaySkip, the fields for which v.skips(type label, name) holds (not in the bytes
// of an older writer).
// `M` is the message type, const or not, so one list serves reading and writing.

#include <string>
#include <type_traits>
#include <vector>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::transport::detail {

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

template <class M, class V, std::enable_if_t<msg::IsMessage<std::remove_const_t<M>>::value, int> = 0>
void visit_fields(M& m, V& v) {
  using Message = std::remove_const_t<M>;
  msg::for_each_field<Message>([&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::Type;
    if constexpr (V::kMaySkip) {
      if (v.skips(describe(static_cast<const Message*>(nullptr)).name, f.name)) return;
    }
    auto& value = m.*f.member;
    if constexpr (std::is_same_v<T, std::string>) {
      v.string(f.name, value, f.bound);
    } else if constexpr (IsVector<T>::value) {
      v.sequence(f.name, value, f.bound);
    } else if constexpr (std::is_enum_v<T>) {
      v.enumeration(f.name, value, msg::kEnumCount<T>);
    } else {
      v.scalar(f.name, value);
    }
  });
}

/// Short type name for error messages ("JointState").
template <class T>
inline constexpr const char* kTypeLabel = describe(static_cast<const T*>(nullptr)).name;

/// Calls f(static_cast<T*>(nullptr)) for every topic type T of msg::TopicTypes.
template <class F>
void for_each_topic_type(F&& f) {
  std::apply([&](const auto&... sample) { (f(&sample), ...); }, msg::TopicTypes{});
}

}  // namespace adaptarm::transport::detail
