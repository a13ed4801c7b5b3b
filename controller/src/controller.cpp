#include "adaptarm/controller/controller.hpp"
#include <algorithm>

#include <chrono>
#include <cmath>
#include <type_traits>

#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::Ok: return "ok";
    case StepStatus::WrongSize: return "wrong-size state or reference";
    case StepStatus::NonFiniteState: return "non-finite joint state";
    case StepStatus::NonFiniteReference: return "non-finite reference";
    case StepStatus::BadTimeStep: return "bad time or time step";
    case StepStatus::NonFiniteEstimate: return "non-finite estimate (diverged adaptation)";
  }
  return "unknown";
}

namespace {
std::unique_ptr<Estimator> checked(std::unique_ptr<Estimator> estimator, int dof) {
  if (!estimator) detail::fail("estimator", "null", "must not be null");
  if (estimator->dof() != dof) detail::fail("estimator.dof", estimator->dof(), "must equal dof " + std::to_string(dof));
  return estimator;
}
}  // namespace

Controller::Controller(int dof, const FrameConfig& frame, std::unique_ptr<Estimator> estimator,
                       std::shared_ptr<const plant::ArmModel> nominal_model)
    : frame_(dof, make_frame_gains(frame, dof)), estimator_(checked(std::move(estimator), dof)),
      nominal_gravity_(Eigen::VectorXd::Zero(dof)), signals_(dof), start_blend_(dof),
      f_hat_(Eigen::VectorXd::Zero(dof)), robust_(Eigen::VectorXd::Zero(dof)),
      tau_(Eigen::VectorXd::Zero(dof)), mass_(Eigen::MatrixXd::Identity(dof, dof)),
      mass_times_s_(Eigen::VectorXd::Zero(dof)),
      parameters_("controller " + std::string(estimator_->type()), dof) {
  if (frame.gravity_feedforward && !nominal_model)
    detail::fail("frame.gravity_feedforward", "true", "needs the arm's nominal model (its G(q) is added to f̂ at every step)");
  if (frame.start_blend > 0 || frame.gravity_feedforward) {  // both read the nominal G
    if (!nominal_model) detail::fail("frame.start_blend", frame.start_blend, "> 0 needs the arm's nominal model (it seeds G(q(0)))");
    if (nominal_model->dof() != dof)
      detail::fail("nominal_model.dof", nominal_model->dof(), "must equal dof " + std::to_string(dof));
    nominal_data_.emplace(nominal_model->make_data());
    nominal_model_ = std::move(nominal_model);
    nominal_gravity_jacobian_ = Eigen::MatrixXd::Zero(dof, dof);
    gravity_probe_q_ = gravity_probe_plus_ = gravity_probe_minus_ = Eigen::VectorXd::Zero(dof);
  }
  // computed torque's f̂ holds the model's G already: the feed-forward would count it twice.
  gravity_feedforward_ = frame.gravity_feedforward && !estimator_->estimate_holds_model_gravity();
  seed_gravity_ = frame.start_blend > 0 && !frame.gravity_feedforward;
  declare_parameters();
  reset();
}

void Controller::reset() {
  estimator_->reset();
  start_blend_.reset();
  const int n = dof();
  telemetry_ = Telemetry{};
  telemetry_.e = telemetry_.s = telemetry_.f_hat = telemetry_.robust = telemetry_.tau =
      Eigen::VectorXd::Zero(n);
  telemetry_.weight_norms.assign(estimator_->weight_set_count(), 0.0);
  telemetry_.lyapunov_uses_model = lyapunov_model_ != nullptr;
}

void Controller::set_lyapunov_model(std::shared_ptr<const plant::ArmModel> model) {
  if (model && model->dof() != dof())
    detail::fail("lyapunov_model.dof", model->dof(), "must equal dof " + std::to_string(dof()));
  lyapunov_data_.reset();
  if (model) lyapunov_data_.emplace(model->make_data());
  lyapunov_model_ = std::move(model);
  telemetry_.lyapunov_uses_model = lyapunov_model_ != nullptr;
  if (!lyapunov_model_) mass_.setIdentity();
}

StepStatus Controller::check_inputs(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                    const Reference& ref, double dt) const {
  const Eigen::Index n = dof();
  if (q.size() != n || qd.size() != n || ref.q.size() != n || ref.qd.size() != n ||
      ref.qdd.size() != n)
    return StepStatus::WrongSize;
  if (!q.allFinite() || !qd.allFinite()) return StepStatus::NonFiniteState;
  if (!ref.q.allFinite() || !ref.qd.allFinite() || !ref.qdd.allFinite())
    return StepStatus::NonFiniteReference;
  if (!std::isfinite(t) || !std::isfinite(dt) || !(dt > 0)) return StepStatus::BadTimeStep;
  return StepStatus::Ok;
}

// ∂G/∂q of the nominal model by central differences (once, at the start): G is smooth, and a
// step of 1e-5 rad leaves truncation and rounding both ≈ 1e-10 of G.
void Controller::nominal_gravity_slope(const Eigen::VectorXd& q) {
  constexpr double kStep = 1e-5;
  gravity_probe_q_ = q;
  for (int a = 0; a < dof(); ++a) {
    gravity_probe_q_[a] = q[a] + kStep;
    nominal_model_->gravity(*nominal_data_, gravity_probe_q_, gravity_probe_plus_);
    gravity_probe_q_[a] = q[a] - kStep;
    nominal_model_->gravity(*nominal_data_, gravity_probe_q_, gravity_probe_minus_);
    gravity_probe_q_[a] = q[a];
    nominal_gravity_jacobian_.col(a) = (gravity_probe_plus_ - gravity_probe_minus_) / (2 * kStep);
  }
}

StepStatus Controller::step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                            const Reference& ref, double dt, Eigen::VectorXd& tau) {
  const auto start = std::chrono::steady_clock::now();
  telemetry_.status = check_inputs(t, q, qd, ref, dt);
  if (telemetry_.status != StepStatus::Ok) return telemetry_.status;

  signals_.q = q;
  signals_.qd = qd;
  signals_.q_d = ref.q;
  signals_.qd_d = ref.qd;
  signals_.qdd_d = ref.qdd;
  start_blend_.apply(t, frame_.gains().start_blend, signals_);
  frame_.compute_errors(signals_);
  estimator_->estimate(signals_, f_hat_);
  if (gravity_feedforward_) {  // f̂ = G_nom(q) + the networks' residual
    nominal_model_->gravity(*nominal_data_, q, nominal_gravity_);
    f_hat_ += nominal_gravity_;
  } else if (telemetry_.steps == 0 && seed_gravity_) {  // frame.start_blend: Ŵ(0) holds G(q(0))
    nominal_model_->gravity(*nominal_data_, q, nominal_gravity_);
    nominal_gravity_slope(q);
    estimator_->seed_gravity(nominal_gravity_, nominal_gravity_jacobian_);
    estimator_->estimate(signals_, f_hat_);
  }
  if (!f_hat_.allFinite()) return telemetry_.status = StepStatus::NonFiniteEstimate;
  frame_.compute_torque(signals_, f_hat_, robust_, tau_);
  tau = tau_;
  frame_.adaptation_signal(signals_, tau_);
  if (!frozen_) estimator_->adapt(signals_, dt);

  telemetry_.steps += 1;
  telemetry_.time = t;
  telemetry_.e = signals_.e;
  telemetry_.s = signals_.s;
  telemetry_.f_hat = f_hat_;
  telemetry_.robust = robust_;
  telemetry_.tau = tau_;
  if (lyapunov_model_) {
    lyapunov_model_->mass_matrix(*lyapunov_data_, q, mass_);
    mass_times_s_.noalias() = mass_ * signals_.s;
    telemetry_.lyapunov_tracking = 0.5 * signals_.s.dot(mass_times_s_);
  } else {
    telemetry_.lyapunov_tracking = 0.5 * signals_.s.dot(signals_.s);  // M = I
  }
  telemetry_.lyapunov_weights = estimator_->weight_telemetry(telemetry_.weight_norms.data());
  telemetry_.lyapunov = telemetry_.lyapunov_tracking + telemetry_.lyapunov_weights;
  telemetry_.model_norms = estimator_->model_norms();
  telemetry_.compute_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::steady_clock::now() - start).count();
  return StepStatus::Ok;
}

// ---------------------------------------------------------------------------------------------
template <typename T>
void Controller::set_gain(T FrameGains::*which, const T& value) {
  FrameGains gains = frame_.gains();
  gains.*which = value;
  frame_.set_gains(std::move(gains));  // the registry checked the value: cannot throw
}

void Controller::declare_parameters() {
  visit_frame_parameters<FrameGains>([this](const common::ParameterSpec& spec, auto which) {
    using Value = std::decay_t<decltype(FrameGains{}.*which)>;
    if constexpr (std::is_same_v<Value, bool>) {
      // gravity_feedforward, the table's one flag, is chosen at construction (not live).
    } else if constexpr (std::is_same_v<Value, double>) {
      parameters_.add_number(spec.name, spec.constraint, spec.units, [this, which] { return frame_.gains().*which; },
                             [this, which](double v) { set_gain(which, v); });
    } else {
      parameters_.add_per_joint(spec.name, spec.constraint, spec.units, [this, which] { return frame_.gains().*which; },
                                [this, which](const Eigen::VectorXd& v) { set_gain(which, v); });
    }
  });
  parameters_.add_flag("freeze_adaptation", frozen_).add_trigger("reset_weights", [this] { estimator_->reset(); });
  estimator_->declare_parameters(parameters_);
}

// ---------------------------------------------------------------------------------------------
std::unique_ptr<Estimator> make_estimator(const ControllerConfig& config, int dof,
                                          std::shared_ptr<const plant::ArmModel> model,
                                          const plant::FrictionModel* friction) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
  const std::string& type = config.type;
  if (config.arm.known() && config.arm.dof() != dof)
    detail::fail("arm.dof", config.arm.dof(), "must equal dof " + std::to_string(dof));
  if (type == "rbf_smc") return std::make_unique<RbfStructured>(dof, config.rbf_structured, config.arm);
  if (type == "rbf_global") return std::make_unique<RbfGlobal>(dof, config.rbf_global, config.arm);
  if (type == "adaptive_fuzzy") return std::make_unique<AdaptiveFuzzy>(dof, config.fuzzy, config.arm);
  if (type == "wavelet") return std::make_unique<WaveletNetwork>(dof, config.wavelet, config.arm);
  if (type == "pd_robust") return std::make_unique<NoEstimate>(dof);
  if (type == "computed_torque") {
    if (!model) detail::fail("model", "null", "computed_torque needs the arm model");
    if (!friction) detail::fail("friction", "null", "computed_torque needs the friction model");
    if (model->dof() != dof) detail::fail("model.dof", model->dof(), "must equal dof " + std::to_string(dof));
    return std::make_unique<ExactModel>(std::move(model), *friction);
  }
  detail::fail("type", type,
               "must be one of rbf_smc, rbf_global, adaptive_fuzzy, wavelet, pd_robust, computed_torque");
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, int dof,
                                            std::shared_ptr<const plant::ArmModel> model,
                                            const plant::FrictionModel* friction) {
  std::unique_ptr<Estimator> estimator = make_estimator(config, dof, model, friction);
  return std::make_unique<Controller>(dof, config.frame, std::move(estimator), std::move(model));
}

}  // namespace adaptarm::controller
