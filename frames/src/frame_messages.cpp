// Classic CDR (XCDR1) little endian: 4-byte encapsulation header 00 01 00 00, then each field
// aligned to its size relative to the first body byte; a string is uint32 length (NUL included),
// the bytes and the NUL; a sequence is uint32 count and the elements.
#include "adaptarm/frames/frame_messages.hpp"

#include <cstring>

namespace adaptarm::frames {
namespace {

constexpr std::size_t kHeader = 4;

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) { out_.assign({0x00, 0x01, 0x00, 0x00}); }
  template <class S>
  void put(S value) {
    while ((out_.size() - kHeader) % sizeof(S) != 0) out_.push_back(0);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(S));
    std::memcpy(out_.data() + at, &value, sizeof(S));
  }
  void string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class S>
  bool get(S& value) {
    while ((pos_ - kHeader) % sizeof(S) != 0) ++pos_;
    if (pos_ + sizeof(S) > size_) return false;
    std::memcpy(&value, data_ + pos_, sizeof(S));
    pos_ += sizeof(S);
    return true;
  }
  bool string(std::string& s) {
    std::uint32_t length = 0;
    if (!get(length) || length == 0 || pos_ + length > size_ || data_[pos_ + length - 1] != 0) return false;
    s.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = kHeader;
};

}  // namespace

void encode_frame_transforms(std::uint64_t stamp_ns, const std::vector<FrameTransform>& transforms,
                             std::vector<std::uint8_t>& out) {
  Writer w(out);
  w.put(static_cast<std::uint32_t>(transforms.size()));
  const auto sec = static_cast<std::uint32_t>(stamp_ns / 1000000000u);
  const auto nsec = static_cast<std::uint32_t>(stamp_ns % 1000000000u);
  for (const FrameTransform& t : transforms) {
    w.put(sec);
    w.put(nsec);
    w.string(t.parent_frame);
    w.string(t.child_frame);
    for (double v : {t.translation.x(), t.translation.y(), t.translation.z()}) w.put(v);
    for (double v : {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()}) w.put(v);
  }
}

bool decode_frame_transforms(const std::uint8_t* data, std::size_t size, std::uint64_t& stamp_ns,
                             std::vector<FrameTransform>& out) {
  if (size < kHeader || data[0] != 0x00 || data[1] != 0x01) return false;
  Reader r(data, size);
  std::uint32_t count = 0;
  if (!r.get(count) || count > size) return false;  // each transform takes far more than a byte
  out.resize(count);
  stamp_ns = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    FrameTransform& t = out[i];
    std::uint32_t sec = 0, nsec = 0;
    double v[7];
    if (!r.get(sec) || !r.get(nsec) || !r.string(t.parent_frame) || !r.string(t.child_frame)) return false;
    for (double& x : v) {
      if (!r.get(x)) return false;
    }
    if (i == 0) stamp_ns = static_cast<std::uint64_t>(sec) * 1000000000u + nsec;
    t.translation = {v[0], v[1], v[2]};
    t.rotation = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);
  }
  return true;
}

void encode_robot_description(const std::string& urdf, std::vector<std::uint8_t>& out) {
  Writer w(out);
  w.string(urdf);
}

}  // namespace adaptarm::frames
