// XCDR1 little-endian codec. Classic CDR rules: primitives aligned to their size (8 for 64-bit
// types) relative to the first byte after the encapsulation header; sequence = uint32 length +
// elements; string = uint32 length including the NUL + chars + NUL; bool = 1 byte; enum = uint32.

#include "adaptarm/transport/cdr.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>

#include "adaptarm/transport/ros2_joint_state.hpp"
#include "message_fields.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the CDR codec copies native little-endian values");

namespace adaptarm::transport {
namespace {

constexpr std::uint8_t kHeader[kEncapsulationHeaderSize] = {0x00, 0x01, 0x00, 0x00};

/// What the writer and the reader share: the dotted path of the field being visited, and the
/// first error, named by that path ("ParamEvent.parameters[3].name: ...").
class FieldPath {
 public:
  Status status() const { return ok_ ? Status::success() : Status::error(error_); }
  /// Whether the bytes (written by an older build) lack field `name` of struct `type`.
  bool skips(const char* type, const char* name) const {
    if (absent_ == nullptr || absent_->empty()) return false;
    const std::string qualified = std::string(type) + "." + name;
    return std::find(absent_->begin(), absent_->end(), qualified) != absent_->end();
  }

 protected:
  FieldPath(const char* type_label, const AbsentFields* absent) : path_(std::string(type_label) + "."), absent_(absent) {}

  void fail(const char* name, const std::string& why) {
    if (!ok_) return;
    ok_ = false;
    error_ = path_ + name + ": " + why;
  }
  /// Visits each element of a sequence of structs with `visitor`, inside "name[i]." of the path.
  template <class V, class Sequence>  // std::vector<S>, const or not
  void visit_elements(V& visitor, const char* name, Sequence& elements) {
    const std::size_t outer = path_.size();
    for (std::size_t i = 0; i < elements.size() && ok_; ++i) {
      path_ += std::string(name) + "[" + std::to_string(i) + "].";
      detail::visit_fields(elements[i], visitor);
      if (ok_) path_.resize(outer);
    }
  }

  bool ok_ = true;

 private:
  std::string path_;  // "ParamEvent.parameters[3]." while inside a nested element
  std::string error_;
  const AbsentFields* absent_;  // nullptr: the bytes have every field of today's types
};

class CdrWriter : public FieldPath {
 public:
  CdrWriter(const char* type_label, std::vector<std::uint8_t>& out, const AbsentFields* absent = nullptr)
      : FieldPath(type_label, absent), out_(out) {
    out_.assign(std::begin(kHeader), std::end(kHeader));
  }

  template <class S>
  void scalar(const char*, const S& value) {
    if constexpr (std::is_same_v<S, bool>) {
      out_.push_back(value ? 1 : 0);
    } else {
      put(value);
    }
  }
  template <class E>
  void enumeration(const char* name, const E& value, std::uint32_t count) {
    const auto ordinal = static_cast<std::uint32_t>(value);
    if (ordinal >= count) {
      fail(name, "value " + std::to_string(ordinal) + " out of range (" + std::to_string(count) +
                     " enumerators)");
      return;
    }
    put(ordinal);
  }
  void string(const char* name, const std::string& value, std::size_t bound) {
    if (value.size() > bound) {
      fail(name, "length " + std::to_string(value.size()) + " exceeds bound " + std::to_string(bound));
      return;
    }
    if (value.find('\0') != std::string::npos) {
      fail(name, "contains a NUL character");
      return;
    }
    put(static_cast<std::uint32_t>(value.size() + 1));
    out_.insert(out_.end(), value.begin(), value.end());
    out_.push_back(0);
  }
  void sequence(const char* name, const std::vector<double>& values, std::size_t bound) {
    if (!check_length(name, values.size(), bound)) return;
    put(static_cast<std::uint32_t>(values.size()));
    if (values.empty()) return;
    align(sizeof(double));
    const std::size_t at = out_.size();
    out_.resize(at + values.size() * sizeof(double));
    std::memcpy(out_.data() + at, values.data(), values.size() * sizeof(double));
  }
  template <class S>
  void sequence(const char* name, const std::vector<S>& elements, std::size_t bound) {
    if (!check_length(name, elements.size(), bound)) return;
    put(static_cast<std::uint32_t>(elements.size()));
    visit_elements(*this, name, elements);
  }

 private:
  template <class S>
  void put(const S& value) {
    if (!ok_) return;
    align(sizeof(S));
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(S));
    std::memcpy(out_.data() + at, &value, sizeof(S));
  }
  void align(std::size_t n) {
    while ((out_.size() - kEncapsulationHeaderSize) % n != 0) out_.push_back(0);
  }
  bool check_length(const char* name, std::size_t length, std::size_t bound) {
    if (!ok_) return false;
    if (length <= bound) return true;
    fail(name, "length " + std::to_string(length) + " exceeds bound " + std::to_string(bound));
    return false;
  }

  std::vector<std::uint8_t>& out_;
};

class CdrReader : public FieldPath {
 public:
  CdrReader(const char* type_label, const std::uint8_t* data, std::size_t size, const AbsentFields* absent = nullptr)
      : FieldPath(type_label, absent), data_(data), size_(size) {
    if (size < kEncapsulationHeaderSize) {
      fail("encapsulation", "need 4 header bytes, got " + std::to_string(size));
    } else if (data[0] != kHeader[0] || data[1] != kHeader[1]) {
      char found[8];
      std::snprintf(found, sizeof found, "%02x %02x", data[0], data[1]);
      fail("encapsulation", std::string("header ") + found + " is not CDR_LE (00 01)");
    }
    pos_ = kEncapsulationHeaderSize;
  }

  template <class S>
  void scalar(const char* name, S& value) {
    if constexpr (std::is_same_v<S, bool>) {
      std::uint8_t byte = 0;
      if (!get(name, byte)) return;
      if (byte > 1) return fail(name, "boolean byte " + std::to_string(byte) + " is not 0 or 1");
      value = byte == 1;
    } else {
      get(name, value);
    }
  }
  template <class E>
  void enumeration(const char* name, E& value, std::uint32_t count) {
    std::uint32_t ordinal = 0;
    if (!get(name, ordinal)) return;
    if (ordinal >= count) {
      return fail(name, "value " + std::to_string(ordinal) + " out of range (" +
                            std::to_string(count) + " enumerators)");
    }
    value = static_cast<E>(ordinal);
  }
  void string(const char* name, std::string& value, std::size_t bound) {
    std::uint32_t length = 0;  // includes the terminating NUL
    if (!get(name, length)) return;
    if (length == 0) {  // tolerated: some writers encode "" as length 0
      value.clear();
      return;
    }
    if (length - 1 > bound) {
      return fail(name, "length " + std::to_string(length - 1) + " exceeds bound " +
                            std::to_string(bound));
    }
    if (!have(name, length)) return;
    if (data_[pos_ + length - 1] != 0) return fail(name, "string is not NUL-terminated");
    value.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
  }
  void sequence(const char* name, std::vector<double>& values, std::size_t bound) {
    std::uint32_t length = 0;
    if (!get_length(name, length, bound)) return;
    values.resize(length);
    if (length == 0) return;
    if (!align(name, sizeof(double)) || !have(name, length * sizeof(double))) return;
    std::memcpy(values.data(), data_ + pos_, length * sizeof(double));
    pos_ += length * sizeof(double);
  }
  template <class S>
  void sequence(const char* name, std::vector<S>& elements, std::size_t bound) {
    std::uint32_t length = 0;
    if (!get_length(name, length, bound)) return;
    elements.resize(length);
    visit_elements(*this, name, elements);
  }

 private:
  template <class S>
  bool get(const char* name, S& value) {
    if (!ok_ || !align(name, sizeof(S)) || !have(name, sizeof(S))) return false;
    std::memcpy(&value, data_ + pos_, sizeof(S));
    pos_ += sizeof(S);
    return true;
  }
  bool get_length(const char* name, std::uint32_t& length, std::size_t bound) {
    if (!get(name, length)) return false;
    if (length <= bound) return true;
    fail(name, "length " + std::to_string(length) + " exceeds bound " + std::to_string(bound));
    return false;
  }
  bool align(const char* name, std::size_t n) {
    const std::size_t misalignment = (pos_ - kEncapsulationHeaderSize) % n;
    return misalignment == 0 || skip(name, n - misalignment);
  }
  bool skip(const char* name, std::size_t n) {
    if (!have(name, n)) return false;
    pos_ += n;
    return true;
  }
  bool have(const char* name, std::size_t n) {
    if (!ok_) return false;
    if (size_ - pos_ >= n) return true;
    fail(name, "truncated at byte " + std::to_string(pos_) + " (need " + std::to_string(n) +
                   " bytes, " + std::to_string(size_ - pos_) + " left)");
    return false;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Fills every sequence and string to its bound: the largest sample of a type.
struct MaxSampleFiller {
  bool skips(const char*, const char*) const { return false; }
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
  CdrWriter writer(detail::kTypeLabel<T>, out);
  detail::visit_fields(msg, writer);
  return writer.status();
}

template <class T>
Status cdr_decode(const std::uint8_t* data, std::size_t size, T& out) {
  CdrReader reader(detail::kTypeLabel<T>, data, size);
  detail::visit_fields(out, reader);
  return reader.status();
}

template <class T>
Status cdr_decode_without(const std::uint8_t* data, std::size_t size, const AbsentFields& absent, T& out) {
  CdrReader reader(detail::kTypeLabel<T>, data, size, &absent);
  detail::visit_fields(out, reader);
  return reader.status();
}

template <class T>
Status cdr_encode_without(const T& msg, const AbsentFields& absent, std::vector<std::uint8_t>& out) {
  CdrWriter writer(detail::kTypeLabel<T>, out, &absent);
  detail::visit_fields(msg, writer);
  return writer.status();
}

#define ADAPTARM_CDR_INSTANTIATE(Type)                                                                          \
  template Status cdr_encode<msg::Type>(const msg::Type&, std::vector<std::uint8_t>&);                         \
  template Status cdr_decode<msg::Type>(const std::uint8_t*, std::size_t, msg::Type&);                         \
  template Status cdr_decode_without<msg::Type>(const std::uint8_t*, std::size_t, const AbsentFields&, msg::Type&); \
  template Status cdr_encode_without<msg::Type>(const msg::Type&, const AbsentFields&, std::vector<std::uint8_t>&);
ADAPTARM_CDR_INSTANTIATE(JointState)
ADAPTARM_CDR_INSTANTIATE(JointCommand)
ADAPTARM_CDR_INSTANTIATE(ControllerStatus)
ADAPTARM_CDR_INSTANTIATE(PlantTruth)
ADAPTARM_CDR_INSTANTIATE(ParamRequest)
ADAPTARM_CDR_INSTANTIATE(Parameter)
ADAPTARM_CDR_INSTANTIATE(ParamEvent)
ADAPTARM_CDR_INSTANTIATE(Disturbance)
ADAPTARM_CDR_INSTANTIATE(Event)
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
