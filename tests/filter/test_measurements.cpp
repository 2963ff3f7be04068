// Velocity and attitude matching: z built from synthesized true + erroneous data equals h(x) of
// the true error state exactly, and H equals the numerical Jacobian of h.
#include <gtest/gtest.h>

#include <random>

#include "tadds/core/earth.hpp"
#include "tadds/core/units.hpp"
#include "tadds/filter/measurements.hpp"

using namespace tadds::core;
using namespace tadds::filter;
using tadds::units::kDegToRad;

namespace {

Vec3 rnd(std::mt19937_64& rng, double s) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return s * Vec3(u(rng), u(rng), u(rng));
}

/// A consistent scene: true SIMU and MINS attitudes, mounting, lever arm, rates and the errors.
struct Scene {
  Mat3 C_bn, C_ab, C_an;
  Vec3 w_ia, w_ie_n, v_m, r_nom, r_true;
  Vec3 dv, phi, zeta_s, zeta_f;
  Vec3 r_flex = Vec3::Zero(), r_flex_rate = Vec3::Zero();  // linear flexure (30 states only)
};

Scene random_scene(std::mt19937_64& rng, double err_deg) {
  Scene s;
  s.C_bn = euler_to_dcm(rnd(rng, 1.5));
  s.C_ab = euler_to_dcm(rnd(rng, 0.3));
  s.C_an = s.C_bn * s.C_ab;
  s.w_ia = rnd(rng, 0.3);
  s.w_ie_n = omega_ie_n(0.7);
  s.v_m = rnd(rng, 200);
  s.r_nom = rnd(rng, 8);
  s.r_true = s.r_nom + rnd(rng, 0.2);
  s.dv = rnd(rng, 1.0);
  s.phi = rnd(rng, err_deg * kDegToRad);
  s.zeta_s = rnd(rng, err_deg * kDegToRad);
  s.zeta_f = rnd(rng, 0.1 * kDegToRad);
  return s;
}

template <class L>
StateVec<L> true_state(const Scene& s) {
  StateVec<L> x = StateVec<L>::Zero();
  x.template segment<3>(L::kDv) = s.dv;
  x.template segment<3>(L::kPhi) = s.phi;
  x.template segment<3>(L::kLeverArm) = s.r_true - s.r_nom;
  if constexpr (kHasLeverFlex<L>) {
    x.template segment<3>(L::kLeverFlex) = s.r_flex;
    x.template segment<3>(L::kLeverFlexRate) = s.r_flex_rate;
  }
  if constexpr (kHasZeta<L>) {
    if constexpr (kHasFlex<L>) {
      x.template segment<3>(L::kZetaStat) = s.zeta_s;
      x.template segment<3>(L::kZetaFlex) = s.zeta_f;
    } else {
      x.template segment<3>(L::kZetaStat) = s.zeta_s + s.zeta_f;
    }
  }
  return x;
}

VelocityMatch velocity_match(const Scene& s) {
  VelocityMatch m;
  const Vec3 w_ea = s.w_ia - s.C_an.transpose() * s.w_ie_n;
  // eq. 5 with the flexing lever arm r = r_true + r_f
  const Vec3 v_s_true = s.v_m + s.C_an * (w_ea.cross(s.r_true + s.r_flex) + s.r_flex_rate);
  m.vel_simu_n_mps = v_s_true + s.dv;
  m.vel_mins_n_mps = s.v_m;
  m.C_an = s.C_an;
  m.omega_ia_a_radps = s.w_ia;
  m.omega_ie_n_radps = s.w_ie_n;
  m.lever_arm_a_m = s.r_nom;
  return m;
}

AttitudeMatch attitude_match(const Scene& s) {
  AttitudeMatch m;
  m.C_bn_simu = rotvec_to_dcm(-s.phi) * s.C_bn;                     // C̃_bn = exp(−[φ×]) C_bn
  m.C_ab_nominal = rotvec_to_dcm(-(s.zeta_s + s.zeta_f)) * s.C_ab;  // C̃_ab = exp(−[ζ×]) C_ab
  m.C_an = s.C_an;
  return m;
}

template <class L, class Fn>
MeasJac<L, 3> numerical_jacobian(const Fn& h, const StateVec<L>& x0) {
  MeasJac<L, 3> j;
  for (int k = 0; k < L::kN; ++k) {
    const double step = 1e-6;
    StateVec<L> xp = x0, xm = x0;
    xp(k) += step;
    xm(k) -= step;
    j.col(k) = (h(xp) - h(xm)) / (2 * step);
  }
  return j;
}

template <class L>
void check_velocity() {
  std::mt19937_64 rng(31);
  for (int i = 0; i < 50; ++i) {
    Scene s = random_scene(rng, 2.0);
    if constexpr (kHasLeverFlex<L>) {  // only a layout with r_f, ṙ_f states can explain them
      s.r_flex = rnd(rng, 0.01);
      s.r_flex_rate = rnd(rng, 0.03);
    }
    const VelocityMatch m = velocity_match(s);
    const StateVec<L> x = true_state<L>(s);
    EXPECT_LT((m.z() - m.h<L>(x)).norm(), 1e-10);
    const auto hn = numerical_jacobian<L>([&](const StateVec<L>& xx) { return m.h<L>(xx); }, x);
    EXPECT_LT((m.H<L>() - hn).norm(), 1e-8);
    // the paper's H_v: identity on δV, C_an[ω_ea×] on δr, zero elsewhere
    MeasJac<L, 3> paper = MeasJac<L, 3>::Zero();
    paper.template block<3, 3>(0, L::kDv).setIdentity();
    paper.template block<3, 3>(0, L::kLeverArm) = s.C_an * skew(s.w_ia - s.C_an.transpose() * s.w_ie_n);
    if constexpr (kHasLeverFlex<L>) {  // and the flexure: C_an[ω_ea×] on r_f, C_an on ṙ_f
      paper.template block<3, 3>(0, L::kLeverFlex) = paper.template block<3, 3>(0, L::kLeverArm);
      paper.template block<3, 3>(0, L::kLeverFlexRate) = s.C_an;
    }
    EXPECT_LT((m.H<L>() - paper).norm(), 1e-15);
  }
}

template <class L>
void check_attitude() {
  std::mt19937_64 rng(32);
  for (double err_deg : {0.01, 1.0, 3.0}) {
    for (int i = 0; i < 30; ++i) {
      const Scene s = random_scene(rng, err_deg);
      const AttitudeMatch m = attitude_match(s);
      const StateVec<L> x = true_state<L>(s);
      // z from the data (eq. 10, exact reading) equals h of the true error state
      EXPECT_LT((m.z() - m.h<L>(x)).norm(), 1e-12) << err_deg;
      // and the paper's small-angle reading (eq. 15) agrees to second order
      EXPECT_LT((m.z_small_angle() - m.z()).norm(), 2.0 * m.z().squaredNorm() + 1e-15);
      const auto hn = numerical_jacobian<L>([&](const StateVec<L>& xx) { return m.h<L>(xx); }, x);
      EXPECT_LT((m.H<L>(x) - hn).norm(), 1e-8) << err_deg;
    }
  }
  // at zero error H is the paper's [0 I 0 0 C̃_bn C̃_bn 0]
  const Scene s = random_scene(rng, 1.0);
  const AttitudeMatch m = attitude_match(s);
  MeasJac<L, 3> paper = MeasJac<L, 3>::Zero();
  paper.template block<3, 3>(0, L::kPhi).setIdentity();
  paper.template block<3, 3>(0, L::kZetaStat) = m.C_bn_simu;
  if constexpr (kHasFlex<L>) paper.template block<3, 3>(0, L::kZetaFlex) = m.C_bn_simu;
  EXPECT_LT((m.H<L>(StateVec<L>::Zero()) - paper).norm(), 1e-15);
  // with a 1° mounting estimate the exact H differs from it by about half a percent, as documented
  StateVec<L> x1 = StateVec<L>::Zero();
  x1.template segment<3>(L::kZetaStat) = Vec3(1.0, 0.0, 0.0) * kDegToRad;
  const double d = (m.H<L>(x1) - paper).template block<3, 3>(0, L::kPhi).norm();
  EXPECT_GT(d, 0.3 * 0.5 * kDegToRad);
  EXPECT_LT(d, 3.0 * 0.5 * kDegToRad);
}

/// The interval mean: N samples over 45 ms of a turning aircraft whose SIMU attitude error φ is
/// constant and whose flexure moves at ζ̇_f (linearly, as the layouts with a rate state model it).
/// z̄ from the data equals h̄ of the state at the interval's end for those layouts (for the others,
/// whose flexure has no rate, when ζ̇_f = 0), and H̄ is the numerical Jacobian of h̄.
template <class L>
void check_attitude_mean() {
  std::mt19937_64 rng(33);
  for (double err_deg : {0.01, 1.0, 3.0}) {
    for (int i = 0; i < 20; ++i) {
      const Scene s0 = random_scene(rng, err_deg);
      const Vec3 turn = rnd(rng, 0.5), zeta_rate = kHasFlexRate<L> ? rnd(rng, 0.05 * kDegToRad) : Vec3::Zero();
      const int n = 10;
      AttitudeMatchMean mean;
      for (int k = 0; k < n; ++k) {
        const double dt = 0.005 * (n - 1 - k);  // now − t_k
        Scene sk = s0;
        sk.C_bn = rotvec_to_dcm(-turn * dt) * s0.C_bn;  // the attitude dt before now
        sk.zeta_f = s0.zeta_f - dt * zeta_rate;
        // one nominal mounting C̃_ab; the true one exp([(ζ_s + ζ_f,k)×]) C̃_ab moves with the flexure
        const Mat3 C_ab_nom = rotvec_to_dcm(-(s0.zeta_s + s0.zeta_f)) * s0.C_ab;
        sk.C_ab = rotvec_to_dcm(s0.zeta_s + sk.zeta_f) * C_ab_nom;
        sk.C_an = sk.C_bn * sk.C_ab;
        AttitudeMatch m;
        m.C_bn_simu = rotvec_to_dcm(-s0.phi) * sk.C_bn;
        m.C_ab_nominal = C_ab_nom;
        m.C_an = sk.C_an;
        ASSERT_TRUE(mean.add(m, -dt));  // now = 0
      }
      StateVec<L> x = true_state<L>(s0);
      if constexpr (kHasFlexRate<L>) x.template segment<3>(L::kZetaFlexRate) = zeta_rate;
      EXPECT_LT((mean.z() - mean.h<L>(x)).norm(), 1e-9 * std::max(1.0, err_deg)) << err_deg;
      const auto hn = numerical_jacobian<L>([&](const StateVec<L>& xx) { return mean.h<L>(xx); }, x);
      EXPECT_LT((mean.H<L>(x) - hn).norm(), 1e-8) << err_deg;
    }
  }
  // one sample: the point match taken to the SIMU axes
  const Scene s = random_scene(rng, 1.0);
  const AttitudeMatch m = attitude_match(s);
  AttitudeMatchMean one;
  one.add(m, 0.0);
  const StateVec<L> x = true_state<L>(s);
  EXPECT_LT((one.z() - m.C_bn_simu.transpose() * m.z()).norm(), 1e-15);
  EXPECT_LT((one.H<L>(x) - m.C_bn_simu.transpose() * m.H<L>(x)).norm(), 1e-15);
}

}  // namespace

TEST(AttitudeMatchMean, ZEqualsHOfTrueErrorAndHIsItsJacobian) {
  check_attitude_mean<LayoutVAtt>();
  check_attitude_mean<LayoutVAtt18>();
  check_attitude_mean<LayoutVAtt24>();
  check_attitude_mean<LayoutVAtt30>();
}

TEST(VelocityMatch, ZEqualsHOfTrueErrorAndHIsItsJacobian) {
  check_velocity<LayoutV>();
  check_velocity<LayoutVAtt>();
  check_velocity<LayoutVAtt18>();
  check_velocity<LayoutVAtt24>();
  check_velocity<LayoutVAtt30>();
}

TEST(AttitudeMatch, ZEqualsHOfTrueErrorAndHIsItsJacobian) {
  check_attitude<LayoutVAtt>();
  check_attitude<LayoutVAtt18>();
  check_attitude<LayoutVAtt24>();
  check_attitude<LayoutVAtt30>();
}

TEST(AttitudeMatch, SignMatchesIMinusZCross) {
  // A pure attitude error φ about north: Z_obs = exp(−[φ×]) ≈ I − [φ×], z = φ.
  AttitudeMatch m;
  const Vec3 phi(1e-3, 0, 0);
  m.C_bn_simu = rotvec_to_dcm(-phi);
  EXPECT_LT((m.z() - phi).norm(), 1e-15);
  EXPECT_LT((m.z_obs() - (Mat3::Identity() - skew(phi))).norm(), 1e-6);
}

TEST(AttitudeMatch, AnOutputRotationComposesNextToPhiAndHIsItsJacobian) {
  // A resonance of the SIMU's outputs is a rotation of the computed attitude, which the true one
  // does not follow: C̃_bn = exp(−[φ×]) C_bn exp(−[ζ_f×]), the mounting C̃_ab = exp(−[ζ_s×]) C_ab.
  // With flex_is_output_rotation, z from that data equals h of the true state exactly; the sum
  // ζ_s + ζ_f misses it by about ½ |ζ_f × ζ_s|.
  std::mt19937_64 rng(34);
  for (double err_deg : {0.01, 1.0, 3.0}) {
    for (int i = 0; i < 30; ++i) {
      const Scene s = random_scene(rng, err_deg);
      AttitudeMatch m;
      m.C_bn_simu = rotvec_to_dcm(-s.phi) * s.C_bn * rotvec_to_dcm(-s.zeta_f);
      m.C_ab_nominal = rotvec_to_dcm(-s.zeta_s) * s.C_ab;
      m.C_an = s.C_an;
      m.flex_is_output_rotation = true;
      const StateVec<LayoutVAtt30> x = true_state<LayoutVAtt30>(s);
      EXPECT_LT((m.z() - m.h<LayoutVAtt30>(x)).norm(), 1e-12) << err_deg;
      const auto hn =
          numerical_jacobian<LayoutVAtt30>([&](const StateVec<LayoutVAtt30>& xx) { return m.h<LayoutVAtt30>(xx); }, x);
      EXPECT_LT((m.H<LayoutVAtt30>(x) - hn).norm(), 1e-8) << err_deg;
      AttitudeMatch sum = m;
      sum.flex_is_output_rotation = false;
      const double miss = (m.z() - sum.h<LayoutVAtt30>(x)).norm(), bch = 0.5 * s.zeta_f.cross(s.zeta_s).norm();
      if (err_deg >= 1.0) {
        EXPECT_GT(miss, 0.5 * bch) << err_deg;
        EXPECT_LT(miss, 2.0 * bch + 1e-3 * bch) << err_deg;
      }
      // the interval mean of such samples, likewise
      AttitudeMatchMean mean;
      mean.add(m, 0.0);
      EXPECT_LT((mean.z() - mean.h<LayoutVAtt30>(x)).norm(), 1e-12) << err_deg;
    }
  }
}
