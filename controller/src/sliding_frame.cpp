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

void SlidingFrame::validate(int dof, const FrameGains& gains) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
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
