#include "adaptarm/plant/two_link_paper_arm.hpp"

#include "plant_test_util.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <random>

namespace adaptarm::plant {
namespace {

constexpr int kRandomStates = 200;

// f(q, q̇) on kRandomStates states drawn from `seed`: |q_i| ≤ π rad, |q̇_i| ≤ 3 rad/s.
template <class F>
void for_random_states(std::uint64_t seed, F f) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < kRandomStates; ++trial) {
    const Eigen::VectorXd q = test::random_vector(rng, 2, M_PI);
    const Eigen::VectorXd qd = test::random_vector(rng, 2, 3.0);
    f(q, qd);
  }
}

TEST(TwoLinkPaperArm, MassMatrixIsSymmetricPositiveDefinite) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  Eigen::MatrixXd M;
  for_random_states(42, [&](const Eigen::VectorXd& q, const Eigen::VectorXd&) {
    arm.mass_matrix(data, q, M);
    EXPECT_EQ((M - M.transpose()).norm(), 0.0);  // the off-diagonals are one computed value
    // det M = m2 l2² l1² (m1 + m2 s2²) ≥ m1 m2 l1² l2² = 3.84 > 0: far from 0, so 1e-3 is safe.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 1e-3);
  });
}

TEST(TwoLinkPaperArm, MassMatrixMatchesPaperAtZero) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  Eigen::MatrixXd M;
  arm.mass_matrix(data, Eigen::Vector2d::Zero(), M);
  // (3+2)·0.64 + 2·1 + 2·2·0.8 = 8.4; 2 + 1.6 = 3.6; m2 l2² = 2. Exact in binary to ~1 ulp.
  EXPECT_NEAR(M(0, 0), 8.4, 1e-12);
  EXPECT_NEAR(M(0, 1), 3.6, 1e-12);
  EXPECT_NEAR(M(1, 1), 2.0, 1e-12);
}

TEST(TwoLinkPaperArm, MassRateMinusTwoCoriolisIsSkewSymmetric) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  Eigen::MatrixXd C;
  for_random_states(7, [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    arm.coriolis_matrix(data, q, qd, C);
    // ε = 1e-5: truncation ε²·|M'''|·|q̇|³ ≈ 1e-10·3.2·27 ≈ 1e-8, rounding 1e-16·8/1e-5 ≈ 1e-10.
    const Eigen::MatrixXd N = test::mass_matrix_rate(arm, data, q, qd, 1e-5) - 2 * C;
    EXPECT_LT((N + N.transpose()).norm(), 1e-7) << "q = " << q.transpose();
  });
}

TEST(TwoLinkPaperArm, CoriolisVectorIsMatrixTimesVelocity) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  Eigen::MatrixXd C;
  Eigen::VectorXd cqd;
  for_random_states(11, [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    arm.coriolis_matrix(data, q, qd, C);
    arm.coriolis_vector(data, q, qd, cqd);
    // Same products in another order: a few ulp of |h q̇²| ≤ 1.6·9·2.
    EXPECT_LT((C * qd - cqd).norm(), 1e-12);
  });
}

TEST(TwoLinkPaperArm, GravityIsGradientOfPotentialEnergy) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  Eigen::VectorXd G;
  for_random_states(3, [&](const Eigen::VectorXd& q, const Eigen::VectorXd&) {
    arm.gravity(data, q, G);
    // ε = 1e-6: truncation ε²·|V'''| ≈ 1e-12·70, rounding 1e-16·70/1e-6 ≈ 1e-8.
    EXPECT_LT((G - test::potential_gradient(arm, data, q, 1e-6)).norm(), 1e-7);
  });
}

// The simulator integrates with dynamics_terms; the controllers' models and the truth topic use
// the three separate functions. They must agree bit for bit (lockstep equals sim, recorded
// truth equals the integrated plant), with payloads and with the printed-G1 flag.
TEST(TwoLinkPaperArm, DynamicsTermsEqualTheSeparateFunctionsBitForBit) {
  std::mt19937_64 rng(12);
  for (const bool typo : {false, true}) {
    TwoLinkParams params;
    params.paper_typo_g1 = typo;
    const TwoLinkPaperArm arm(params);
    ArmData data = arm.make_data();
    arm.set_payload(data, 1, 0.7);
    Eigen::MatrixXd M, M_ref;
    Eigen::VectorXd cqd, cqd_ref, G, G_ref;
    for (int trial = 0; trial < kRandomStates; ++trial) {
      const Eigen::VectorXd q = test::random_vector(rng, 2, 4 * M_PI);
      const Eigen::VectorXd qd = test::random_vector(rng, 2, 5.0);
      arm.dynamics_terms(data, q, qd, M, cqd, G);
      arm.mass_matrix(data, q, M_ref);
      arm.coriolis_vector(data, q, qd, cqd_ref);
      arm.gravity(data, q, G_ref);
      EXPECT_EQ(M, M_ref);
      EXPECT_EQ(cqd, cqd_ref);
      EXPECT_EQ(G, G_ref);
    }
  }
}

TEST(TwoLinkPaperArm, TypoFlagReproducesPrintedG1) {
  TwoLinkParams params;
  params.paper_typo_g1 = true;
  const TwoLinkPaperArm printed(params);
  const TwoLinkPaperArm corrected{TwoLinkParams{}};
  const Eigen::Vector2d q(0.3, -1.1);
  Eigen::VectorXd G_printed, G_corrected;
  ArmData printed_data = printed.make_data(), corrected_data = corrected.make_data();
  printed.gravity(printed_data, q, G_printed);
  corrected.gravity(corrected_data, q, G_corrected);
  const double c12 = std::cos(q[0] + q[1]);
  // The printed formula: (m1 + m2) l1 g cos(q2) + m2 l2 g cos(q1 + q2); rounding only.
  EXPECT_NEAR(G_printed[0], 5 * 0.8 * 10 * std::cos(q[1]) + 2 * 10 * c12, 1e-12);
  EXPECT_NEAR(G_corrected[0], 5 * 0.8 * 10 * std::cos(q[0]) + 2 * 10 * c12, 1e-12);
  EXPECT_EQ(G_printed[1], G_corrected[1]);  // G2 is the same formula in both
}

TEST(TwoLinkPaperArm, PayloadAddsToTipMass) {
  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData loaded = arm.make_data();
  arm.set_payload(loaded, 1, 5.0);
  arm.set_payload(loaded, 1, 1.5);  // sets, does not add
  TwoLinkParams heavier;
  heavier.m2 += 1.5;
  const TwoLinkPaperArm reference(heavier);
  ArmData reference_data = reference.make_data();

  const Eigen::Vector2d q(0.4, 0.9), qd(-1.0, 2.0);
  Eigen::MatrixXd M_loaded, M_reference, M_nominal;
  Eigen::VectorXd G_loaded, G_reference;
  arm.mass_matrix(loaded, q, M_loaded);
  reference.mass_matrix(reference_data, q, M_reference);
  arm.gravity(loaded, q, G_loaded);
  reference.gravity(reference_data, q, G_reference);
  EXPECT_DOUBLE_EQ(loaded.payload(1), 1.5);
  EXPECT_LT((M_loaded - M_reference).norm(), 1e-12);  // same formula, rounding only
  EXPECT_LT((G_loaded - G_reference).norm(), 1e-12);

  // Link 0's payload sits at the elbow: M gains m l1² in the top-left entry only. The payload
  // is the data's: a second data of the same model stays nominal.
  ArmData elbow = arm.make_data(), nominal = arm.make_data();
  arm.set_payload(elbow, 0, 2.0);
  arm.mass_matrix(elbow, q, M_loaded);
  arm.mass_matrix(nominal, q, M_nominal);
  Eigen::Matrix2d expected_change = Eigen::Matrix2d::Zero();
  expected_change(0, 0) = 2.0 * 0.8 * 0.8;
  EXPECT_LT((M_loaded - M_nominal - expected_change).norm(), 1e-12);
  EXPECT_EQ(nominal.payload(0), 0.0);
}

TEST(TwoLinkPaperArm, RejectsBadParametersAndPayloads) {
  TwoLinkParams params;
  params.m1 = -1;
  try {
    TwoLinkPaperArm arm(params);
    FAIL() << "negative m1 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("m1 = -1"), std::string::npos) << error.what();
  }
  params = TwoLinkParams{};
  params.l2 = std::nan("");
  EXPECT_THROW(TwoLinkPaperArm{params}, std::invalid_argument);

  const TwoLinkPaperArm arm{TwoLinkParams{}};
  ArmData data = arm.make_data();
  try {
    arm.set_payload(data, 2, 1.0);
    FAIL() << "link 2 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("link = 2: must be in [0, 2)"), std::string::npos) << error.what();
  }
  EXPECT_THROW(arm.set_payload(data, 0, -0.1), std::invalid_argument);
  EXPECT_EQ(data.payload(0), 0.0);  // a refused payload leaves the data as it was
  EXPECT_THROW(data.payload(-1), std::invalid_argument);
}

}  // namespace
}  // namespace adaptarm::plant
