// Bytes of an older writer whose types lack fields added since (cdr.hpp, "AbsentFields"): the
// field list read from its IDL, and the codec run over today's list less those fields. Its own
// translation unit, so the per-step codec in cdr.cpp is compiled without the skipping variant.

#include <optional>

#include "cdr_codec.hpp"

namespace adaptarm::transport {

template <class T>
Status cdr_decode_without(const std::uint8_t* data, std::size_t size, const AbsentFields& absent, T& out) {
  CdrReader<true> reader(detail::kTypeLabel<T>, data, size, &absent);
  detail::visit_fields(out, reader);
  return reader.status();
}

template <class T>
Status cdr_encode_without(const T& msg, const AbsentFields& absent, std::vector<std::uint8_t>& out) {
  CdrWriter<true> writer(detail::kTypeLabel<T>, out, &absent);
  detail::visit_fields(msg, writer);
  return writer.status();
}

#define ADAPTARM_CDR_INSTANTIATE(Type)                                                                          \
  template Status cdr_decode_without<msg::Type>(const std::uint8_t*, std::size_t, const AbsentFields&, msg::Type&); \
  template Status cdr_encode_without<msg::Type>(const msg::Type&, const AbsentFields&, std::vector<std::uint8_t>&);
ADAPTARM_FOR_EACH_CDR_TYPE(ADAPTARM_CDR_INSTANTIATE)
#undef ADAPTARM_CDR_INSTANTIATE

namespace {

/// `idl` without its // comments, so a word in a comment is never taken for a member.
std::string without_comments(std::string_view idl) {
  std::string out;
  for (std::size_t at = 0; at < idl.size();) {
    const std::size_t comment = idl.find("//", at);
    out.append(idl.substr(at, comment == std::string_view::npos ? std::string_view::npos : comment - at));
    if (comment == std::string_view::npos) break;
    at = idl.find('\n', comment);
  }
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// The text between the braces of `struct <name> { ... }` in `idl`; nullopt when it has none.
std::optional<std::string_view> struct_body(std::string_view idl, std::string_view name) {
  const std::string head = "struct " + std::string(name);
  for (std::size_t at = idl.find(head); at != std::string_view::npos; at = idl.find(head, at + 1)) {
    std::size_t open = at + head.size();
    while (open < idl.size() && is_space(idl[open])) ++open;
    if (open == idl.size() || idl[open] != '{') continue;  // "struct ParameterX", or no body
    const std::size_t close = idl.find('}', open);
    if (close == std::string_view::npos) return std::nullopt;
    return idl.substr(open + 1, close - open - 1);
  }
  return std::nullopt;
}

/// Whether a struct body declares the member `name` ("... name;").
bool declares(std::string_view body, std::string_view name) {
  for (std::size_t at = body.find(name); at != std::string_view::npos; at = body.find(name, at + 1)) {
    if (at == 0 || !(is_space(body[at - 1]) || body[at - 1] == '>')) continue;
    std::size_t end = at + name.size();
    while (end < body.size() && is_space(body[end])) ++end;
    if (end < body.size() && body[end] == ';') return true;
  }
  return false;
}

template <class M>
void add_fields_absent_from(std::string_view idl, AbsentFields& absent) {
  const std::optional<std::string_view> body = struct_body(idl, detail::kTypeLabel<M>);
  if (!body) return;
  msg::for_each_field<M>([&](const auto& f) {
    using F = typename std::decay_t<decltype(f)>::Type;
    if (!declares(*body, f.name)) absent.push_back(std::string(detail::kTypeLabel<M>) + "." + f.name);
    if constexpr (detail::IsVector<F>::value) {
      using Element = typename F::value_type;
      if constexpr (msg::IsMessage<Element>::value) add_fields_absent_from<Element>(idl, absent);  // Parameter
    }
  });
}

}  // namespace

AbsentFields cdr_fields_absent_from(std::string_view idl_text) {
  const std::string idl = without_comments(idl_text);
  AbsentFields absent;
  detail::for_each_topic_type([&](const auto* t) { add_fields_absent_from<std::decay_t<decltype(*t)>>(idl, absent); });
  return absent;
}

Status cdr_upgrade(std::string_view type_name, const AbsentFields& absent, const std::uint8_t* data, std::size_t size,
                   std::vector<std::uint8_t>& out) {
  Status status = Status::error("no adaptarm type named '" + std::string(type_name) + "'");
  detail::for_each_topic_type([&](const auto* t) {
    using T = std::decay_t<decltype(*t)>;
    if (TopicTraits<T>::kTypeName != type_name) return;
    T sample;
    status = cdr_decode_without(data, size, absent, sample);
    if (status) status = cdr_encode(sample, out);
  });
  return status;
}


}  // namespace adaptarm::transport
