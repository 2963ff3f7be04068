// The error-state filter core: structured propagation, Joseph update, gating, covariance repair.
#include <gtest/gtest.h>

#include <random>

#include "tadds/filter/ekf.hpp"

using namespace tadds::filter;
using L = LayoutVAtt;
using Cov = StateCov<L>;
using Vec = StateVec<L>;

namespace {

Cov random_spd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Cov a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  Cov p = a * a.transpose() / L::kN;
  p.diagonal().array() += 0.1;
  // spread the scales like the real states do (m/s ... rad/s)
  Vec s;
  for (int i = 0; i < L::kN; ++i) s(i) = std::pow(10.0, -(i / 3));
  return s.asDiagonal() * p * s.asDiagonal();
}

MeasJac<L, 3> random_H(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  MeasJac<L, 3> h = MeasJac<L, 3>::Zero();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 9; ++c) h(r, c) = n(rng);
  return h;
}

}  // namespace

TEST(Ekf, StructuredPropagationEqualsDense) {
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n(0.0, 1.0);
  Ekf<L> f;
  Vec x;
  for (int i = 0; i < L::kN; ++i) x(i) = n(rng);
  const Cov p = random_spd(rng);
  f.reset(x, p);
  DiscreteModel<L> d;
  for (int i = 0; i < d.phi_top.size(); ++i) d.phi_top.data()[i] = 0.1 * n(rng);
  d.phi_top.leftCols<kDyn>().diagonal().array() += 1.0;
  d.phi_top.middleCols<9>(12).setZero();  // F has no ζ / δr columns in rows 0..5
  d.flex_phi = Eigen::Vector3d(0.99, 0.95, 0.9).asDiagonal();
  d.qd = random_spd(rng) * 1e-3;
  f.propagate(d);
  const Cov phi = d.phi();
  const Cov ref = phi * p * phi.transpose() + d.qd;
  EXPECT_LT((f.P() - ref).norm(), 1e-14 * ref.norm());
  EXPECT_LT((f.x() - phi * x).norm(), 1e-14 * x.norm());
}

TEST(Ekf, StructuredPropagationEqualsDenseWithBothSecondOrderFlexures) {
  using L30 = LayoutVAtt30;
  std::mt19937_64 rng(43);
  std::normal_distribution<double> n(0.0, 1.0);
  Ekf<L30> f;
  StateVec<L30> x;
  for (int i = 0; i < L30::kN; ++i) x(i) = n(rng);
  Eigen::Matrix<double, L30::kN, L30::kN> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  StateCov<L30> p = a * a.transpose() / L30::kN;
  p.diagonal().array() += 0.1;
  f.reset(x, p);
  DiscreteModel<L30> d;
  for (int i = 0; i < d.phi_top.size(); ++i) d.phi_top.data()[i] = 0.1 * n(rng);
  d.phi_top.leftCols<kDyn>().diagonal().array() += 1.0;
  d.phi_top.rightCols<L30::kN - 12>().setZero();  // F has no ζ / δr / r_f columns in rows 0..5
  const Flex2Step s1 = Flex2Step::of(6.7, 1.0, 0.005), s2 = Flex2Step::of(2.5, 1.0, 0.005);
  for (int i = 0; i < 3; ++i) {
    d.flex_phi(i, i) = s1.phi(0, 0);
    d.flex_phi(i, 3 + i) = s1.phi(0, 1);
    d.flex_phi(3 + i, i) = s1.phi(1, 0);
    d.flex_phi(3 + i, 3 + i) = s1.phi(1, 1);
    d.lever_flex_phi(i, i) = s2.phi(0, 0);
    d.lever_flex_phi(i, 3 + i) = s2.phi(0, 1);
    d.lever_flex_phi(3 + i, i) = s2.phi(1, 0);
    d.lever_flex_phi(3 + i, 3 + i) = s2.phi(1, 1);
  }
  Eigen::Matrix<double, L30::kN, L30::kN> b;
  for (int i = 0; i < b.size(); ++i) b.data()[i] = n(rng);
  d.qd = 1e-3 * b * b.transpose();
  f.propagate(d);
  const StateCov<L30> phi = d.phi();
  const StateCov<L30> ref = phi * p * phi.transpose() + d.qd;
  EXPECT_LT((f.P() - ref).norm(), 1e-14 * ref.norm());
  EXPECT_LT((f.x() - phi * x).norm(), 1e-14 * x.norm());
}

TEST(Ekf, ARestartedStateIsNewAndIndependent) {
  Ekf<L> ekf;
  Cov p = Cov::Random();
  p = (p * p.transpose()).eval() + Cov::Identity();
  Vec x = Vec::Random();
  ekf.reset(x, p);
  const int i = L::kZetaFlex + 1;
  ekf.restart_state(i, 4.0);
  EXPECT_EQ(ekf.x()(i), 0.0);
  EXPECT_EQ(ekf.P()(i, i), 4.0);
  for (int j = 0; j < L::kN; ++j) {
    if (j == i) continue;
    EXPECT_EQ(ekf.P()(i, j), 0.0);
    EXPECT_EQ(ekf.P()(j, i), 0.0);
    EXPECT_EQ(ekf.x()(j), x(j));
    for (int k = 0; k < L::kN; ++k) {
      if (k != i) {
        EXPECT_EQ(ekf.P()(j, k), p(j, k));
      }
    }
  }
}

TEST(Ekf, JosephUpdateEqualsInformationForm) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Cov p = random_spd(rng);
    const MeasJac<L, 3> H = random_H(rng);
    const Eigen::Matrix3d R = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
    const Eigen::Vector3d nu(n(rng), n(rng), n(rng));
    Ekf<L> f;
    f.reset(Vec::Zero(), p);
    UpdateCounters c;
    ASSERT_EQ(f.update<3>(nu, H, R, GateConfig{}, c), UpdateOutcome::kApplied);
    const Cov info = p.inverse() + H.transpose() * R.inverse() * H;
    const Cov p_ref = info.inverse();
    const Vec x_ref = p_ref * H.transpose() * R.inverse() * nu;
    EXPECT_LT((f.P() - p_ref).norm(), 1e-9 * p_ref.norm());
    EXPECT_LT((f.x() - x_ref).norm(), 1e-9 * (1 + x_ref.norm()));
    EXPECT_EQ(f.P(), f.P().transpose());
    const Eigen::Matrix3d S = H * p * H.transpose() + R;
    EXPECT_NEAR(c.last_nis, nu.dot(S.inverse() * nu), 1e-9 * c.last_nis);
    EXPECT_EQ(c.applied, 1u);
  }
}

TEST(Ekf, GateRejectsCountsAndLeavesTheFilterUntouchedThenForcesAfterTheLimit) {
  std::mt19937_64 rng(43);
  const Cov p = random_spd(rng);
  const MeasJac<L, 3> H = random_H(rng);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 0.01;
  Ekf<L> f;
  f.reset(Vec::Zero(), p);
  UpdateCounters c;
  const GateConfig gate{16.27, 3};  // χ²_3 at 0.999
  const Eigen::Vector3d big(1e3, 0, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f.update<3>(big, H, R, gate, c), UpdateOutcome::kGated);
    EXPECT_EQ(f.P(), p);
    EXPECT_EQ(f.x(), Vec::Zero());
  }
  EXPECT_EQ(c.rejected, 3u);
  EXPECT_EQ(c.consecutive_rejected, 3u);
  EXPECT_GT(c.last_nis, 16.27);
  EXPECT_EQ(f.update<3>(big, H, R, gate, c), UpdateOutcome::kForced);
  EXPECT_EQ(c.applied, 1u);
  EXPECT_EQ(c.forced, 1u);
  EXPECT_EQ(c.consecutive_rejected, 0u);
  EXPECT_NE(f.x(), Vec::Zero());
  // a small innovation passes
  EXPECT_EQ(f.update<3>(Eigen::Vector3d(1e-3, 0, 0), H, R, gate, c), UpdateOutcome::kApplied);
}

TEST(Ekf, SingularInnovationCovarianceIsRejectedNotApplied) {
  Ekf<L> f;
  const Cov p = Cov::Identity();
  f.reset(Vec::Zero(), p);
  UpdateCounters c;
  const MeasJac<L, 3> H = MeasJac<L, 3>::Zero();
  EXPECT_EQ(f.update<3>(Eigen::Vector3d(1, 2, 3), H, Eigen::Matrix3d::Zero(), GateConfig{}, c),
            UpdateOutcome::kSingular);
  EXPECT_EQ(c.rejected, 1u);
  EXPECT_EQ(f.P(), p);
  // a NaN innovation too
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.update<3>(Eigen::Vector3d(nan, 0, 0), H, Eigen::Matrix3d::Identity(), GateConfig{}, c),
            UpdateOutcome::kSingular);
  EXPECT_TRUE(f.x().allFinite());
}

TEST(Ekf, CovarianceCheckRepairsAnIndefiniteP) {
  std::mt19937_64 rng(44);
  const Cov good = random_spd(rng);
  Ekf<L> f;
  f.reset(Vec::Zero(), good);
  EXPECT_EQ(f.check_covariance(Cov::Identity()), CovarianceStatus::kOk);
  EXPECT_EQ(f.P(), good);
  // break it: a negative variance and an impossible correlation
  Cov bad = good;
  bad(4, 4) = -bad(4, 4);
  bad(10, 11) = bad(11, 10) = 5.0 * std::sqrt(good(10, 10) * good(11, 11));
  f.reset(Vec::Zero(), bad);
  EXPECT_EQ(f.check_covariance(Cov::Identity() * 7.0), CovarianceStatus::kRepaired);
  EXPECT_EQ(Eigen::LLT<Cov>(f.P()).info(), Eigen::Success);
  EXPECT_GT(f.P()(4, 4), 0.0);
  // the untouched, well-conditioned part stays close to what it was
  EXPECT_NEAR(f.P()(0, 0), good(0, 0), 0.5 * good(0, 0));
  // non-finite: reset to the fallback
  bad(3, 3) = std::numeric_limits<double>::infinity();
  f.reset(Vec::Zero(), bad);
  EXPECT_EQ(f.check_covariance(Cov::Identity() * 7.0), CovarianceStatus::kReset);
  EXPECT_EQ(f.P(), Cov::Identity() * 7.0);
}

TEST(Ekf, AttitudeResetJacobianIsTheDerivativeOfTheRedefinedError) {
  // φ' = log(exp(φ) exp(−φ̂)) (the error after C̃ ← exp([φ̂×]) C̃); its Jacobian at φ = φ̂.
  namespace so3 = tadds::filter::so3;
  for (const Eigen::Vector3d& phi_hat : {Eigen::Vector3d(0.01, -0.02, 0.015), Eigen::Vector3d(0.3, 0.1, -0.2)}) {
    Eigen::Matrix3d num;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = 1e-6 * Eigen::Vector3d::Unit(k);
      num.col(k) = (so3::log(so3::exp(phi_hat + d) * so3::exp(-phi_hat)) -
                    so3::log(so3::exp(phi_hat - d) * so3::exp(-phi_hat))) /
                   2e-6;
    }
    EXPECT_LT((attitude_reset_jacobian(phi_hat) - num).norm(), 1e-8);
  }
  // and transform_block applies it to rows and columns of one block only
  std::mt19937_64 rng(45);
  const Cov p = random_spd(rng);
  Ekf<L> f;
  f.reset(Vec::Zero(), p);
  const Eigen::Matrix3d G = attitude_reset_jacobian(Eigen::Vector3d(0.1, 0.2, 0.3));
  f.transform_block(L::kPhi, G);
  Cov t = Cov::Identity();
  t.block<3, 3>(L::kPhi, L::kPhi) = G;
  EXPECT_LT((f.P() - t * p * t.transpose()).norm(), 1e-15 * p.norm());
}
