#pragma once
/// @file
/// External joint torque disturbance T_d(t) [N·m] as a sum of profiles, each active on
/// [start, end). T_d is a pure function of t: noise comes from a counter-based hash of
/// (seed, floor(t / sample_period), joint), so its value never depends on call order.
/// Per joint i, with amplitude A_i:
///   - Sine:  A_i sin(ω t + φ)  (absolute t, so the paper's 0.5 sin t is {A = 0.5, ω = 1})
///   - Step:  A_i
///   - Chirp: A_i sin(φ + ω τ + ½ (ω_end − ω)/(end − start) τ²), τ = t − start (linear sweep
///            from ω to ω_end over the window; needs a finite end)
///   - Noise: A_i u, u uniform in [−1, 1), held over each sample_period (bounded, as the
///            paper's Property 4 assumes)

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace adaptarm::plant {

struct DisturbanceProfile {
  enum class Kind { Sine, Step, Chirp, Noise };
  Kind kind = Kind::Sine;
  std::string id;             ///< name used by remove(); a profile with the same id is replaced
  Eigen::VectorXd amplitude;  ///< per joint [N·m], size dof
  double omega = 1;           ///< angular frequency [rad/s] (Sine; Chirp start)
  double omega_end = 1;       ///< Chirp final angular frequency [rad/s]
  double phase = 0;           ///< [rad] (Sine, Chirp)
  double start = 0;           ///< window start [s]
  double end = std::numeric_limits<double>::infinity();  ///< window end (exclusive) [s]
  double sample_period = 1e-3;  ///< Noise hold period [s], > 0
  std::uint64_t seed = 0;       ///< Noise seed
};

class DisturbanceSet {
 public:
  /// An empty set for an arm of `dof` joints (T_d = 0). Throws std::invalid_argument if dof < 1.
  explicit DisturbanceSet(int dof);

  /// Adds `profile`, replacing one with the same non-empty id. Throws std::invalid_argument
  /// naming the field on a wrong amplitude size, non-finite values, end < start, a Chirp
  /// without a finite end, or sample_period ≤ 0.
  void add(DisturbanceProfile profile);
  /// Removes the profile `id`; false if there was none.
  bool remove(const std::string& id);
  void clear();

  /// out = Σ of the profiles active at t, resized to dof. No allocation once out is sized.
  void evaluate(double t, Eigen::VectorXd& out) const;

  int dof() const { return dof_; }
  const std::vector<DisturbanceProfile>& profiles() const { return profiles_; }

 private:
  int dof_;
  std::vector<DisturbanceProfile> profiles_;
  // The last evaluation: RK4 asks for the same t twice per sub-step (the two midpoint stages,
  // and one sub-step's end is the next one's start). Reset by every change of profiles_.
  mutable double cached_t_ = 0;
  mutable bool cache_valid_ = false;
  mutable Eigen::VectorXd cached_value_;
};

}  // namespace adaptarm::plant
