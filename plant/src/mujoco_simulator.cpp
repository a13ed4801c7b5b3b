#include "adaptarm/plant/mujoco_simulator.hpp"

#include "adaptarm/detail/validation.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace adaptarm::plant {

namespace {

// As ArmSimulator: a period within 1e-9 relative of a whole number of sub-steps is split evenly.
constexpr double kWholeMultipleTolerance = 1e-9;
// ∂M/∂q_k for the truth's Christoffel C: the same step as the URDF arm's (docs/plant.md).
constexpr double kMassDerivativeStep = 1e-5;
constexpr const char* kChainFile = "adaptarm_chain.urdf";

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory. The
// library does no I/O: a divergence is seen through mjData's warning counters instead (step()
// turns it into a non-finite state), so MuJoCo's text is dropped.
void quiet_warning(const char*) {}

void install_quiet_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = quiet_warning; });
}

mjModel* load_model(const MujocoPlantOptions& options) {
  char error[1024] = "";
  mjModel* model = nullptr;
  if (!options.mjcf_file.empty()) {
    model = mj_loadXML(options.mjcf_file.c_str(), nullptr, error, sizeof error);
    if (!model) throw std::runtime_error(options.mjcf_file + ": MuJoCo cannot load it: " + error);
    return model;
  }
  if (options.urdf_text.empty()) {
    throw std::invalid_argument("MujocoPlantOptions: neither mjcf_file nor urdf_text given");
  }
  // The chain text through MuJoCo's own URDF importer, from a virtual file (mjVFS is ~2 MB: heap).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(options.urdf_text.size());
  if (mj_makeEmptyFileVFS(vfs.get(), kChainFile, size) != 0) {
    throw std::runtime_error("MuJoCo: cannot make the virtual URDF file");
  }
  std::memcpy(vfs->filedata[vfs->nfile - 1], options.urdf_text.data(), options.urdf_text.size());
  model = mj_loadXML(kChainFile, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(std::string("MuJoCo cannot load the URDF chain: ") + error);
  model->opt.gravity[0] = options.gravity.x();
  model->opt.gravity[1] = options.gravity.y();
  model->opt.gravity[2] = options.gravity.z();
  return model;
}

std::vector<double> broadcast(const std::vector<double>& values, int n, const std::string& field) {
  if (values.size() == 1) return std::vector<double>(static_cast<std::size_t>(n), values[0]);
  if (values.size() != static_cast<std::size_t>(n)) {
    detail::fail(field + ".size", static_cast<double>(values.size()), "must be 1 or the arm's dof " + std::to_string(n));
  }
  return values;
}

Eigen::Matrix3d rotation(const mjtNum* quat) {  // MuJoCo's (w, x, y, z)
  return Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
}

// Inertia about a point at offset r from the centre of mass (parallel axes), for mass m.
Eigen::Matrix3d shifted(double mass, const Eigen::Vector3d& r) {
  return mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

}  // namespace

MujocoSimulator::MujocoSimulator(std::shared_ptr<const ArmModel> nominal, const MujocoPlantOptions& options)
    : nominal_(std::move(nominal)), options_(options), n_(0), disturbances_(nominal_ ? nominal_->dof() : 1) {
  if (!nominal_) throw std::invalid_argument("MujocoSimulator nominal model: must not be null");
  n_ = nominal_->dof();
  detail::require_positive("MujocoPlantOptions.substep", options_.substep);
  install_quiet_warnings();
  model_ = load_model(options_);
  const std::string source = options_.mjcf_file.empty() ? std::string("the URDF chain") : options_.mjcf_file;
  const auto refuse = [&](const std::string& what) {
    if (scratch_) mj_deleteData(scratch_);
    if (data_) mj_deleteData(data_);
    mj_deleteModel(model_);
    model_ = nullptr;
    data_ = scratch_ = nullptr;
    throw std::runtime_error(source + " in MuJoCo: " + what);
  };

  // Joint i of the nominal model is MuJoCo's joint of the same name; nothing else may move.
  const std::vector<std::string> names = nominal_->joint_names();
  for (int i = 0; i < n_; ++i) {
    const int joint = mj_name2id(model_, mjOBJ_JOINT, names[static_cast<std::size_t>(i)].c_str());
    if (joint < 0) refuse("no joint named '" + names[static_cast<std::size_t>(i)] + "' (the URDF chain's joint " + std::to_string(i + 1) + ")");
    if (model_->jnt_type[joint] != mjJNT_HINGE && model_->jnt_type[joint] != mjJNT_SLIDE) {
      refuse("joint '" + names[static_cast<std::size_t>(i)] + "' is not a hinge or slide joint");
    }
    qpos_index_.push_back(model_->jnt_qposadr[joint]);
    dof_index_.push_back(model_->jnt_dofadr[joint]);
    body_of_link_.push_back(model_->jnt_bodyid[joint]);
  }
  if (model_->nv != n_ || model_->nq != n_) {
    std::string extra;
    for (int j = 0; j < model_->njnt; ++j) {
      const char* name = mj_id2name(model_, mjOBJ_JOINT, j);
      const std::string text = name ? name : "(unnamed)";
      bool known = false;
      for (const std::string& n : names) known = known || n == text;
      if (!known) extra += (extra.empty() ? "'" : ", '") + text + "'";
    }
    refuse(std::to_string(model_->nv) + " degrees of freedom, the arm has " + std::to_string(n_) +
           (extra.empty() ? std::string() : "; joints not on the arm: " + extra));
  }

  // The plant of paper eq 3: no contacts, no joint-limit constraints (the supervisor watches
  // limits, as with the RK4 plant), no actuators (τ is applied directly).
  model_->opt.timestep = options_.substep;
  model_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_ACTUATION;
  model_->opt.integrator = options_.integrator == MujocoIntegrator::RK4        ? mjINT_RK4
                           : options_.integrator == MujocoIntegrator::Implicit ? mjINT_IMPLICIT
                                                                               : mjINT_EULER;
  const auto set_per_dof = [&](const std::vector<double>& values, const std::string& field, mjtNum* target) {
    if (values.empty()) return;
    const std::vector<double> per_joint = broadcast(values, n_, field);
    for (int i = 0; i < n_; ++i) {
      detail::require_non_negative(field + "[" + std::to_string(i) + "]", per_joint[static_cast<std::size_t>(i)]);
      target[dof_index_[static_cast<std::size_t>(i)]] = per_joint[static_cast<std::size_t>(i)];
    }
  };
  try {
    set_per_dof(options_.damping, "damping", model_->dof_damping);
    set_per_dof(options_.frictionloss, "frictionloss", model_->dof_frictionloss);
    set_per_dof(options_.armature, "armature", model_->dof_armature);
  } catch (...) {
    mj_deleteModel(model_);
    model_ = nullptr;
    throw;
  }

  data_ = mj_makeData(model_);
  scratch_ = mj_makeData(model_);

  // Payload sites in each link's body frame, and the bodies' own inertials to add them to.
  if (!options_.payload_sites.empty()) {
    if (options_.payload_sites.size() != static_cast<std::size_t>(n_)) {
      refuse("payload_sites has " + std::to_string(options_.payload_sites.size()) + " entries, the arm " + std::to_string(n_) + " links");
    }
    sites_ = options_.payload_sites;
  } else {
    mj_kinematics(model_, scratch_);  // at qpos0: the anchors are fixed in their parent bodies
    const auto in_body = [&](int body, const mjtNum* world) {
      const Eigen::Map<const Eigen::Vector3d> p(world), origin(scratch_->xpos + 3 * body);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(scratch_->xmat + 9 * body);
      return Eigen::Vector3d(R.transpose() * (p - origin));
    };
    for (int i = 0; i + 1 < n_; ++i) {
      const int next_joint = model_->dof_jntid[dof_index_[static_cast<std::size_t>(i + 1)]];
      sites_.push_back(in_body(body_of_link_[static_cast<std::size_t>(i)], scratch_->xanchor + 3 * next_joint));
    }
    const int site = mj_name2id(model_, mjOBJ_SITE, options_.tip.c_str());
    const int body = mj_name2id(model_, mjOBJ_BODY, options_.tip.c_str());
    if (options_.tip.empty() || (site < 0 && body < 0)) {
      refuse("tip '" + options_.tip + "': no site or body of that name (where a payload on the last link sits)");
    }
    sites_.push_back(in_body(body_of_link_.back(), site >= 0 ? scratch_->site_xpos + 3 * site : scratch_->xpos + 3 * body));
  }
  for (int i = 0; i < n_; ++i) {
    const int b = body_of_link_[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d R = rotation(model_->body_iquat + 4 * b);
    const Eigen::Vector3d principal(model_->body_inertia[3 * b], model_->body_inertia[3 * b + 1],
                                    model_->body_inertia[3 * b + 2]);
    nominal_bodies_.push_back({model_->body_mass[b], Eigen::Vector3d(model_->body_ipos[3 * b], model_->body_ipos[3 * b + 1], model_->body_ipos[3 * b + 2]),
                               R * principal.asDiagonal() * R.transpose()});
  }
  mj_setConst(model_, scratch_);  // armature changes M at qpos0, which the constraint solver scales by

  payload_.setZero(n_);
  for (Eigen::VectorXd* v : {&q_, &qd_, &tau_held_, &disturbance_}) v->setZero(n_);
  scratch_matrix_.setZero(n_, n_);
  reset(q_, qd_, 0);
}

MujocoSimulator::~MujocoSimulator() {
  if (scratch_) mj_deleteData(scratch_);
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void MujocoSimulator::set_state(mjData* data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  for (int i = 0; i < n_; ++i) {
    data->qpos[qpos_index_[static_cast<std::size_t>(i)]] = q[i];
    data->qvel[dof_index_[static_cast<std::size_t>(i)]] = qd[i];
  }
}

void MujocoSimulator::read_state() {
  for (int i = 0; i < n_; ++i) {
    q_[i] = data_->qpos[qpos_index_[static_cast<std::size_t>(i)]];
    qd_[i] = data_->qvel[dof_index_[static_cast<std::size_t>(i)]];
  }
  // MuJoCo answers a bad qpos/qvel/qacc by resetting the data to qpos0 (and counting a
  // warning): that is a divergence, and must read as one, not as an arm at rest.
  if (const int count = diverged_count(); count != diverged_) {
    diverged_ = count;
    q_.setConstant(std::numeric_limits<double>::quiet_NaN());
    qd_.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

int MujocoSimulator::diverged_count() const {
  return data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
         data_->warning[mjWARN_BADQACC].number;
}

void MujocoSimulator::reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, double t0) {
  detail::require(q0.size() == n_, "reset q0.size", static_cast<double>(q0.size()), "must equal the arm's dof");
  detail::require(qd0.size() == n_, "reset qd0.size", static_cast<double>(qd0.size()), "must equal the arm's dof");
  detail::require(q0.allFinite(), "reset q0", q0.sum(), "must be finite");
  detail::require(qd0.allFinite(), "reset qd0", qd0.sum(), "must be finite");
  detail::require(std::isfinite(t0), "reset t0", t0, "must be finite");
  set_state(data_, q0, qd0);
  mju_zero(data_->qacc_warmstart, model_->nv);  // no memory of the motion before
  data_->time = t0;
  t_ = t0;
  tau_held_.setZero();
  diverged_ = diverged_count();
  read_state();
  disturbances_.evaluate(t0, disturbance_);  // sizes the set's cache here, so step() never allocates
}

void MujocoSimulator::substep(const Eigen::VectorXd& tau, double t) {
  disturbances_.evaluate(t, disturbance_);
  for (int i = 0; i < n_; ++i) data_->qfrc_applied[dof_index_[static_cast<std::size_t>(i)]] = tau[i] - disturbance_[i];
  mj_step(model_, data_);
}

void MujocoSimulator::step(const Eigen::VectorXd& tau, double period) {
  assert(tau.size() == n_);
  assert(period > 0);
  tau_held_ = tau;
  const double t_start = t_;
  const double h = options_.substep;
  const double ratio = period / h;
  const double whole = std::round(ratio);
  if (whole >= 1 && std::abs(ratio - whole) <= kWholeMultipleTolerance * ratio) {
    const int count = static_cast<int>(whole);
    model_->opt.timestep = period / count;
    for (int i = 0; i < count; ++i) substep(tau_held_, t_start + i * model_->opt.timestep);
  } else {
    const int full = static_cast<int>(std::floor(ratio));
    for (int i = 0; i < full; ++i) substep(tau_held_, t_start + i * h);
    model_->opt.timestep = period - full * h;
    substep(tau_held_, t_start + full * h);
  }
  model_->opt.timestep = h;
  t_ = t_start + period;
  data_->time = t_;  // the sum of sub-steps may differ from period in the last bits
  read_state();
}

double MujocoSimulator::payload(int link) const {
  detail::require(link >= 0 && link < n_, "payload link", link, "must be in [0, dof)");
  return payload_[link];
}

void MujocoSimulator::set_payload(int link, double mass_kg) {
  detail::require(link >= 0 && link < n_, "payload link", link, "must be in [0, dof)");
  detail::require_non_negative("payload mass_kg", mass_kg);
  payload_[link] = mass_kg;
  const Inertial& base = nominal_bodies_[static_cast<std::size_t>(link)];
  const Eigen::Vector3d& site = sites_[static_cast<std::size_t>(link)];
  const int b = body_of_link_[static_cast<std::size_t>(link)];
  // The body and a point mass at the site, as one rigid body about its new centre of mass.
  const double mass = base.mass + mass_kg;
  const Eigen::Vector3d com = mass > 0 ? Eigen::Vector3d((base.mass * base.com + mass_kg * site) / mass) : base.com;
  const Eigen::Matrix3d inertia = base.inertia + shifted(base.mass, base.com - com) + shifted(mass_kg, site - com);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia);
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation, for the quaternion
  const Eigen::Quaterniond orientation(axes);
  model_->body_mass[b] = mass;
  model_->body_sameframe[b] = 0;  // the centre of mass moved off the body origin: kinematics must use ipos/iquat
  for (int k = 0; k < 3; ++k) {
    model_->body_ipos[3 * b + k] = com[k];
    model_->body_inertia[3 * b + k] = principal.eigenvalues()[k];
  }
  model_->body_iquat[4 * b] = orientation.w();
  model_->body_iquat[4 * b + 1] = orientation.x();
  model_->body_iquat[4 * b + 2] = orientation.y();
  model_->body_iquat[4 * b + 3] = orientation.z();
  mj_setConst(model_, scratch_);  // subtree masses and the solver's inverse weights follow
}

void MujocoSimulator::mass_matrix(mjData* data, Eigen::MatrixXd& M) const {
  // qM after mj_crb, in MuJoCo's sparse form; nominal joint order (the same as MuJoCo's for a
  // URDF chain; an MJCF's may differ).
  scratch_matrix_.resize(model_->nv, model_->nv);
  mj_fullM(model_, scratch_matrix_.data(), data->qM);  // row-major, symmetric: the same column-major
  M.resize(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      M(i, j) = scratch_matrix_(dof_index_[static_cast<std::size_t>(i)], dof_index_[static_cast<std::size_t>(j)]);
    }
  }
}

void MujocoSimulator::dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                               Eigen::VectorXd& bias) const {
  set_state(scratch_, q, qd);
  mju_zero(scratch_->qfrc_applied, model_->nv);
  mj_forward(model_, scratch_);
  mass_matrix(scratch_, M);
  bias.resize(n_);
  for (int i = 0; i < n_; ++i) bias[i] = scratch_->qfrc_bias[dof_index_[static_cast<std::size_t>(i)]];
}

double MujocoSimulator::energy() const {
  set_state(scratch_, q_, qd_);
  mj_kinematics(model_, scratch_);
  mj_comPos(model_, scratch_);
  mj_crb(model_, scratch_);
  // MuJoCo computes energy only with mjENBL_ENERGY; on for this call alone, so mj_step does not
  // pay for it every sub-step.
  const int flags = model_->opt.enableflags;
  model_->opt.enableflags |= mjENBL_ENERGY;
  mj_energyPos(model_, scratch_);
  mj_energyVel(model_, scratch_);
  model_->opt.enableflags = flags;
  return scratch_->energy[0] + scratch_->energy[1];
}

void MujocoSimulator::read_truth(PlantTruth& truth) const {
  truth.energy = energy();
  // The forces MuJoCo applies at this state under the held τ (the frictionloss force comes out
  // of the constraint solver, so the whole forward pass is needed).
  set_state(scratch_, q_, qd_);
  disturbances_.evaluate(t_, truth.disturbance);
  for (int i = 0; i < n_; ++i) scratch_->qfrc_applied[dof_index_[static_cast<std::size_t>(i)]] = tau_held_[i] - truth.disturbance[i];
  mju_copy(scratch_->qacc_warmstart, data_->qacc_warmstart, model_->nv);
  mj_forward(model_, scratch_);
  truth.friction.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const int d = dof_index_[static_cast<std::size_t>(i)];
    truth.friction[i] = -(scratch_->qfrc_passive[d] + scratch_->qfrc_constraint[d]);
  }
  Eigen::MatrixXd M;
  mass_matrix(scratch_, M);
  truth.mass_norm = M.norm();
  // G: the bias force at rest.
  Eigen::VectorXd G(n_);
  mju_zero(scratch_->qvel, model_->nv);
  mj_comVel(model_, scratch_);
  std::vector<mjtNum> rest(static_cast<std::size_t>(model_->nv));
  mj_rne(model_, scratch_, 0, rest.data());
  for (int i = 0; i < n_; ++i) G[i] = rest[static_cast<std::size_t>(dof_index_[static_cast<std::size_t>(i)])];
  truth.gravity_norm = G.norm();
  // Christoffel C = ½(Σ_k q̇_k D_k + A − Aᵀ), A.col(j) = D_j q̇, D_k = ∂M/∂q_k by central differences.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n_, n_), A(n_, n_), D(n_, n_), M_plus(n_, n_);
  for (int k = 0; k < n_; ++k) {
    Eigen::VectorXd q = q_;
    q[k] += kMassDerivativeStep;
    set_state(scratch_, q, qd_);
    mj_kinematics(model_, scratch_);
    mj_comPos(model_, scratch_);
    mj_crb(model_, scratch_);
    mass_matrix(scratch_, M_plus);
    q[k] = q_[k] - kMassDerivativeStep;
    set_state(scratch_, q, qd_);
    mj_kinematics(model_, scratch_);
    mj_comPos(model_, scratch_);
    mj_crb(model_, scratch_);
    mass_matrix(scratch_, D);
    D = (M_plus - D) / (2 * kMassDerivativeStep);
    C += qd_[k] * D;
    A.col(k) = D * qd_;
  }
  C += A - A.transpose();
  truth.coriolis_norm = 0.5 * C.norm();
}

Eigen::VectorXd MujocoSimulator::damping() const {
  Eigen::VectorXd out(n_);
  for (int i = 0; i < n_; ++i) out[i] = model_->dof_damping[dof_index_[static_cast<std::size_t>(i)]];
  return out;
}

Eigen::VectorXd MujocoSimulator::frictionloss() const {
  Eigen::VectorXd out(n_);
  for (int i = 0; i < n_; ++i) out[i] = model_->dof_frictionloss[dof_index_[static_cast<std::size_t>(i)]];
  return out;
}

Eigen::VectorXd MujocoSimulator::armature() const {
  Eigen::VectorXd out(n_);
  for (int i = 0; i < n_; ++i) out[i] = model_->dof_armature[dof_index_[static_cast<std::size_t>(i)]];
  return out;
}

}  // namespace adaptarm::plant
