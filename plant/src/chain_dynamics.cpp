#include "chain_dynamics.hpp"

#include <cassert>
#include <cmath>

namespace adaptarm::plant {

namespace {

// The 3-vector algebra of the sweeps written out: Eigen's fixed-size 3×3 products are not
// inlined at -O2 and cost several times their arithmetic here (callgrind, docs/performance.md).
using Vec = Eigen::Vector3d;
using Mat = Eigen::Matrix3d;

inline Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// a × (0, 0, s): the cross product with a z-axis motion.
inline Vec cross_z(const Vec& a, double s) { return {a[1] * s, -a[0] * s, 0.0}; }
inline Vec times(const Mat& E, const Vec& x) {  // E x
  return {E(0, 0) * x[0] + E(0, 1) * x[1] + E(0, 2) * x[2], E(1, 0) * x[0] + E(1, 1) * x[1] + E(1, 2) * x[2],
          E(2, 0) * x[0] + E(2, 1) * x[1] + E(2, 2) * x[2]};
}
inline Vec times_transposed(const Mat& E, const Vec& x) {  // Eᵀ x
  return {E(0, 0) * x[0] + E(1, 0) * x[1] + E(2, 0) * x[2], E(0, 1) * x[0] + E(1, 1) * x[1] + E(2, 1) * x[2],
          E(0, 2) * x[0] + E(1, 2) * x[1] + E(2, 2) * x[2]};
}
inline Vec plus(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec minus(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec scaled(double s, const Vec& a) { return {s * a[0], s * a[1], s * a[2]}; }

}  // namespace

ChainDynamics::ChainDynamics(std::size_t bodies)
    : orientation_(bodies, Eigen::Matrix3d::Identity()),
      origin_(bodies, Eigen::Vector3d::Zero()),
      angular_(bodies, Eigen::Vector3d::Zero()),
      linear_(bodies, Eigen::Vector3d::Zero()),
      force_moment_(bodies, Eigen::Vector3d::Zero()),
      force_(bodies, Eigen::Vector3d::Zero()),
      gravity_(bodies, Eigen::Vector3d::Zero()),
      composite_mass_(bodies, 0.0),
      composite_moment_(bodies, Eigen::Vector3d::Zero()),
      composite_inertia_(bodies, Eigen::Matrix3d::Zero()) {}

void ChainDynamics::transforms(const std::vector<ChainBody>& bodies, const Eigen::VectorXd& q) {
  assert(bodies.size() == orientation_.size() && q.size() == Eigen::Index(bodies.size()));
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const ChainBody& body = bodies[i];
    const double qi = q[Eigen::Index(i)];
    Mat& E = orientation_[i];
    const Mat& R = body.rotation;
    if (body.prismatic) {
      E = R;
      origin_[i] = {body.translation[0] + qi * R(0, 2), body.translation[1] + qi * R(1, 2),
                    body.translation[2] + qi * R(2, 2)};
    } else {  // E = R · Rz(q)
      const double c = std::cos(qi), s = std::sin(qi);
      for (int k = 0; k < 3; ++k) {
        E(k, 0) = c * R(k, 0) + s * R(k, 1);
        E(k, 1) = c * R(k, 1) - s * R(k, 0);
        E(k, 2) = R(k, 2);
      }
      origin_[i] = body.translation;
    }
  }
}

void ChainDynamics::composite(const std::vector<ChainBody>& bodies, Eigen::MatrixXd& M,
                              Eigen::VectorXd* gravity_out) {
  const Eigen::Index n = Eigen::Index(bodies.size());
  M.resize(n, n);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    composite_mass_[b] = bodies[b].mass;
    composite_moment_[b] = bodies[b].first_moment;
    composite_inertia_[b] = bodies[b].inertia;
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const std::size_t b = std::size_t(i);
    const double m = composite_mass_[b];
    const Vec& h = composite_moment_[b];
    const Mat& J = composite_inertia_[b];
    // F = I_c S: the force that moves the composite body along its joint at unit rate.
    Vec moment, force;
    if (bodies[b].prismatic) {
      moment = cross_z(h, 1.0);
      force = {0.0, 0.0, m};
      M(i, i) = m;
    } else {
      moment = {J(0, 2), J(1, 2), J(2, 2)};
      force = {-h[1], h[0], 0.0};
      M(i, i) = J(2, 2);
    }
    if (gravity_out) {  // the subtree held against gravity: I_c (0, −g)
      const Vec& g = gravity_[b];
      (*gravity_out)[i] = bodies[b].prismatic ? -m * g[2] : h[1] * g[0] - h[0] * g[1];  // (h × −g)_z
    }
    for (Eigen::Index j = i; j > 0; --j) {  // carry F to each ancestor: M_{j-1, i} = S_{j-1}ᵀ F
      const std::size_t c = std::size_t(j);
      force = times(orientation_[c], force);
      moment = plus(times(orientation_[c], moment), cross(origin_[c], force));
      const double value = bodies[c - 1].prismatic ? force[2] : moment[2];
      M(j - 1, i) = value;
      M(i, j - 1) = value;
    }
    if (i > 0) {  // the composite body into its parent's frame (inertia about the parent origin)
      const Mat& E = orientation_[b];
      const Vec& r = origin_[b];
      const Vec hp = times(E, h);  // first moment about body i's origin, parent axes
      // J about the parent origin = E J Eᵀ − ([r]×[h']× + [h']×[r]×) − m [r]×[r]×, with
      // [a]×[b]× = b aᵀ − (a·b) 1.
      Mat EJ;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) EJ(k, l) = E(k, 0) * J(0, l) + E(k, 1) * J(1, l) + E(k, 2) * J(2, l);
      const double shift = 2.0 * (r[0] * hp[0] + r[1] * hp[1] + r[2] * hp[2]) +
                           m * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      Mat& Jp = composite_inertia_[b - 1];
      for (int k = 0; k < 3; ++k) {
        for (int l = k; l < 3; ++l) {  // symmetric: the upper triangle, mirrored
          double x = EJ(k, 0) * E(l, 0) + EJ(k, 1) * E(l, 1) + EJ(k, 2) * E(l, 2) - hp[k] * r[l] -
                     r[k] * hp[l] - m * r[k] * r[l];
          if (k == l) x += shift;
          Jp(k, l) += x;
          if (k != l) Jp(l, k) += x;
        }
      }
      composite_mass_[b - 1] += m;
      composite_moment_[b - 1] = plus(composite_moment_[b - 1], plus(hp, scaled(m, r)));
    }
  }
}

void ChainDynamics::mass_matrix(const std::vector<ChainBody>& bodies, const Eigen::VectorXd& q,
                                Eigen::MatrixXd& M) {
  transforms(bodies, q);
  composite(bodies, M, nullptr);
}

void ChainDynamics::gravity(const std::vector<ChainBody>& bodies, const Eigen::Vector3d& gravity,
                            const Eigen::VectorXd& q, Eigen::VectorXd& G) {
  const Eigen::Index n = Eigen::Index(bodies.size());
  transforms(bodies, q);
  G.resize(n);
  Vec g_parent = gravity;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    gravity_[b] = times_transposed(orientation_[b], g_parent);
    g_parent = gravity_[b];
    composite_mass_[b] = bodies[b].mass;
    composite_moment_[b] = bodies[b].first_moment;
  }
  // composite()'s G and its mass and first-moment recursion, without the inertias.
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const std::size_t b = std::size_t(i);
    const double m = composite_mass_[b];
    const Vec& h = composite_moment_[b];
    const Vec& g = gravity_[b];
    G[i] = bodies[b].prismatic ? -m * g[2] : h[1] * g[0] - h[0] * g[1];  // (h × −g)_z
    if (i > 0) {
      const Vec hp = times(orientation_[b], h);
      composite_mass_[b - 1] += m;
      composite_moment_[b - 1] = plus(composite_moment_[b - 1], plus(hp, scaled(m, origin_[b])));
    }
  }
}

void ChainDynamics::evaluate(const std::vector<ChainBody>& bodies, const Eigen::Vector3d& gravity,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                             Eigen::VectorXd& cqd, Eigen::VectorXd& G) {
  const Eigen::Index n = Eigen::Index(bodies.size());
  assert(qd.size() == n);
  transforms(bodies, q);
  cqd.resize(n);
  G.resize(n);

  // Forward: velocities and the velocity-product accelerations (q̈ = 0, no gravity: C q̇ alone),
  // then each body's Newton–Euler force f = I a + v ×* I v.
  Vec w_parent = Vec::Zero(), v_parent = Vec::Zero(), aw_parent = Vec::Zero(), av_parent = Vec::Zero();
  Vec g_parent = gravity;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t b = std::size_t(i);
    const ChainBody& body = bodies[b];
    const Mat& E = orientation_[b];
    const Vec& r = origin_[b];
    Vec w = times_transposed(E, w_parent);
    Vec v = times_transposed(E, plus(v_parent, cross(w_parent, r)));
    Vec aw = times_transposed(E, aw_parent);
    Vec av = times_transposed(E, plus(av_parent, cross(aw_parent, r)));
    gravity_[b] = times_transposed(E, g_parent);
    const double rate = qd[i];
    if (body.prismatic) {  // a += v ×ˆ (0, q̇ z)
      av = plus(av, cross_z(w, rate));
      v[2] += rate;
    } else {  // a += v ×ˆ (q̇ z, 0)
      aw = plus(aw, cross_z(w, rate));
      av = plus(av, cross_z(v, rate));
      w[2] += rate;
    }
    const Vec& h = body.first_moment;
    const Vec momentum_angular = plus(times(body.inertia, w), cross(h, v));
    const Vec momentum_linear = minus(scaled(body.mass, v), cross(h, w));
    force_moment_[b] = plus(plus(times(body.inertia, aw), cross(h, av)),
                            plus(cross(w, momentum_angular), cross(v, momentum_linear)));
    force_[b] = plus(minus(scaled(body.mass, av), cross(h, aw)), cross(w, momentum_linear));
    w_parent = w;
    v_parent = v;
    aw_parent = aw;
    av_parent = av;
    g_parent = gravity_[b];
  }
  // Backward: each joint takes its body's force, the parent the transformed rest.
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const std::size_t b = std::size_t(i);
    cqd[i] = bodies[b].prismatic ? force_[b][2] : force_moment_[b][2];
    if (i > 0) {
      const Vec f = times(orientation_[b], force_[b]);
      force_moment_[b - 1] = plus(force_moment_[b - 1], plus(times(orientation_[b], force_moment_[b]), cross(origin_[b], f)));
      force_[b - 1] = plus(force_[b - 1], f);
    }
  }
  composite(bodies, M, &G);
}

}  // namespace adaptarm::plant
