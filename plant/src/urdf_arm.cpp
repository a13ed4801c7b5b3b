#include "adaptarm/plant/urdf_arm.hpp"

#include "adaptarm/detail/validation.hpp"
#include "chain_dynamics.hpp"

#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace adaptarm::plant {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Step of the central differences ∂M/∂q_k behind the Christoffel C. Truncation is
// ~h²/6·|M'''| and rounding ~ε·|M|/h; with |M'''| ~ |M| the sum is least near h = (3ε)^(1/3)
// ≈ 9e-6, where both are ~2e-11·|M|. 1e-5 rad (or m) sits there.
constexpr double kMassDerivativeStep = 1e-5;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

// Collects urdfdom's console_bridge error messages so they can go into the exception
// instead of stderr. console_bridge's handler is process-global, hence the mutex.
class CapturingOutputHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

// The byte offset of the first byte that is not well-formed UTF-8 (RFC 3629: no overlong forms,
// no surrogates, nothing above U+10FFFF), or npos.
std::size_t first_invalid_utf8(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const auto continuation = [&](std::size_t i) { return i < text.size() && (byte(i) & 0xC0) == 0x80; };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    if (lead < 0x80) {  // ASCII
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the range of the byte after the lead
    if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;   // overlong
      if (lead == 0xED) high = 0x9F;  // surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;   // overlong
      if (lead == 0xF4) high = 0x8F;  // above U+10FFFF
    } else {
      return i;  // a continuation byte, or a lead no valid text has
    }
    if (!(i + 1 < text.size() && byte(i + 1) >= low && byte(i + 1) <= high)) return i;
    for (std::size_t k = 2; k < length; ++k) {
      if (!continuation(i + k)) return i;
    }
    i += length;
  }
  return std::string::npos;
}

urdf::ModelInterfaceSharedPtr parse_model(const std::string& xml, const std::string& source) {
  // TinyXML (under urdfdom) steps over a multi-byte character by the length its lead byte
  // announces: a sequence cut short by the end of the text makes it read past the buffer (found
  // by fuzz_urdf). Well-formed UTF-8 cannot do that, and URDF is UTF-8, so anything else is refused
  // here, with where it is.
  if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos) {
    const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(xml[bad]));
    fail(source, "line " + std::to_string(line) + ", byte " + std::to_string(bad) + " (" + hex +
                     "): not UTF-8; a URDF file is read as UTF-8 (convert it: iconv -f <its encoding> -t UTF-8)");
  }
  static std::mutex console_mutex;
  std::lock_guard<std::mutex> lock(console_mutex);
  CapturingOutputHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& error) {
    exception_text = error.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string detail = capture.messages();
    if (!exception_text.empty()) detail += (detail.empty() ? "" : "; ") + exception_text;
    fail(source, "invalid URDF: " + (detail.empty() ? std::string("parser gave no detail") : detail));
  }
  return model;
}

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame to_kdl(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w), to_kdl(pose.position));
}

// The URDF inertia tensor about the centre of mass, in the <inertial><origin> frame.
Eigen::Matrix3d inertia_tensor(const urdf::Inertial& inertial) {
  Eigen::Matrix3d I;
  I << inertial.ixx, inertial.ixy, inertial.ixz,  //
      inertial.ixy, inertial.iyy, inertial.iyz,   //
      inertial.ixz, inertial.iyz, inertial.izz;
  return I;
}

std::string inertia_text(const urdf::Inertial& inertial) {
  return "ixx " + detail::format_value(inertial.ixx) + ", iyy " + detail::format_value(inertial.iyy) + ", izz " +
         detail::format_value(inertial.izz) + ", ixy " + detail::format_value(inertial.ixy) + ", ixz " +
         detail::format_value(inertial.ixz) + ", iyz " + detail::format_value(inertial.iyz);
}

// Whether `link` has mass, after checking its <inertial> as urdfdom, KDL and MuJoCo read it: a
// mass of 0 is a massless frame link (vendors mark flanges and tool frames so) and must then
// carry no inertia; a mass > 0 needs an inertia some rigid body has: positive definite, and its
// principal moments obey the triangle inequality A + B >= C (MuJoCo refuses anything else; KDL
// would silently integrate a body that cannot exist). `accept_nonphysical` keeps such an
// inertia, with a note.
bool has_mass(const urdf::Link& link, const UrdfArmOptions& options, std::vector<std::string>& notes,
              const std::string& source) {
  if (!link.inertial) return false;
  const urdf::Inertial& inertial = *link.inertial;
  const std::string where = "link '" + link.name + "' <inertial>";
  if (!std::isfinite(inertial.mass) || inertial.mass < 0) {
    fail(source, where + " <mass value> = " + detail::format_value(inertial.mass) +
                     ": must be finite and >= 0 (0 or no <inertial>: a massless link)");
  }
  const Eigen::Matrix3d I = inertia_tensor(inertial);
  if (!I.allFinite()) fail(source, where + " <inertia>: must be finite (" + inertia_text(inertial) + ")");
  if (inertial.mass == 0) {
    if (!I.isZero(0)) {
      fail(source, where + " <mass value> = 0 with <inertia> " + inertia_text(inertial) +
                       ": a massless link has no rotational inertia (give its mass, or zero the inertia)");
    }
    return false;
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double scale = moments.cwiseAbs().sum();
  // Rounding of the eigen-solve: ~1e-15 of the trace. A + B = C exactly (a thin plate) passes.
  const double tolerance = 1e-12 * scale;
  std::string problem;
  if (!(moments.minCoeff() > 0)) {
    problem = "is not positive definite (principal moments " + detail::format_value(moments[0]) + ", " +
              detail::format_value(moments[1]) + ", " + detail::format_value(moments[2]) + ")";
  } else if (moments[0] + moments[1] < moments[2] - tolerance) {  // ascending: the largest is moments[2]
    problem = "breaks the triangle inequality: principal moments " + detail::format_value(moments[0]) + " + " +
              detail::format_value(moments[1]) + " < " + detail::format_value(moments[2]) + " (no rigid body has it)";
  }
  if (!problem.empty()) {
    const std::string message = where + " <inertia> " + inertia_text(inertial) + " " + problem;
    if (!options.accept_nonphysical_inertia) {
      fail(source, message + "; fix the URDF, or accept it with the robot file's urdf: { accept_nonphysical_inertia: true }");
    }
    notes.push_back(source + ": accepted (accept_nonphysical_inertia): " + message);
  }
  return true;
}

// The link's inertia about its own frame origin, expressed in its frame (KDL's convention for
// a segment, whose tip frame is the child link frame). URDF gives it about the centre of mass
// in the <inertial><origin> frame.
KDL::RigidBodyInertia link_inertia(const urdf::Link& link, bool massive) {
  if (!massive) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& inertial = *link.inertial;
  const KDL::Frame origin = to_kdl(inertial.origin);
  // Rotate the central inertia into the link frame: a zero-mass body at the origin rotates
  // like a rotational inertia (KDL has no rotation operator for RotationalInertia itself).
  const KDL::RigidBodyInertia central_rotated =
      origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(),
                                       KDL::RotationalInertia(inertial.ixx, inertial.iyy,
                                                              inertial.izz, inertial.ixy,
                                                              inertial.ixz, inertial.iyz));
  return KDL::RigidBodyInertia(inertial.mass, origin.p, central_rotated.getRotationalInertia());
}

KDL::Joint to_kdl_joint(const urdf::Joint& joint, const std::string& source) {
  const KDL::Frame parent_to_joint = to_kdl(joint.parent_to_joint_origin_transform);
  const std::string where = "joint '" + joint.name + "'";
  auto axis_in_parent = [&] {
    KDL::Vector axis = to_kdl(joint.axis);
    if (!(axis.Norm() > 1e-12)) fail(source, where + " <axis xyz>: must be non-zero");
    axis.Normalize();
    return parent_to_joint.M * axis;
  };
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, parent_to_joint.p, axis_in_parent(), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, parent_to_joint.p, axis_in_parent(), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::None);
    default:
      fail(source, where + " type: only revolute, continuous, prismatic and fixed joints form "
                           "a serial arm");
  }
}

/// Where a payload on one moving link sits: a point in the tip frame of `segment`.
struct PayloadSite {
  unsigned int segment;
  KDL::Vector position;
};

Eigen::Vector3d to_eigen(const KDL::Vector& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Matrix3d to_eigen(const KDL::Rotation& r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  return m;
}

// A rotation taking z to the unit vector `axis`: the joint frame in which the joint moves about
// (or along) its z axis.
KDL::Rotation z_to(const KDL::Vector& axis) {
  const KDL::Vector z(0, 0, 1);
  KDL::Vector normal = z * axis;  // rotation axis, |z × a| = sin θ
  const double sine = normal.Norm(), cosine = KDL::dot(z, axis);
  if (sine < 1e-12) return cosine > 0 ? KDL::Rotation::Identity() : KDL::Rotation::RotX(M_PI);
  normal = normal / sine;
  return KDL::Rotation::Rot2(normal, std::atan2(sine, cosine));
}

// The chain as rigid bodies for ChainDynamics: one body per moving joint (its segment and
// the fixed segments after it merged in), in the joint frame of docs/plant.md. `segment_body` and
// `segment_frame` get, per segment, its body (−1: fixed to the base) and its tip frame in that
// body's frame: where the payload sites sit.
std::vector<ChainBody> chain_bodies(const KDL::Chain& chain, std::vector<int>& segment_body,
                                            std::vector<KDL::Frame>& segment_frame) {
  std::vector<ChainBody> bodies;
  KDL::Frame to_root = KDL::Frame::Identity();  // the current segment's root in the current body (or base)
  KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();  // of the current body, in its frame
  const auto finish_body = [&] {
    if (bodies.empty()) return;
    ChainBody& body = bodies.back();
    body.mass = inertia.getMass();
    body.first_moment = body.mass * to_eigen(inertia.getCOG());
    const KDL::RotationalInertia rotational = inertia.getRotationalInertia();  // about the origin
    body.inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotational.data);
  };
  segment_body.clear();
  segment_frame.clear();
  for (const KDL::Segment& segment : chain.segments) {
    const KDL::Joint& joint = segment.getJoint();
    if (joint.getType() != KDL::Joint::None) {
      finish_body();
      const KDL::Frame joint_frame(z_to(joint.JointAxis()), joint.JointOrigin());  // in the segment's root
      const KDL::Frame body_at_zero = to_root * joint_frame;
      ChainBody body;
      body.rotation = to_eigen(body_at_zero.M);
      body.translation = to_eigen(body_at_zero.p);
      body.prismatic = joint.getType() == KDL::Joint::TransAxis || joint.getType() == KDL::Joint::TransX ||
                       joint.getType() == KDL::Joint::TransY || joint.getType() == KDL::Joint::TransZ;
      bodies.push_back(body);
      inertia = KDL::RigidBodyInertia::Zero();
      to_root = joint_frame.Inverse();  // the motion is about / along the joint frame's z
    }
    to_root = to_root * segment.pose(0.0);  // now the segment's tip
    inertia = inertia + to_root * segment.getInertia();
    segment_body.push_back(static_cast<int>(bodies.size()) - 1);
    segment_frame.push_back(to_root);
  }
  finish_body();
  return bodies;
}

// Per ArmData: the rigid bodies with this data's payloads, the sweeps' arrays, and the KDL chain
// with the same payloads (the potential energy walks its frames).
struct ChainWorkspace final : ArmData::Workspace {
  ChainWorkspace(const KDL::Chain& nominal_chain, const std::vector<ChainBody>& nominal_bodies)
      : chain(nominal_chain),
        bodies(nominal_bodies),
        dynamics(nominal_bodies.size()),
        mass(Eigen::MatrixXd::Zero(Eigen::Index(bodies.size()), Eigen::Index(bodies.size()))),
        velocity(Eigen::VectorXd::Zero(Eigen::Index(bodies.size()))),
        torque(Eigen::VectorXd::Zero(Eigen::Index(bodies.size()))),
        mass_rate(bodies.size(), mass),
        velocity_terms(mass) {}

  KDL::Chain chain;                       // the model's, plus this data's payloads
  std::vector<ChainBody> bodies;  // the model's, plus this data's payloads
  ChainDynamics dynamics;
  Eigen::MatrixXd mass;
  Eigen::VectorXd velocity, torque;       // scratch for the single-term queries
  std::vector<Eigen::MatrixXd> mass_rate;  // ∂M/∂q_k
  Eigen::MatrixXd velocity_terms;
};

class KdlChainArm final : public ArmModel {
 public:
  KdlChainArm(KDL::Chain chain, std::vector<PayloadSite> sites, JointLimits limits,
              const Eigen::Vector3d& gravity)
      : chain_(std::move(chain)),
        sites_(std::move(sites)),
        limits_(std::move(limits)),
        gravity_(gravity.x(), gravity.y(), gravity.z()),
        gravity_vector_(gravity),
        dof_(static_cast<int>(chain_.getNrOfJoints())) {
    std::vector<int> segment_body;
    std::vector<KDL::Frame> segment_frame;
    bodies_ = chain_bodies(chain_, segment_body, segment_frame);
    for (const PayloadSite& site : sites_) {
      site_body_.push_back(segment_body[site.segment]);
      site_point_.push_back(to_eigen(segment_frame[site.segment] * site.position));
    }
  }

  int dof() const override { return dof_; }

  void mass_matrix(ArmData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    ws.dynamics.mass_matrix(ws.bodies, q, M);
  }

  void coriolis_matrix(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       Eigen::MatrixXd& C) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    // D_k = ∂M/∂q_k; C = ½(Σ_k q̇_k D_k + A − Aᵀ) with column j of A = D_j q̇, which is the
    // Christoffel sum ½ Σ_k (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k.
    ws.velocity = q;  // the shifted configuration
    for (int k = 0; k < dof_; ++k) {
      Eigen::MatrixXd& rate = ws.mass_rate[static_cast<std::size_t>(k)];
      ws.velocity[k] = q[k] + kMassDerivativeStep;
      ws.dynamics.mass_matrix(ws.bodies, ws.velocity, rate);
      ws.velocity[k] = q[k] - kMassDerivativeStep;
      ws.dynamics.mass_matrix(ws.bodies, ws.velocity, ws.mass);
      ws.velocity[k] = q[k];
      rate = (rate - ws.mass) / (2 * kMassDerivativeStep);
    }
    C.setZero(dof_, dof_);
    for (int k = 0; k < dof_; ++k) {
      const Eigen::MatrixXd& rate = ws.mass_rate[static_cast<std::size_t>(k)];
      C += qd[k] * rate;
      ws.velocity_terms.col(k).noalias() = rate * qd;
    }
    C += ws.velocity_terms;
    C -= ws.velocity_terms.transpose();
    C *= 0.5;
  }

  void coriolis_vector(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       Eigen::VectorXd& cqd) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    ws.dynamics.evaluate(ws.bodies, gravity_vector_, q, qd, ws.mass, cqd, ws.torque);
  }

  void gravity(ArmData& data, const Eigen::VectorXd& q, Eigen::VectorXd& G) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    // The holding torque (inverse dynamics at rest): paper eq 3's G, without M's inertias.
    ws.dynamics.gravity(ws.bodies, gravity_vector_, q, G);
  }

  void dynamics_terms(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      Eigen::MatrixXd& M, Eigen::VectorXd& cqd, Eigen::VectorXd& G) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    ws.dynamics.evaluate(ws.bodies, gravity_vector_, q, qd, M, cqd, G);
  }

  double potential_energy(ArmData& data, const Eigen::VectorXd& q) const override {
    KDL::Frame base_to_tip = KDL::Frame::Identity();
    double energy = 0;
    int joint = 0;
    for (const KDL::Segment& segment : workspace<ChainWorkspace>(data).chain.segments) {
      const bool moving = segment.getJoint().getType() != KDL::Joint::None;
      base_to_tip = base_to_tip * segment.pose(moving ? q[joint++] : 0.0);
      const KDL::RigidBodyInertia& inertia = segment.getInertia();
      energy -= inertia.getMass() * KDL::dot(gravity_, base_to_tip * inertia.getCOG());
    }
    return energy;
  }

  const JointLimits& limits() const override { return limits_; }
  std::vector<std::string> joint_names() const override {
    std::vector<std::string> names;
    for (const KDL::Segment& segment : chain_.segments) {
      if (segment.getJoint().getType() != KDL::Joint::None) names.push_back(segment.getJoint().getName());
    }
    return names;
  }

 protected:
  std::unique_ptr<ArmData::Workspace> make_workspace() const override {
    return std::make_unique<ChainWorkspace>(chain_, bodies_);
  }

  void payload_changed(ArmData& data, int link) const override {
    ChainWorkspace& ws = workspace<ChainWorkspace>(data);
    const std::size_t l = static_cast<std::size_t>(link);
    const PayloadSite& site = sites_[l];
    const double mass = payloads(data)[link];
    // Several links cannot share a segment or a body (each moving joint starts its own), so the
    // segment's and the body's inertia are their nominal ones plus this link's payload.
    ws.chain.segments[site.segment].setInertia(
        chain_.segments[site.segment].getInertia() +
        KDL::RigidBodyInertia(mass, site.position, KDL::RotationalInertia::Zero()));
    const int b = site_body_[l];
    if (b < 0) return;  // on a link fixed to the base: moves nothing
    const ChainBody& nominal = bodies_[static_cast<std::size_t>(b)];
    ChainBody& body = ws.bodies[static_cast<std::size_t>(b)];
    const Eigen::Vector3d& p = site_point_[l];
    body.mass = nominal.mass + mass;
    body.first_moment = nominal.first_moment + mass * p;
    body.inertia = nominal.inertia + mass * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
  }

 private:
  KDL::Chain chain_;                       // nominal: no payload
  std::vector<ChainBody> bodies_;  // nominal, from chain_
  std::vector<PayloadSite> sites_;         // per moving link
  std::vector<int> site_body_;             // per moving link: the body its payload site is on
  std::vector<Eigen::Vector3d> site_point_;  // per moving link: the site in that body's frame
  JointLimits limits_;
  KDL::Vector gravity_;
  Eigen::Vector3d gravity_vector_;
  int dof_;
};

double limit_or_infinity(double value) { return value > 0 ? value : kInf; }

// The child link of every joint on the path base_link → tip_link, base first.
std::vector<urdf::LinkConstSharedPtr> chain_links(const urdf::ModelInterface& model, const std::string& base_link,
                                                  const std::string& tip_link, const std::string& source) {
  if (!model.getLink(base_link)) fail(source, "base_link '" + base_link + "': no such <link>");
  urdf::LinkConstSharedPtr tip = model.getLink(tip_link);
  if (!tip) fail(source, "tip_link '" + tip_link + "': no such <link>");
  // Walk from the tip up to the base; the joints come out tip-first.
  std::vector<urdf::LinkConstSharedPtr> links;
  for (urdf::LinkConstSharedPtr link = tip; link->name != base_link;) {
    if (!link->parent_joint) {
      fail(source, "tip_link '" + tip_link + "' is not below base_link '" + base_link +
                       "' in the kinematic tree (no serial chain from base to tip)");
    }
    links.push_back(link);
    // A tree has at most links_.size() links above the tip: a longer walk is a kinematic loop.
    if (links.size() > model.links_.size()) {
      fail(source, "kinematic loop above link '" + link->name + "': the joints do not form a tree");
    }
    link = model.getLink(link->parent_joint->parent_link_name);
    if (!link) fail(source, "a joint names a parent link that does not exist");
  }
  if (links.empty()) fail(source, "base_link and tip_link are the same link '" + base_link + "'");
  std::reverse(links.begin(), links.end());
  return links;
}

// A joint of the chain that mimics another is not an independent joint of the arm.
void refuse_mimic_on_chain(const urdf::Joint& joint, const std::string& source) {
  if (joint.mimic && joint.type != urdf::Joint::FIXED) {
    fail(source, "joint '" + joint.name + "' on the chain <mimic joint> = '" + joint.mimic->joint_name +
                     "': adaptarm's arm has independent joints only (end the chain before it with tip_link)");
  }
}

// One note for every moving joint the chain leaves out (a gripper's fingers, mimic joints, a
// second arm): they and the links they carry are not part of the model.
void note_joints_off_chain(const urdf::ModelInterface& model, const std::vector<urdf::LinkConstSharedPtr>& links,
                           std::vector<std::string>& notes, const std::string& source) {
  std::vector<std::string> ignored;
  for (const auto& entry : model.joints_) {
    // Not a structured binding: C++17 lambdas cannot capture one (clang refuses; the fuzz build is clang).
    const std::string& name = entry.first;
    const auto& joint = entry.second;
    if (joint->type == urdf::Joint::FIXED) continue;
    const bool on_chain = std::any_of(links.begin(), links.end(),
                                      [&](const urdf::LinkConstSharedPtr& l) { return l->parent_joint == joint; });
    if (!on_chain) ignored.push_back("'" + name + "'" + (joint->mimic ? " (mimic)" : ""));
  }
  if (ignored.empty()) return;
  std::string list;
  for (const std::string& name : ignored) list += (list.empty() ? "" : ", ") + name;
  notes.push_back(source + ": " + std::to_string(ignored.size()) +
                  " joint(s) off the base_link → tip_link chain ignored, with the links they carry: " + list);
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string origin_xml(const urdf::Pose& pose) {
  double roll, pitch, yaw;
  pose.rotation.getRPY(roll, pitch, yaw);
  return "<origin xyz=\"" + number(pose.position.x) + " " + number(pose.position.y) + " " + number(pose.position.z) +
         "\" rpy=\"" + number(roll) + " " + number(pitch) + " " + number(yaw) + "\"/>";
}

// The chain alone as URDF text: its links' inertials (massless ones without) and its joints, no
// geometry (meshes need their package paths; the plant has no contacts) and no branches.
std::string chain_urdf_text(const std::string& base_link, const std::vector<urdf::LinkConstSharedPtr>& links,
                            const std::vector<bool>& massive) {
  std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"adaptarm_chain\">\n  <link name=\"" +
                    xml_escaped(base_link) + "\"/>\n";
  for (std::size_t k = 0; k < links.size(); ++k) {
    const urdf::Link& link = *links[k];
    const urdf::Joint& joint = *link.parent_joint;
    xml += "  <link name=\"" + xml_escaped(link.name) + "\">";
    if (massive[k]) {
      // Written in its principal axes (the same tensor to rounding): MuJoCo's compiler would
      // diagonalise a full tensor itself, by an iteration accurate to ~1e-9 only (UR5e's and
      // Kinova Gen3's products of inertia), which the plant would then carry as an error.
      const urdf::Inertial& i = *link.inertial;
      double x, y, z, w;
      i.origin.rotation.getQuaternion(x, y, z, w);
      const Eigen::Matrix3d frame = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(frame * inertia_tensor(i) * frame.transpose());
      Eigen::Matrix3d axes = principal.eigenvectors();
      if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
      const Eigen::Quaterniond q(axes);
      urdf::Pose pose;
      pose.position = i.origin.position;
      pose.rotation.setFromQuaternion(q.x(), q.y(), q.z(), q.w());
      const Eigen::Vector3d& moments = principal.eigenvalues();
      xml += "<inertial>" + origin_xml(pose) + "<mass value=\"" + number(i.mass) + "\"/><inertia ixx=\"" +
             number(moments[0]) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + number(moments[1]) + "\" iyz=\"0\" izz=\"" +
             number(moments[2]) + "\"/></inertial>";
    }
    xml += "</link>\n";
    const char* type = joint.type == urdf::Joint::FIXED       ? "fixed"
                       : joint.type == urdf::Joint::PRISMATIC ? "prismatic"
                       : joint.type == urdf::Joint::REVOLUTE  ? "revolute"
                                                              : "continuous";
    xml += "  <joint name=\"" + xml_escaped(joint.name) + "\" type=\"" + type + "\"><parent link=\"" +
           xml_escaped(joint.parent_link_name) + "\"/><child link=\"" + xml_escaped(link.name) + "\"/>" +
           origin_xml(joint.parent_to_joint_origin_transform);
    if (joint.type != urdf::Joint::FIXED) {
      xml += "<axis xyz=\"" + number(joint.axis.x) + " " + number(joint.axis.y) + " " + number(joint.axis.z) + "\"/>";
    }
    if (joint.limits && (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::PRISMATIC)) {
      xml += "<limit lower=\"" + number(joint.limits->lower) + "\" upper=\"" + number(joint.limits->upper) +
             "\" effort=\"" + number(joint.limits->effort) + "\" velocity=\"" + number(joint.limits->velocity) + "\"/>";
    }
    xml += "</joint>\n";
  }
  return xml + "</robot>\n";
}

}  // namespace

UrdfArm parse_urdf(const std::string& xml, const std::string& base_link, const std::string& tip_link,
                   const UrdfArmOptions& options, const std::string& source_name) {
  const std::string& source = source_name;
  if (!options.gravity.allFinite()) fail(source, "gravity must be finite");
  const urdf::ModelInterfaceSharedPtr model = parse_model(xml, source);
  const std::vector<urdf::LinkConstSharedPtr> links = chain_links(*model, base_link, tip_link, source);
  UrdfArm result;
  note_joints_off_chain(*model, links, result.notes, source);

  KDL::Chain chain;
  std::vector<unsigned int> first_segment_of_joint;  // segment index of each moving joint
  std::vector<urdf::JointConstSharedPtr> moving_joints;
  std::vector<bool> massive;
  for (const urdf::LinkConstSharedPtr& link : links) {
    const urdf::Joint& joint = *link->parent_joint;
    refuse_mimic_on_chain(joint, source);
    const KDL::Joint kdl_joint = to_kdl_joint(joint, source);
    if (kdl_joint.getType() != KDL::Joint::None) {
      first_segment_of_joint.push_back(chain.getNrOfSegments());
      moving_joints.push_back(link->parent_joint);
    }
    massive.push_back(has_mass(*link, options, result.notes, source));
    chain.addSegment(KDL::Segment(link->name, kdl_joint, to_kdl(joint.parent_to_joint_origin_transform),
                                  link_inertia(*link, massive.back())));
  }
  const int dof = static_cast<int>(moving_joints.size());
  if (dof == 0) fail(source, "no revolute, continuous or prismatic joint between '" + base_link +
                                 "' and '" + tip_link + "'");

  // Link i spans segments first_segment_of_joint[i] .. (next joint's segment − 1); its distal
  // end is the next joint's origin (in the last of those segments' tip frame), or tip_link.
  // payload_sites gives the same point in the frame of the link the joint moves.
  std::vector<PayloadSite> sites;
  for (int i = 0; i < dof; ++i) {
    const unsigned int first = first_segment_of_joint[static_cast<std::size_t>(i)];
    if (i + 1 < dof) {
      const unsigned int next = first_segment_of_joint[static_cast<std::size_t>(i + 1)];
      sites.push_back({next - 1, chain.getSegment(next).getJoint().JointOrigin()});
    } else {
      sites.push_back({chain.getNrOfSegments() - 1, KDL::Vector::Zero()});
    }
    KDL::Frame link_to_site_segment = KDL::Frame::Identity();
    for (unsigned int s = first + 1; s <= sites.back().segment; ++s) {
      link_to_site_segment = link_to_site_segment * chain.getSegment(s).pose(0.0);  // fixed segments
    }
    const KDL::Vector site = link_to_site_segment * sites.back().position;
    result.payload_sites.emplace_back(site.x(), site.y(), site.z());
  }

  const std::size_t overrides = options.effort_limit.size();
  if (overrides != 0 && overrides != 1 && overrides != static_cast<std::size_t>(dof)) {
    fail(source, "effort_limit has " + std::to_string(overrides) + " entries: expected 1 or " + std::to_string(dof) +
                     " (one per joint)");
  }
  JointLimits limits = JointLimits::unbounded(dof);
  for (int i = 0; i < dof; ++i) {
    const urdf::Joint& joint = *moving_joints[static_cast<std::size_t>(i)];
    if (overrides > 0) {
      const double given = options.effort_limit[overrides == 1 ? 0 : static_cast<std::size_t>(i)];
      if (!(std::isfinite(given) && given > 0)) {
        fail(source, "effort_limit[" + std::to_string(i) + "] = " + detail::format_value(given) + ": must be finite and > 0");
      }
      limits.effort[i] = given;
    }
    if (!joint.limits) continue;
    if (overrides == 0) {
      // effort="0" is how URDF writers say "not known" (urdfdom and KDL read 0, MuJoCo ignores
      // it): no limit would let the controller command any torque at all.
      if (joint.limits->effort == 0) {
        fail(source, "joint '" + joint.name + "' <limit effort> = 0: the joint's effort limit is unknown; give the "
                     "arm's limits in the robot file as effort_limit: [one per joint, or one for all] (N·m or N)");
      }
      limits.effort[i] = limit_or_infinity(joint.limits->effort);
    }
    limits.velocity[i] = limit_or_infinity(joint.limits->velocity);
    if (joint.type != urdf::Joint::CONTINUOUS) {
      if (!(joint.limits->lower <= joint.limits->upper)) {
        fail(source, "joint '" + joint.name + "' <limit lower upper>: lower " +
                         detail::format_value(joint.limits->lower) + " > upper " +
                         detail::format_value(joint.limits->upper));
      }
      limits.position_min[i] = joint.limits->lower;
      limits.position_max[i] = joint.limits->upper;
    }
  }

  auto arm = std::make_unique<KdlChainArm>(std::move(chain), std::move(sites), std::move(limits),
                                           options.gravity);
  // A joint that moves no mass makes M singular: the simulator could not solve for q̈.
  ArmData data = arm->make_data();
  Eigen::MatrixXd M;
  arm->mass_matrix(data, Eigen::VectorXd::Zero(dof), M);
  const double scale = M.diagonal().cwiseAbs().maxCoeff();
  for (int i = 0; i < dof; ++i) {
    if (!(M(i, i) > 1e-12 * scale) || !(scale > 0)) {
      fail(source, "joint '" + moving_joints[static_cast<std::size_t>(i)]->name +
                       "' moves no mass or inertia (singular mass matrix); add <inertial> to the "
                       "links it carries");
    }
  }
  if (Eigen::LLT<Eigen::MatrixXd>(M).info() != Eigen::Success) {
    fail(source, "mass matrix at q = 0 is not positive definite (check the <inertia> values)");
  }
  result.chain_urdf = chain_urdf_text(base_link, links, massive);
  result.model = std::move(arm);
  return result;
}

UrdfArm load_urdf(const std::string& path, const std::string& base_link, const std::string& tip_link,
                  const UrdfArmOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(path, "cannot open URDF file");
  std::ostringstream text;
  text << file.rdbuf();
  if (!file.good() && !file.eof()) fail(path, "cannot read URDF file");
  return parse_urdf(text.str(), base_link, tip_link, options, path);
}

std::unique_ptr<ArmModel> parse_urdf_arm(const std::string& xml, const std::string& base_link,
                                         const std::string& tip_link, const Eigen::Vector3d& gravity,
                                         const std::string& source_name) {
  UrdfArmOptions options;
  options.gravity = gravity;
  return parse_urdf(xml, base_link, tip_link, options, source_name).model;
}

std::unique_ptr<ArmModel> load_urdf_arm(const std::string& path, const std::string& base_link,
                                        const std::string& tip_link, const Eigen::Vector3d& gravity) {
  UrdfArmOptions options;
  options.gravity = gravity;
  return load_urdf(path, base_link, tip_link, options).model;
}

}  // namespace adaptarm::plant
