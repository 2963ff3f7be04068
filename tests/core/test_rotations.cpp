#include <gtest/gtest.h>

#include <random>

#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"

using namespace tadds::core;

namespace {
Vec3 random_rpy(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> roll(-3.1, 3.1), pitch(-1.5, 1.5), yaw(-3.1, 3.1);
  return {roll(rng), pitch(rng), yaw(rng)};
}
}  // namespace

TEST(Rotations, SkewIsCrossProduct) {
  const Vec3 a(0.3, -1.2, 2.5), b(-0.7, 0.1, 0.9);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee(skew(a)) - a).norm(), 1e-15);
}

TEST(Rotations, EulerMatchesElementaryRotations321) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 e = random_rpy(rng);
    const Mat3 ref = (Eigen::AngleAxisd(e.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(e.y(), Vec3::UnitY()) *
                      Eigen::AngleAxisd(e.x(), Vec3::UnitX()))
                         .toRotationMatrix();
    EXPECT_LT((euler_to_dcm(e) - ref).norm(), 1e-14);
  }
}

TEST(Rotations, EulerRoundTrip) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 e = random_rpy(rng);
    EXPECT_LT((dcm_to_euler(euler_to_dcm(e)) - e).norm(), 1e-12);
    EXPECT_LT((quat_to_euler(euler_to_quat(e)) - e).norm(), 1e-12);
  }
}

TEST(Rotations, RotationVectorRoundTripAllAngles) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.1, 1.0, 3.0, 3.14}) {
    for (int i = 0; i < 20; ++i) {
      const Vec3 rv = angle * Vec3(u(rng), u(rng), u(rng)).normalized();
      const Quat q = rotvec_to_quat(rv);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
      EXPECT_LT((quat_to_rotvec(q) - rv).norm(), 1e-13 * std::max(1.0, angle)) << angle;
      const Mat3 ref =
          angle > 0 ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix() : Mat3::Identity().eval();
      EXPECT_LT((rotvec_to_dcm(rv) - ref).norm(), 1e-14);
    }
  }
}

TEST(Rotations, SmallAngleErrorModel) {
  // (I - [phi x]) C agrees with exp(-[phi x]) C to second order in |phi|.
  const Mat3 c = euler_to_dcm(Vec3(0.2, -0.3, 1.1));
  for (double a : {1e-2, 1e-3, 1e-4}) {
    const Vec3 phi = a * Vec3(0.6, -0.8, 0.0);
    const Mat3 exact = rotvec_to_dcm(-phi) * c;
    const Mat3 approx = (Mat3::Identity() - skew(phi)) * c;
    EXPECT_LT((exact - approx).norm(), a * a);
  }
}

TEST(Units, Conversions) {
  EXPECT_DOUBLE_EQ(tadds::units::deg(180.0), tadds::units::kPi);
  EXPECT_NEAR(tadds::units::kDegPerHour_radps, 4.84813681109536e-6, 1e-19);
  EXPECT_NEAR(tadds::units::kMicroG_mps2 * 200.0, 1.96133e-3, 1e-12);
}

TEST(Rotations, So3JacobiansByFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double angle : {0.0, 1e-5, 1e-3, 0.02, 0.5, 2.0, 3.0}) {
    const Vec3 rv = angle * Vec3(u(rng), u(rng), u(rng)).normalized();
    const Mat3 jl = so3_left_jacobian(rv), jr = so3_right_jacobian(rv);
    const Mat3 c = rotvec_to_dcm(rv);
    // exp(rv + δ) exp(rv)^T = exp(J_l δ) and exp(rv)^T exp(rv + δ) = exp(J_r δ), column by column.
    for (int i = 0; i < 3; ++i) {
      Vec3 d = Vec3::Zero();
      d[i] = 1e-6;
      const Vec3 left = (dcm_to_rotvec(rotvec_to_dcm(rv + d) * c.transpose()) -
                         dcm_to_rotvec(rotvec_to_dcm(rv - d) * c.transpose())) /
                        2e-6;
      const Vec3 right = (dcm_to_rotvec(c.transpose() * rotvec_to_dcm(rv + d)) -
                          dcm_to_rotvec(c.transpose() * rotvec_to_dcm(rv - d))) /
                         2e-6;
      EXPECT_LT((left - jl.col(i)).norm(), 1e-8) << angle;
      EXPECT_LT((right - jr.col(i)).norm(), 1e-8) << angle;
    }
    EXPECT_LT((so3_left_jacobian_inv(rv) * jl - Mat3::Identity()).norm(), 1e-13) << angle;
  }
}

TEST(Rotations, RateOfARotationVector) {
  // d/dt exp([θ(t)×]) = [(J_l θ̇)×] exp([θ(t)×]) along a curved path θ(t).
  auto theta = [](double t) { return Vec3(0.3 * std::sin(t), -0.2 + 0.5 * t * t, 0.7 * std::cos(2 * t)); };
  auto theta_d = [](double t) { return Vec3(0.3 * std::cos(t), t, -1.4 * std::sin(2 * t)); };
  for (double t : {0.1, 0.6, 1.3}) {
    const double h = 1e-6;
    const Mat3 dc = (rotvec_to_dcm(theta(t + h)) - rotvec_to_dcm(theta(t - h))) / (2 * h);
    const Mat3 ref = skew(so3_left_jacobian(theta(t)) * theta_d(t)) * rotvec_to_dcm(theta(t));
    EXPECT_LT((dc - ref).norm(), 1e-8);
  }
}

TEST(Rotations, SmallAngleIdentities) {
  const Mat3 c = euler_to_dcm(Vec3(-0.4, 0.25, 2.0));
  for (double a : {1e-3, 1e-5, 1e-7}) {
    const Vec3 phi = a * Vec3(0.3, -0.5, 0.81).normalized();
    // Reading φ back from a computed attitude C̃ = exp(-[φ×]) C: vee(I - C̃ Cᵀ) = φ + O(φ²).
    const Mat3 ct = rotvec_to_dcm(-phi) * c;
    EXPECT_LT((vee(Mat3::Identity() - ct * c.transpose()) - phi).norm(), a * a);
    EXPECT_LT((dcm_to_rotvec(c * ct.transpose()) - phi).norm(), 1e-15 + 1e-9 * a);
    // Small rotation: quaternion [1, φ/2], Euler angles of I + [φ×] equal φ to first order.
    const Quat q = rotvec_to_quat(phi);
    EXPECT_LT((2.0 * q.vec() - phi).norm(), a * a * a);
    EXPECT_LT((dcm_to_euler(rotvec_to_dcm(phi)) - phi).norm(), a * a);
    // Composition of small rotations adds to first order, with the ½[φ1×]φ2 term at second order.
    const Vec3 phi2 = a * Vec3(-0.7, 0.2, 0.4);
    const Vec3 sum = dcm_to_rotvec(rotvec_to_dcm(phi) * rotvec_to_dcm(phi2));
    EXPECT_LT((sum - (phi + phi2 + 0.5 * phi.cross(phi2))).norm(), 10 * a * a * a + 1e-15);
  }
}

TEST(Rotations, TheKeptPartOfASplitStreamDoesNotConeAwayFromTheWhole) {
  // 20 s at 200 Hz of a turning body with an 8 Hz vibration on all three axes (4′, the axes out of
  // phase), split as a denoiser splits it: a kept part (the turn and most of the vibration) and a
  // removed part (a phase-shifted fifth of the vibration and a 15 Hz residue). R integrates the
  // whole increments, D the kept ones; R = D exp([ρ×]) should hold with ρ the removed angle.
  const double dt = 0.005, w8 = 2.0 * tadds::units::kPi * 8.0, w15 = 2.0 * tadds::units::kPi * 15.0;
  const double amp = tadds::units::arcmin(4.0);
  const auto kept_angle = [&](double t) {
    return Vec3(0.05 * t + 0.8 * amp * std::sin(w8 * t), 0.02 * std::sin(0.3 * t) + 0.8 * amp * std::sin(w8 * t + 2.1),
                0.1 * t + 0.8 * amp * std::sin(w8 * t + 4.2));
  };
  const auto removed_angle = [&](double t) {
    return Vec3(0.45 * amp * std::sin(w8 * t + 0.4) + 0.05 * amp * std::sin(w15 * t),
                0.45 * amp * std::sin(w8 * t + 2.5) + 0.05 * amp * std::sin(w15 * t + 1.0),
                0.45 * amp * std::sin(w8 * t + 4.6) + 0.05 * amp * std::sin(w15 * t + 2.0));
  };
  const auto vibration = [&](double t) -> Vec3 {  // the kept angle's oscillating part
    return 0.8 * amp * Vec3(std::sin(w8 * t), std::sin(w8 * t + 2.1), std::sin(w8 * t + 4.2));
  };
  Quat r_whole = Quat::Identity();
  Vec3 rho = removed_angle(0.0);  // the split starts with the removed part's angle
  Quat d_plain(rotvec_to_dcm(-rho)), d_full = d_plain, d_osc = d_plain;
  double err_plain = 0.0, err_full = 0.0, err_osc = 0.0;
  const auto err = [&](const Quat& d) {
    return dcm_to_rotvec((d.toRotationMatrix() * rotvec_to_dcm(rho)).transpose() * r_whole.toRotationMatrix()).norm();
  };
  for (int k = 1; k <= 4000; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    const Vec3 a = kept_angle(t1) - kept_angle(t0), r = removed_angle(t1) - removed_angle(t0);
    const Vec3 a_osc = vibration(t1) - vibration(t0);
    r_whole = (r_whole * rotvec_to_quat(a + r)).normalized();
    d_plain = (d_plain * rotvec_to_quat(a)).normalized();
    d_full = (d_full * rotvec_to_quat(a + split_coning(a, rho, r))).normalized();
    d_osc = (d_osc * rotvec_to_quat(a + split_coning(a_osc, rho, r))).normalized();
    rho += r;
    err_plain = std::max(err_plain, err(d_plain));
    err_full = std::max(err_full, err(d_full));
    err_osc = std::max(err_osc, err(d_osc));
  }
  std::printf(
      "largest |log((D exp(rho))^T R)| over 20 s: plain %.3g rad, with the coning %.3g rad (of the kept "
      "oscillation only %.3g rad)\n",
      err_plain, err_full, err_osc);
  // the parts' coning: the axes' phases make the vibration a coning motion, so here it is a drift
  // (arcminutes in 20 s); for independent axes it is a random walk
  EXPECT_GT(err_plain, tadds::units::arcmin(1.0));
  EXPECT_LT(err_full, 0.002 * err_plain);
  // without the turn's part the error is the first-order wobble of the turn against ρ: bounded
  EXPECT_LT(err_osc, 0.05 * err_plain);
}
