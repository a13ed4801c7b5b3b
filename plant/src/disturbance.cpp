#include "adaptarm/plant/disturbance.hpp"

#include "adaptarm/detail/validation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace adaptarm::plant {

namespace {

// SplitMix64 finaliser: a bijective 64-bit mix, good enough to decorrelate adjacent counters.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform in [-1, 1) from (seed, sample index, joint): the counter-based noise of the header.
double hashed_uniform(std::uint64_t seed, std::int64_t sample, Eigen::Index joint) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ static_cast<std::uint64_t>(sample));
  h = mix64(h ^ static_cast<std::uint64_t>(joint));
  const double unit = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1), 53 random bits
  return 2.0 * unit - 1.0;
}

}  // namespace

DisturbanceSet::DisturbanceSet(int dof) : dof_(dof) {
  detail::require(dof >= 1, "DisturbanceSet dof", dof, "must be >= 1");
}

void DisturbanceSet::add(DisturbanceProfile profile) {
  const std::string prefix = "disturbance '" + profile.id + "'.";
  detail::require(profile.amplitude.size() == dof_, prefix + "amplitude.size",
                  static_cast<double>(profile.amplitude.size()), "must equal the arm's dof");
  detail::require_finite(prefix + "amplitude", profile.amplitude);
  detail::require_finite(prefix + "omega", profile.omega);
  detail::require_finite(prefix + "omega_end", profile.omega_end);
  detail::require_finite(prefix + "phase", profile.phase);
  detail::require_finite(prefix + "start", profile.start);
  detail::require(!std::isnan(profile.end) && profile.end >= profile.start, prefix + "end",
                  profile.end, "must be >= start");
  if (profile.kind == DisturbanceProfile::Kind::Chirp) {
    detail::require(std::isfinite(profile.end) && profile.end > profile.start, prefix + "end",
                    profile.end, "a chirp needs a finite end > start");
  }
  detail::require_positive(prefix + "sample_period", profile.sample_period);

  if (!profile.id.empty()) remove(profile.id);
  profiles_.push_back(std::move(profile));
  cache_valid_ = false;
}

bool DisturbanceSet::remove(const std::string& id) {
  const auto it = std::find_if(profiles_.begin(), profiles_.end(),
                               [&](const DisturbanceProfile& p) { return p.id == id; });
  if (it == profiles_.end()) return false;
  profiles_.erase(it);
  cache_valid_ = false;
  return true;
}

void DisturbanceSet::clear() {
  profiles_.clear();
  cache_valid_ = false;
}

void DisturbanceSet::evaluate(double t, Eigen::VectorXd& out) const {
  if (cache_valid_ && t == cached_t_) {
    out = cached_value_;
    return;
  }
  out.resize(dof_);
  out.setZero();
  for (const DisturbanceProfile& p : profiles_) {
    if (t < p.start || t >= p.end) continue;
    switch (p.kind) {
      case DisturbanceProfile::Kind::Sine:
        out += std::sin(p.omega * t + p.phase) * p.amplitude;
        break;
      case DisturbanceProfile::Kind::Step:
        out += p.amplitude;
        break;
      case DisturbanceProfile::Kind::Chirp: {
        const double tau = t - p.start;
        const double sweep_rate = (p.omega_end - p.omega) / (p.end - p.start);  // [rad/s²]
        out += std::sin(p.phase + p.omega * tau + 0.5 * sweep_rate * tau * tau) * p.amplitude;
        break;
      }
      case DisturbanceProfile::Kind::Noise: {
        const auto sample = static_cast<std::int64_t>(std::floor(t / p.sample_period));
        for (Eigen::Index i = 0; i < dof_; ++i) {
          out[i] += p.amplitude[i] * hashed_uniform(p.seed, sample, i);
        }
        break;
      }
    }
  }
  cached_value_ = out;
  cached_t_ = t;
  cache_valid_ = true;
}

}  // namespace adaptarm::plant
