#include "adaptarm/controller/sliding_frame.hpp"

#include <algorithm>
#include <cmath>

#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {

FrameSignals::FrameSignals(int dof)
    : q(Eigen::VectorXd::Zero(dof)), qd(Eigen::VectorXd::Zero(dof)),
      q_d(Eigen::VectorXd::Zero(dof)), qd_d(Eigen::VectorXd::Zero(dof)),
      qdd_d(Eigen::VectorXd::Zero(dof)), e(Eigen::VectorXd::Zero(dof)),
      ed(Eigen::VectorXd::Zero(dof)), s(Eigen::VectorXd::Zero(dof)),
      qd_r(Eigen::VectorXd::Zero(dof)), qdd_r(Eigen::VectorXd::Zero(dof)),
      s_adapt(Eigen::VectorXd::Zero(dof)) {}

StartBlend::StartBlend(int dof) : dq_(Eigen::VectorXd::Zero(dof)), dqd_(Eigen::VectorXd::Zero(dof)) {}

void StartBlend::apply(double t, double duration, FrameSignals& signals) {
  if (!(duration > 0)) return;
  if (!captured_) {
    captured_ = true;
    start_time_ = t;
    dq_ = signals.q - signals.q_d;
    dqd_ = signals.qd - signals.qd_d;
  }
  const double tau = (t - start_time_) / duration;
  if (tau >= 1 || tau < 0) return;
  const double t2 = tau * tau, t3 = t2 * tau;
  // h₀, h₁ and their derivatives in τ; d/dt = (1/T_b) d/dτ.
  const double h0 = 1 - t3 * (10 - 15 * tau + 6 * t2);
  const double h0_d = -30 * t2 * (1 - tau) * (1 - tau);
  const double h0_dd = -60 * tau * (1 - tau) * (1 - 2 * tau);
  const double h1 = tau - t3 * (6 - 8 * tau + 3 * t2);
  const double h1_d = 1 - t2 * (18 - 32 * tau + 15 * t2);
  const double h1_dd = -12 * tau * (3 - 8 * tau + 5 * t2);
  const double inv_t = 1 / duration;
  signals.q_d += h0 * dq_ + (duration * h1) * dqd_;
  signals.qd_d += (h0_d * inv_t) * dq_ + h1_d * dqd_;
  signals.qdd_d += (h0_dd * inv_t * inv_t) * dq_ + (h1_dd * inv_t) * dqd_;
}

void SlidingFrame::validate(int dof, const FrameGains& gains) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
  if (!(gains.start_blend >= 0) || !std::isfinite(gains.start_blend))
    detail::fail("frame.start_blend", gains.start_blend, "must be finite and >= 0");
  visit_frame_parameters<FrameGains>(
      [&](const common::ParameterSpec& spec, auto member) { common::require_valid(spec, "frame.", gains.*member, dof); });
}

SlidingFrame::SlidingFrame(int dof, FrameGains gains) : dof_(dof) {
  validate(dof, gains);
  gains_ = std::move(gains);
}

void SlidingFrame::set_gains(FrameGains gains) {
  validate(dof_, gains);
  gains_ = std::move(gains);
}

void SlidingFrame::compute_errors(FrameSignals& out) const {
  out.e = out.q_d - out.q;
  out.ed = out.qd_d - out.qd;
  out.s = out.ed + gains_.lambda.cwiseProduct(out.e);
  out.qd_r = out.qd_d + gains_.lambda.cwiseProduct(out.e);
  out.qdd_r = out.qdd_d + gains_.lambda.cwiseProduct(out.ed);
}

double SlidingFrame::switching(double s) const {
  switch (gains_.boundary_layer) {
    case BoundaryLayer::Sign: return static_cast<double>((s > 0) - (s < 0));
    case BoundaryLayer::Saturation: return std::clamp(s / gains_.phi, -1.0, 1.0);
    case BoundaryLayer::Tanh: return std::tanh(s / gains_.phi);
  }
  return 0;
}

void SlidingFrame::compute_torque(const FrameSignals& signals, const Eigen::VectorXd& f_hat,
                                  Eigen::VectorXd& robust, Eigen::VectorXd& tau) const {
  for (int i = 0; i < dof_; ++i) {
    robust[i] = gains_.Ks[i] * switching(signals.s[i]);
    const double limit = gains_.effort_limit[i];
    tau[i] = std::clamp(f_hat[i] + gains_.K[i] * signals.s[i] + robust[i], -limit, limit);
  }
}

void SlidingFrame::adaptation_signal(FrameSignals& signals, const Eigen::VectorXd& tau) const {
  for (int i = 0; i < dof_; ++i) {
    const double s = signals.s[i];
    const bool saturated = std::abs(tau[i]) >= gains_.effort_limit[i];
    if (saturated && s * tau[i] > 0) {
      signals.s_adapt[i] = 0;
    } else if (gains_.dead_zone) {  // s_Δ = s − φ sat(s/φ)
      signals.s_adapt[i] = s - gains_.phi * std::clamp(s / gains_.phi, -1.0, 1.0);
    } else {
      signals.s_adapt[i] = s;
    }
  }
}

}  // namespace adaptarm::controller
