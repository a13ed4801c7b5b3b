#include "adaptarm/controller/trajectory.hpp"

#include <cmath>

#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {

Reference::Reference(int dof)
    : q(Eigen::VectorXd::Zero(dof)), qd(Eigen::VectorXd::Zero(dof)), qdd(Eigen::VectorXd::Zero(dof)) {}

namespace {
void resize_reference(Reference& out, int dof) {
  out.q.resize(dof);
  out.qd.resize(dof);
  out.qdd.resize(dof);
}
}  // namespace

SineTrajectory::SineTrajectory(Eigen::VectorXd amplitude, Eigen::VectorXd omega,
                               Eigen::VectorXd phase, Eigen::VectorXd offset)
    : amplitude_(std::move(amplitude)), omega_(std::move(omega)), phase_(std::move(phase)),
      offset_(std::move(offset)) {
  if (amplitude_.size() < 1) detail::fail("sine.amplitude.size", amplitude_.size(), "must be >= 1");
  const auto n = amplitude_.size();
  if (omega_.size() != n) detail::fail("sine.omega.size", omega_.size(), "must equal amplitude size");
  if (phase_.size() != n) detail::fail("sine.phase.size", phase_.size(), "must equal amplitude size");
  if (offset_.size() != n) detail::fail("sine.offset.size", offset_.size(), "must equal amplitude size");
  detail::require_finite("sine.amplitude", amplitude_);
  detail::require_finite("sine.omega", omega_);
  detail::require_finite("sine.phase", phase_);
  detail::require_finite("sine.offset", offset_);
}

SineTrajectory SineTrajectory::paper(int dof) {
  return SineTrajectory(Eigen::VectorXd::Constant(dof, 0.5), Eigen::VectorXd::Ones(dof),
                        Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof));
}

void SineTrajectory::evaluate(double t, Reference& out) const {
  resize_reference(out, dof());
  for (int i = 0; i < dof(); ++i) {
    const double angle = omega_[i] * t + phase_[i];
    const double sine = std::sin(angle), cosine = std::cos(angle);
    out.q[i] = offset_[i] + amplitude_[i] * sine;
    out.qd[i] = amplitude_[i] * omega_[i] * cosine;
    out.qdd[i] = -amplitude_[i] * omega_[i] * omega_[i] * sine;
  }
}

MinimumJerkTrajectory::MinimumJerkTrajectory(std::vector<Eigen::VectorXd> waypoints,
                                             std::vector<double> durations)
    : waypoints_(std::move(waypoints)), durations_(std::move(durations)) {
  if (waypoints_.size() < 2) detail::fail("minimum_jerk.waypoints.size", waypoints_.size(), "must be >= 2");
  const auto n = waypoints_.front().size();
  if (n < 1) detail::fail("minimum_jerk.waypoints[0].size", n, "must be >= 1");
  for (std::size_t k = 0; k < waypoints_.size(); ++k) {
    const std::string field = "minimum_jerk.waypoints[" + std::to_string(k) + "]";
    if (waypoints_[k].size() != n) detail::fail(field + ".size", waypoints_[k].size(), "must equal waypoints[0] size");
    detail::require_finite(field, waypoints_[k]);
  }
  if (durations_.size() != waypoints_.size() - 1)
    detail::fail("minimum_jerk.durations.size", durations_.size(), "must be waypoints.size() - 1");
  segment_start_.push_back(0.0);
  for (std::size_t k = 0; k < durations_.size(); ++k) {
    detail::require_positive("minimum_jerk.durations[" + std::to_string(k) + "]", durations_[k]);
    segment_start_.push_back(segment_start_.back() + durations_[k]);
  }
}

void MinimumJerkTrajectory::evaluate(double t, Reference& out) const {
  resize_reference(out, dof());
  if (!(t > 0)) {  // before the start (and NaN): hold the first waypoint
    out.q = waypoints_.front();
    out.qd.setZero();
    out.qdd.setZero();
    return;
  }
  if (t >= total_duration()) {
    out.q = waypoints_.back();
    out.qd.setZero();
    out.qdd.setZero();
    return;
  }
  std::size_t k = 0;
  while (t >= segment_start_[k + 1]) ++k;
  const double T = durations_[k];
  const double u = (t - segment_start_[k]) / T;
  const double u2 = u * u, u3 = u2 * u;
  const double shape = u3 * (10 - 15 * u + 6 * u2);        // 10u³ − 15u⁴ + 6u⁵
  const double shape_d = 30 * u2 * (1 - 2 * u + u2) / T;    // d/dt
  const double shape_dd = 60 * u * (1 - 3 * u + 2 * u2) / (T * T);
  const auto& start = waypoints_[k];
  const auto& end = waypoints_[k + 1];
  out.q = start + shape * (end - start);
  out.qd = shape_d * (end - start);
  out.qdd = shape_dd * (end - start);
}

}  // namespace adaptarm::controller
