#pragma once
// Internal: the XCDR1 writer and reader over a message's describe() list (message_fields.hpp),
// shared by cdr.cpp (today's layout, the per-step path) and cdr_layout.cpp (bytes of an older
// writer, which may lack fields). Classic CDR rules: primitives aligned to their size (8 for
// 64-bit types) relative to the first byte after the encapsulation header; sequence = uint32
// length + elements; string = uint32 length including the NUL + chars + NUL; bool = 1 byte;
// enum = uint32.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>

#include "adaptarm/transport/cdr.hpp"
#include "message_fields.hpp"

/// X(Type) for every struct of messages.hpp the codec is instantiated for (both translation units).
#define ADAPTARM_FOR_EACH_CDR_TYPE(X) \
  X(JointState) X(JointCommand) X(ControllerStatus) X(PlantTruth) X(ParamRequest) X(Parameter) X(ParamEvent) X(Disturbance) X(Event)

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the CDR codec copies native little-endian values");

// Unnamed: each of the two translation units keeps its own internal copy, which the compiler
// inlines into the per-step path as freely as when this was private to cdr.cpp (external
// linkage here cost the JointState encode + decode ~4 % more instructions).
namespace adaptarm::transport {
namespace {

inline constexpr std::uint8_t kHeader[kEncapsulationHeaderSize] = {0x00, 0x01, 0x00, 0x00};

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
  FieldPath(const char* type_label, const AbsentFields* absent) : type_label_(type_label), absent_(absent) {}

  void fail(const char* name, const std::string& why) {
    if (!ok_) return;
    ok_ = false;
    error_ = std::string(type_label_) + "." + path_ + name + ": " + why;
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
  // The path is built only inside nested elements and on an error: a per-sample string of the
  // type's name ("ControllerStatus.", past the small-string buffer) allocated on every sample.
  const char* type_label_;
  std::string path_;  // "parameters[3]." while inside a nested element
  std::string error_;
  const AbsentFields* absent_;  // nullptr: the bytes have every field of today's types
};

/// kMaySkip: whether some fields may be absent (bytes of an older writer); false keeps the
/// per-step path free of the per-field check.
template <bool MaySkip>
class CdrWriter : public FieldPath {
 public:
  static constexpr bool kMaySkip = MaySkip;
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

template <bool MaySkip>
class CdrReader : public FieldPath {
 public:
  static constexpr bool kMaySkip = MaySkip;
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
    // An IDL string holds no NUL: the writer refuses one, so the reader does too (what decodes
    // can be recorded and re-sent).
    if (const void* nul = std::memchr(data_ + pos_, 0, length - 1)) {
      return fail(name, "contains a NUL character at " +
                            std::to_string(static_cast<const std::uint8_t*>(nul) - (data_ + pos_)) + " of " +
                            std::to_string(length - 1));
    }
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

}  // namespace
}  // namespace adaptarm::transport
