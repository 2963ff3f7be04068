// The estimator behind Aligner (src/pipeline/engine.hpp, private to the pipeline): an initial
// uncertainty found after the start (the vibration of t0 once measured) enters P exactly as if it
// had been in P0, Φ(t, t0) ΔP0 Φ(t, t0)ᵀ, while no measurement update has happened.
#include <gtest/gtest.h>

#include "engine.hpp"
#include "rigid_scene.hpp"
#include "tadds/core/units.hpp"

using namespace tadds;
using namespace tadds::pipeline;
using core::Vec3;

namespace {

AlignerConfig config(const test::RigidScene& s) {
  AlignerConfig c;
  c.variant = filter::Variant::kVAtt;
  c.q_ab_nominal = s.q_ab_nominal;
  c.lever_arm_a_m = s.lever_arm_nominal_a_m;
  c.filter.init_flex_sigma_b_rad = Vec3::Constant(units::arcmin(0.1));
  return c;
}

/// Propagates over `n` SIMU samples with no MINS data (no update), then the (δV, φ, ...) covariance.
Eigen::MatrixXd propagate(detail::EngineBase& e, const test::RigidScene& s, std::size_t n,
                          const Vec3& late_att_var = Vec3::Zero(), const Vec3& late_vel_var = Vec3::Zero()) {
  e.init(s.imu[0], s.nav[0]);
  for (std::size_t j = 1; j <= n; ++j) e.step(s.imu[j], nullptr);
  if (!late_att_var.isZero() || !late_vel_var.isZero()) {
    EXPECT_TRUE(e.add_initial_noise(late_att_var, late_vel_var));
  }
  return e.snapshot().P_common;
}

}  // namespace

TEST(Engine, AnInitialUncertaintyAddedLaterIsTheOneThatWasInP0) {
  test::RigidSceneConfig sc;
  sc.duration_s = 12.0;  // the C-manoeuvre's start: a turn in, so Φ couples φ into δV
  const test::RigidScene s = make_rigid_scene(sc);
  const Vec3 att_var = Vec3(units::arcmin(4.0), units::arcmin(2.0), units::arcmin(6.0)).cwiseAbs2();
  const double vel_var = 0.02 * 0.02;  // the same on every axis: then C_bn0 diag(v) C_bn0ᵀ = v I in n too
  const double vel0 = 0.01;

  AlignerConfig in_p0 = config(s);
  in_p0.filter.init_att_vib_sigma_b_rad = att_var.cwiseSqrt();
  in_p0.filter.init_vel_sigma_n_mps = Vec3::Constant(std::sqrt(vel0 * vel0 + vel_var));
  AlignerConfig later = config(s);
  later.filter.init_vel_sigma_n_mps = Vec3::Constant(vel0);

  const std::size_t n = 2000;  // 10 s at 200 Hz
  const auto a = detail::make_engine_vatt21(in_p0);
  const auto b = detail::make_engine_vatt21(later);
  const auto c = detail::make_engine_vatt21(later);
  const Eigen::MatrixXd pa = propagate(*a, s, n);
  const Eigen::MatrixXd pb = propagate(*b, s, n, att_var, Vec3::Constant(vel_var));
  const Eigen::MatrixXd pc = propagate(*c, s, n);
  EXPECT_LT((pa - pb).cwiseAbs().maxCoeff(), 1e-9 * pa.cwiseAbs().maxCoeff()) << "P0 against later:\n" << pa - pb;
  // and the addition is not nothing: φ grew, and δV with it through the turn
  EXPECT_GT(Eigen::MatrixXd(pb - pc).block(3, 3, 3, 3).trace(), 0.5 * att_var.sum());
  EXPECT_GT(Eigen::MatrixXd(pb - pc).block(0, 3, 3, 3).cwiseAbs().maxCoeff(),
            1e-3 * std::sqrt(vel_var * att_var.maxCoeff()));
}

TEST(Engine, AnInitialUncertaintyCannotBeAddedAfterAnUpdate) {
  test::RigidSceneConfig sc;
  sc.duration_s = 3.0;
  const test::RigidScene s = make_rigid_scene(sc);
  const AlignerConfig cfg = config(s);
  const auto e = detail::make_engine_vatt21(cfg);
  e->init(s.imu[0], s.nav[0]);
  std::size_t i = 0;
  for (std::size_t j = 1; j < s.imu.size(); ++j) {
    while (i + 1 < s.nav.size() && s.nav[i + 1].stamp_ns <= s.imu[j].stamp_ns) ++i;
    e->step(s.imu[j], &s.nav[i]);
  }
  ASSERT_GT(e->att_c.applied, 0u);
  const Eigen::MatrixXd before = e->snapshot().P_common;
  EXPECT_FALSE(e->add_initial_noise(Vec3::Constant(1e-6), Vec3::Constant(1e-4)));
  EXPECT_EQ(e->snapshot().P_common, before);
}
