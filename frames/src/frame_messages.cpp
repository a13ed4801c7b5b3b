// Foxglove's FrameTransforms and robot description in XCDR1 little endian (adaptarm/detail/xcdr1.hpp).
#include "adaptarm/frames/frame_messages.hpp"

#include "adaptarm/detail/xcdr1.hpp"

namespace adaptarm::frames {
namespace {
using adaptarm::detail::xcdr1::Reader;
using adaptarm::detail::xcdr1::Writer;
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
  if (!adaptarm::detail::xcdr1::little_endian_cdr(data, size)) return false;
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
