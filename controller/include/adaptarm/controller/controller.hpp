#pragma once
/// @file
/// Controller = SlidingFrame + Estimator: τ = f̂ + K s + K_s ⊙ sw(s), clamped (SPEC §2, §11).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/controller/config.hpp"
#include "adaptarm/controller/estimator.hpp"
#include "adaptarm/controller/sliding_frame.hpp"
#include "adaptarm/controller/trajectory.hpp"
#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/friction.hpp"

namespace adaptarm::controller {

/// Outcome of one step. Anything but Ok: τ was not written and nothing adapted.
enum class StepStatus {
  Ok,
  WrongSize,           ///< q, q̇ or a reference vector is not of size n
  NonFiniteState,      ///< NaN/Inf in q or q̇
  NonFiniteReference,  ///< NaN/Inf in q_d, q̇_d or q̈_d
  BadTimeStep,         ///< dt not finite and > 0, or t not finite
  NonFiniteEstimate,   ///< the estimator produced NaN/Inf (diverged weights)
};
std::string_view to_string(StepStatus status);

/// Everything a step exposes (SPEC §2.2). Vectors are of size n; written by every Ok step.
struct Telemetry {
  StepStatus status = StepStatus::Ok;  ///< of the last step
  std::uint64_t steps = 0;             ///< Ok steps since construction / reset()
  double time = 0;                     ///< t of the last Ok step [s]
  Eigen::VectorXd e, s;                ///< tracking error [rad], sliding variable [rad/s]
  Eigen::VectorXd f_hat;               ///< f̂ [N·m] (with frame.gravity_feedforward, G_nom(q) included)
  Eigen::VectorXd robust;              ///< K_s ⊙ sw(s) [N·m]
  Eigen::VectorXd tau;                 ///< the clamped command [N·m]
  /// V = ½ sᵀ M s + ½ Σ ‖W*_i − Ŵ_i‖²_F/Φ_i (paper eq 20, centre/width terms omitted: their
  /// ideal values are unknown). M is M(q) of the diagnostic model if set, else the identity.
  double lyapunov = 0;
  double lyapunov_tracking = 0;        ///< ½ sᵀ M s
  double lyapunov_weights = 0;         ///< ½ Σ ‖W̃_i‖²_F/Φ_i, after this step's adaptation
  bool lyapunov_uses_model = false;
  std::vector<double> weight_norms;    ///< ‖Ŵ_i‖_F, index as Estimator::weight_set(i)
  ModelNorms model_norms;
  std::int64_t compute_time_ns = 0;    ///< steady_clock time of the step (measurement only)
};

class Controller {
 public:
  /// Throws std::invalid_argument if `estimator` is null, of another dof, or a gain is bad, or
  /// frame.start_blend > 0 or frame.gravity_feedforward without `nominal_model` (the arm's model
  /// whose G(q(0)) the first step's weights hold, or whose G(q) every step adds to f̂; shared, of
  /// dof n). With the feed-forward the weights are not seeded: they learn the residual f − G.
  Controller(int dof, const FrameConfig& frame, std::unique_ptr<Estimator> estimator,
             std::shared_ptr<const plant::ArmModel> nominal_model = nullptr);
  // The parameter registry is bound to this controller.
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  int dof() const { return frame_.dof(); }

  /// One control step at time t [s] with period dt [s]: checks sizes and finiteness, computes
  /// τ (size n) into `tau`, then adapts (unless frozen). On any error returns the status and
  /// leaves `tau`, the weights and the telemetry vectors untouched. Allocation-free when
  /// `tau` has size n.
  StepStatus step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                  const Reference& ref, double dt, Eigen::VectorXd& tau);

  const Telemetry& telemetry() const { return telemetry_; }
  /// Estimator back to its initial state, telemetry cleared.
  void reset();
  void freeze_adaptation(bool frozen) { frozen_ = frozen; }
  bool adaptation_frozen() const { return frozen_; }

  /// Model whose M(q) is used in the Lyapunov diagnostic (shared, evaluated with the
  /// controller's own ArmData; nullptr = identity). Throws std::invalid_argument if its dof differs.
  void set_lyapunov_model(std::shared_ptr<const plant::ArmModel> model);

  /// The live parameters, declared once: the frame's "lambda", "K", "Ks" (per joint), "phi",
  /// "effort_limit" (per joint), "freeze_adaptation" (flag), "reset_weights" (trigger), then the
  /// estimator's. A set applies atomically or is refused naming name and value (nothing
  /// changes). Set between steps.
  common::ParameterRegistry& parameters() { return parameters_; }
  const common::ParameterRegistry& parameters() const { return parameters_; }

  const SlidingFrame& frame() const { return frame_; }
  Estimator& estimator() { return *estimator_; }
  const Estimator& estimator() const { return *estimator_; }

 private:
  void declare_parameters();
  /// The frame gains with one of them replaced (set_gains keeps them checked).
  template <typename T>
  void set_gain(T FrameGains::*which, const T& value);
    StepStatus check_inputs(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                          const Reference& ref, double dt) const;

  SlidingFrame frame_;
  std::unique_ptr<Estimator> estimator_;
  std::shared_ptr<const plant::ArmModel> lyapunov_model_;
  std::optional<plant::ArmData> lyapunov_data_;  // set with lyapunov_model_
  // frame.start_blend > 0 or frame.gravity_feedforward: the model whose G(q(0)) the first step
  // seeds or whose G(q) every step adds to f̂, its data, that G.
  std::shared_ptr<const plant::ArmModel> nominal_model_;
  std::optional<plant::ArmData> nominal_data_;
  Eigen::VectorXd nominal_gravity_;
  bool gravity_feedforward_ = false;  ///< frame.gravity_feedforward, unless f̂ holds G already
  bool seed_gravity_ = false;         ///< frame.start_blend > 0 without the feed-forward
  Eigen::MatrixXd nominal_gravity_jacobian_;  ///< ∂G/∂q at q(0) (start_blend's seed)
  Eigen::VectorXd gravity_probe_q_, gravity_probe_plus_, gravity_probe_minus_;
  void nominal_gravity_slope(const Eigen::VectorXd& q);
  bool frozen_ = false;
  FrameSignals signals_;
  StartBlend start_blend_;
  Eigen::VectorXd f_hat_, robust_, tau_;
  Eigen::MatrixXd mass_;  // workspaces of the Lyapunov diagnostic
  Eigen::VectorXd mass_times_s_;
  Telemetry telemetry_;
  common::ParameterRegistry parameters_;
};

/// Builds the controller of `config.type` for n = dof joints. `model` (shared) and `friction`
/// (copied) are used only by "computed_torque", which requires both; others may pass nullptr.
/// Throws std::invalid_argument naming the field and value on any bad configuration.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config, int dof,
                                            std::shared_ptr<const plant::ArmModel> model = nullptr,
                                            const plant::FrictionModel* friction = nullptr);

/// The estimator alone (same rules as make_controller).
std::unique_ptr<Estimator> make_estimator(const ControllerConfig& config, int dof,
                                          std::shared_ptr<const plant::ArmModel> model = nullptr,
                                          const plant::FrictionModel* friction = nullptr);

}  // namespace adaptarm::controller
