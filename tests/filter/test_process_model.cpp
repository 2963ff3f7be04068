// The process model F against numerical perturbation of the NONLINEAR error dynamics, and its
// discretisation against the matrix exponential (Φ) and Van Loan's method (Q_d).
#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "tadds/core/earth.hpp"
#include "tadds/core/units.hpp"
#include "tadds/filter/process_model.hpp"
#include "tadds/filter/so3.hpp"

using namespace tadds::core;
using namespace tadds::filter;

namespace {

/// The matrix exponential, dynamic-size: one instantiation of Eigen's Padé code for every layout
/// (a fixed-size one per N and 2N took most of this file's compile time).
Eigen::MatrixXd expm(const Eigen::MatrixXd& a) {
  return a.exp();
}

/// A true navigation state and the true IMU output at one instant.
struct Truth {
  Mat3 C_bn;
  Vec3 vel_n;
  double lat, h;
  Vec3 f_b;   // true specific force
  Vec3 w_ib;  // true body rate
};

Vec3 omega_in(const Truth& t, const Vec3& v) {
  return omega_ie_n(t.lat) + omega_en_n(t.lat, t.h, v);
}

/// d/dt of the error state, computed from the exact nonlinear dynamics of the true and the
/// computed (erroneous) navigation states:
///   true:     V̇ = C f − (2ω_ie + ω_en(V)) × V + g,      Ċ = C[ω×] − [ω_in(V)×] C
///   computed: Ṽ = V + δV, C̃ = exp(−[φ×]) C, f̃ = f + ε_a, ω̃ = ω + ε_g, same equations.
///   φ from E = C̃ Cᵀ = exp(−[φ×]):  φ̇ = −J_r(φ)⁻¹ vee(Ė Eᵀ).
/// The flexure parameters of the 24- and 30-state layouts used below (β per axis).
ProcessNoise flexure_params() {
  ProcessNoise q;
  q.flex2_beta_per_s = Vec3(6.7, 3.0, 1.2);
  q.flex2_damping = Vec3(1.0, 0.1, 0.5);  // the flexure's critically damped ζ and two resonances
  q.lever_flex_beta_per_s = Vec3(2.5, 4.0, 0.8);
  return q;
}

/// ẋ = v, v̇ = −β² x − 2β v per axis (the critically damped second-order flexure).
template <class L>
void second_order_rate(StateVec<L>& r, const StateVec<L>& x, int xo, int vo, const Vec3& beta,
                       const Vec3& xi = Vec3::Ones()) {
  for (int i = 0; i < 3; ++i) {
    r(xo + i) = x(vo + i);
    r(vo + i) = -beta[i] * beta[i] * x(xo + i) - 2.0 * xi[i] * beta[i] * x(vo + i);
  }
}

template <class L>
StateVec<L> error_rate(const Truth& t, const StateVec<L>& x) {
  const Vec3 dv = x.template segment<3>(L::kDv), phi = x.template segment<3>(L::kPhi);
  const Vec3 ea = x.template segment<3>(L::kAccelBias), eg = x.template segment<3>(L::kGyroBias);
  const Vec3 g = gravity_n(t.lat, t.h);
  const Vec3 w_ie = omega_ie_n(t.lat);
  const Mat3 C = t.C_bn;
  const Mat3 Ct = tadds::filter::so3::exp(-phi) * C;
  const Vec3 V = t.vel_n, Vt = V + dv;
  const Vec3 vdot = C * t.f_b - (2 * w_ie + omega_en_n(t.lat, t.h, V)).cross(V) + g;
  const Vec3 vtdot = Ct * (t.f_b + ea) - (2 * w_ie + omega_en_n(t.lat, t.h, Vt)).cross(Vt) + g;
  const Mat3 cdot = C * skew(t.w_ib) - skew(omega_in(t, V)) * C;
  const Mat3 ctdot = Ct * skew(t.w_ib + eg) - skew(omega_in(t, Vt)) * Ct;
  const Mat3 E = Ct * C.transpose();
  const Mat3 Edot = ctdot * C.transpose() + Ct * cdot.transpose();
  StateVec<L> r = StateVec<L>::Zero();
  r.template segment<3>(L::kDv) = vtdot - vdot;
  r.template segment<3>(L::kPhi) = -tadds::filter::so3::right_jacobian_inv(phi) * vee(Edot * E.transpose());
  const ProcessNoise q = flexure_params();
  if constexpr (kHasFlexRate<L>)
    second_order_rate<L>(r, x, L::kZetaFlex, L::kZetaFlexRate, q.flex2_beta_per_s, q.flex2_damping);
  if constexpr (kHasLeverFlex<L>) second_order_rate<L>(r, x, L::kLeverFlex, L::kLeverFlexRate, q.lever_flex_beta_per_s);
  return r;
}

Truth random_truth(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Truth t;
  t.C_bn = euler_to_dcm(Vec3(0.8 * u(rng), 0.4 * u(rng), 3.0 * u(rng)));
  t.vel_n = Vec3(200 * u(rng), 200 * u(rng), 10 * u(rng));
  t.lat = 1.3 * u(rng);
  t.h = 5000 + 3000 * u(rng);
  t.f_b = Vec3(3 * u(rng), 3 * u(rng), -9.8 + 5 * u(rng));
  t.w_ib = Vec3(0.3 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
  return t;
}

ProcessInputs inputs_of(const Truth& t) {
  ProcessInputs in;
  in.C_bn = t.C_bn;
  in.f_b_mps2 = t.f_b;
  in.vel_n_mps = t.vel_n;
  in.lat_rad = t.lat;
  in.h_m = t.h;
  return in;
}

/// Central-difference Jacobian of error_rate at x0, with a step per block.
template <class L>
StateCov<L> numerical_F(const Truth& t, const StateVec<L>& x0) {
  StateCov<L> j;
  for (int k = 0; k < L::kN; ++k) {
    double h = 1e-6;
    if (k < 3) h = 1e-3;                                        // δV: the error rate is quadratic in δV
    if (k >= L::kAccelBias && k < L::kAccelBias + 3) h = 1e-4;  // m/s²
    if (k >= L::kGyroBias && k < L::kGyroBias + 3) h = 1e-6;    // rad/s
    StateVec<L> xp = x0, xm = x0;
    xp(k) += h;
    xm(k) -= h;
    j.col(k) = (error_rate<L>(t, xp) - error_rate<L>(t, xm)) / (2 * h);
  }
  return j;
}

template <class L>
void expect_F_matches_nonlinear_dynamics() {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 30; ++i) {
    const Truth t = random_truth(rng);
    const StateCov<L> fa = ProcessModel<L>::jacobian(inputs_of(t), true, flexure_params());
    const StateCov<L> fn = numerical_F<L>(t, StateVec<L>::Zero());
    // 1e-6 relative + 1e-10 absolute (round-off of the central difference is ~4e-11): tight
    // enough to check the ~1e-7-sized transport-rate terms to 0.1 %.
    const auto close = [&](const StateCov<L>& f, bool report) {
      int bad = 0;
      for (int r = 0; r < L::kN; ++r) {
        for (int c = 0; c < L::kN; ++c) {
          const bool ok = std::fabs(f(r, c) - fn(r, c)) <= 1e-6 * std::fabs(fn(r, c)) + 1e-10;
          if (!ok && report) ADD_FAILURE() << "F(" << r << "," << c << ") = " << f(r, c) << ", numerical " << fn(r, c);
          bad += !ok;
        }
      }
      return bad == 0;
    };
    EXPECT_TRUE(close(fa, true));
    // The paper's F (no transport-rate terms) is measurably different from the nonlinear model.
    EXPECT_FALSE(close(ProcessModel<L>::jacobian(inputs_of(t), false, flexure_params()), false));
  }
}

}  // namespace

TEST(ProcessModel, FMatchesNonlinearErrorDynamicsV) {
  expect_F_matches_nonlinear_dynamics<LayoutV>();
}
TEST(ProcessModel, FMatchesNonlinearErrorDynamicsVAtt) {
  expect_F_matches_nonlinear_dynamics<LayoutVAtt>();
}
TEST(ProcessModel, FMatchesNonlinearErrorDynamicsVAtt18) {
  expect_F_matches_nonlinear_dynamics<LayoutVAtt18>();
}
TEST(ProcessModel, FMatchesNonlinearErrorDynamicsVAtt24) {
  expect_F_matches_nonlinear_dynamics<LayoutVAtt24>();
}
TEST(ProcessModel, FMatchesNonlinearErrorDynamicsVAtt30) {
  expect_F_matches_nonlinear_dynamics<LayoutVAtt30>();
}

TEST(ProcessModel, WithoutTransportTermsFIsThePapersAndMissesTheDvCoupling) {
  std::mt19937_64 rng(22);
  const Truth t = random_truth(rng);
  const auto full = ProcessModel<LayoutVAtt>::jacobian(inputs_of(t), true);
  const auto paper = ProcessModel<LayoutVAtt>::jacobian(inputs_of(t), false);
  EXPECT_EQ((paper.block<3, 3>(LayoutVAtt::kPhi, LayoutVAtt::kDv)), Mat3::Zero());
  EXPECT_GT((full - paper).norm(), 1e-8);  // the terms exist (V ~ 200 m/s over R ~ 6.4e6 m)
  // and everything else is identical
  StateCov<LayoutVAtt> d = full - paper;
  d.block<6, 3>(0, LayoutVAtt::kDv).setZero();
  EXPECT_EQ(d.norm(), 0.0);
}

TEST(ProcessModel, FAtAnErroneousPointIsFirstOrderAccurate) {
  // The filter evaluates F at the computed (erroneous) state; the nonlinear Jacobian at a point
  // with 1° attitude error and 1 m/s velocity error differs from it only to first order in the error.
  std::mt19937_64 rng(23);
  for (int i = 0; i < 10; ++i) {
    const Truth t = random_truth(rng);
    StateVec<LayoutV> x0 = StateVec<LayoutV>::Zero();
    x0.segment<3>(LayoutV::kDv) = Vec3(1.0, -0.5, 0.2);
    x0.segment<3>(LayoutV::kPhi) = Vec3(0.5, -1.0, 1.0) * tadds::units::kDegToRad;
    Truth computed = t;
    computed.C_bn = so3::exp(-x0.segment<3>(LayoutV::kPhi)) * t.C_bn;
    computed.vel_n = t.vel_n + x0.segment<3>(LayoutV::kDv);
    const auto fa = ProcessModel<LayoutV>::jacobian(inputs_of(computed));
    const auto fn = numerical_F<LayoutV>(t, x0);
    const double rel = (fa - fn).norm() / fn.norm();
    EXPECT_LT(rel, 0.03);  // ~|φ| = 1.7e-2 rad
    EXPECT_GT(rel, 1e-5);  // and it is not exact: the test can see the difference
  }
}

template <class L>
void expect_discretisation_matches_expm_and_van_loan(ProcessNoise q, const std::vector<Vec3>& taus) {
  std::mt19937_64 rng(24);
  for (const Vec3& tau : taus)
    for (double dt : {0.005, 0.01, 0.1}) {
      q.flex_tau_s = tau;
      const Truth t = random_truth(rng);
      const auto top = ProcessModel<L>::jacobian_top(inputs_of(t));
      const auto F = ProcessModel<L>::jacobian(inputs_of(t), true, q);
      const auto qc = ProcessModel<L>::noise_cov(t.C_bn, q);
      const auto d = ProcessModel<L>::discretise(top, qc, dt, q);
      const StateCov<L> phi_exact = expm(F * dt);
      // Φ's truncation error is in the top rows only (the flexure blocks are exact)
      const double fdt = (top * dt).norm();
      EXPECT_LT((d.phi() - phi_exact).norm(), fdt * fdt * fdt + 1e-13) << dt;
      // Van Loan: exp([[-F, Qc], [0, Fᵀ]] dt) = [[., Φ⁻¹ Q_d], [0, Φᵀ]]
      constexpr int N = L::kN;
      Eigen::Matrix<double, 2 * N, 2 * N> a = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
      a.template topLeftCorner<N, N>() = -F;
      a.template topRightCorner<N, N>() = qc;
      a.template bottomRightCorner<N, N>() = F.transpose();
      const Eigen::MatrixXd b = expm(a * dt);
      const StateCov<L> phi_vl = b.template bottomRightCorner<N, N>().transpose();
      const StateCov<L> qd_vl = phi_vl * b.template topRightCorner<N, N>();
      EXPECT_LT((d.qd - qd_vl).norm(), 1e-3 * qd_vl.norm()) << dt;
      EXPECT_LT((d.qd - d.qd.transpose()).norm(), 1e-14 * d.qd.norm());
      // the flexure blocks of Q_d are exact, not series-truncated
      if constexpr (kHasFlexRate<L>) {
        const auto blk = [&](const StateCov<L>& m) { return m.template block<6, 6>(L::kZetaFlex, L::kZetaFlex); };
        EXPECT_LT((blk(d.qd) - blk(qd_vl)).norm(), 1e-9 * blk(qd_vl).norm()) << dt;
      }
      if constexpr (kHasLeverFlex<L>) {
        const auto blk = [&](const StateCov<L>& m) { return m.template block<6, 6>(L::kLeverFlex, L::kLeverFlex); };
        EXPECT_LT((blk(d.qd) - blk(qd_vl)).norm(), 1e-9 * blk(qd_vl).norm()) << dt;
      }
    }
}

TEST(ProcessModel, SecondOrderFlexureDiscretisationMatchesExpmAndVanLoan) {
  ProcessNoise q = flexure_params();
  q.accel_mps2_rthz = Vec3::Constant(50 * tadds::units::kMicroGPerRtHz_mps2rtHz);
  q.gyro_radps_rthz = Vec3::Constant(1.8 * tadds::units::kDegPerHourRtHz_radpsrtHz);
  q.flex2_noise_radps2_rthz = Vec3(2e-3, 1e-3, 5e-4);
  q.lever_flex_noise_mps2_rthz = Vec3(0.05, 0.02, 0.1);
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt24>(q, {Vec3::Zero()});
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt30>(q, {Vec3::Zero()});
  // the block as a vibration mode: 8 Hz and 3.2 Hz resonances and an overdamped axis
  q.flex2_beta_per_s = Vec3(50.3, 20.0, 3.0);
  q.flex2_damping = Vec3(0.1, 0.05, 2.0);
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt24>(q, {Vec3::Zero()});
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt30>(q, {Vec3::Zero()});
  // and two of them in the band-pass form (the noise on ζ, F's −2ξβ on ζ's diagonal)
  q.flex2_bandpass = {true, false, true};
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt24>(q, {Vec3::Zero()});
  expect_discretisation_matches_expm_and_van_loan<LayoutVAtt30>(q, {Vec3::Zero()});
}

TEST(ProcessModel, BandPassModeIsTheRateOfTheResonance) {
  // ζ = ẋ of ẍ = −ω² x − 2ξω ẋ + η: its stationary variance is q/(4ξω) and the second state's
  // (u = −ω² x) ω² q/(4ξω), uncorrelated; one step of either form moves x's rate alike.
  for (double w : {2 * M_PI * 8.0, 2 * M_PI * 20.0})
    for (double xi : {0.005, 0.045, 0.2})
      for (double dt : {1e-4, 0.005, 0.05}) {
        const double sigma = 6e-4, q = 4 * xi * w * sigma * sigma;
        const Flex2Step bp = Flex2Step::of_bandpass(w, xi, q, dt);
        Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
        p(0, 0) = sigma * sigma;
        p(1, 1) = w * w * sigma * sigma;
        const Eigen::Matrix2d p1 = bp.phi * p * bp.phi.transpose() + bp.qd;
        EXPECT_LT(std::fabs(p1(0, 0) / p(0, 0) - 1), 1e-9) << w << " " << xi << " " << dt;
        EXPECT_LT(std::fabs(p1(1, 1) / p(1, 1) - 1), 1e-9) << w << " " << xi << " " << dt;
        EXPECT_LT(std::fabs(p1(0, 1)) / std::sqrt(p(0, 0) * p(1, 1)), 1e-9) << w << " " << xi << " " << dt;
        // from (x, ẋ) = (1e-5, 2e-4): ζ after a step is the companion form's ẋ after it
        const Flex2Step cf = Flex2Step::of_damped(w, xi, q, dt);
        const Eigen::Vector2d s0(1e-5, 2e-4), z0(s0(1), -w * w * s0(0));
        const Eigen::Vector2d s1 = cf.phi * s0, z1 = bp.phi * z0;
        EXPECT_NEAR(z1(0), s1(1), 1e-12 * (std::fabs(s1(1)) + w * 1e-5)) << w << " " << xi << " " << dt;
        EXPECT_NEAR(z1(1), -w * w * s1(0), 1e-12 * w * w * 1e-5) << w << " " << xi << " " << dt;
      }
}

TEST(ProcessModel, ResonantStepKeepsTheStationaryCovariance) {
  // ζ̈ = −ω² ζ − 2ξω ζ̇ + η: P∞ = diag(q/(4ξω³), q/(4ξω)).
  for (double w : {2 * M_PI * 8.0, 2 * M_PI * 20.0})
    for (double xi : {0.05, 0.1, 0.7, 1.0, 1.5})
      for (double dt : {1e-4, 0.005, 0.02}) {
        const double q = 1e-6;
        const Flex2Step st = Flex2Step::of_damped(w, xi, q, dt);
        Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
        p(0, 0) = q / (4 * xi * w * w * w);
        p(1, 1) = q / (4 * xi * w);
        const Eigen::Matrix2d p1 = st.phi * p * st.phi.transpose() + st.qd;
        EXPECT_LT(std::fabs(p1(0, 0) / p(0, 0) - 1), 1e-9) << w << " " << xi << " " << dt;
        EXPECT_LT(std::fabs(p1(1, 1) / p(1, 1) - 1), 1e-9) << w << " " << xi << " " << dt;
        EXPECT_LT(std::fabs(p1(0, 1)) / std::sqrt(p(0, 0) * p(1, 1)), 1e-9) << w << " " << xi << " " << dt;
      }
}

TEST(ProcessModel, SecondOrderStepKeepsTheStationaryCovariance) {
  // P∞ = diag(σ², β²σ²) with q = 4β³σ² is invariant under Φ P Φᵀ + Q_d, across the series /
  // closed-form switch of Flex2Step (2β·dt = 1) and for tiny steps.
  for (double beta : {0.5, 3.36, 20.0})
    for (double dt : {1e-6, 0.005, 0.5 / beta, 0.5 / beta * (1 + 1e-9), 0.5 / beta * (1 - 1e-9), 2.0}) {
      const double sigma = 1e-3, q = 4 * beta * beta * beta * sigma * sigma;
      const Flex2Step st = Flex2Step::of(beta, q, dt);
      Eigen::Matrix2d p;
      p << sigma * sigma, 0, 0, beta * beta * sigma * sigma;
      const Eigen::Matrix2d p1 = st.phi * p * st.phi.transpose() + st.qd;
      EXPECT_LT(std::fabs(p1(0, 0) / p(0, 0) - 1), 1e-12) << beta << " " << dt;
      EXPECT_LT(std::fabs(p1(1, 1) / p(1, 1) - 1), 1e-12) << beta << " " << dt;
      EXPECT_LT(std::fabs(p1(0, 1)) / (sigma * sigma * beta), 1e-12) << beta << " " << dt;
    }
}

TEST(ProcessModel, DiscretisationMatchesMatrixExponentialAndVanLoan) {
  std::mt19937_64 rng(24);
  using L = LayoutVAtt;
  ProcessNoise q;
  q.accel_mps2_rthz = Vec3::Constant(50 * tadds::units::kMicroGPerRtHz_mps2rtHz);
  q.gyro_radps_rthz = Vec3::Constant(1.8 * tadds::units::kDegPerHourRtHz_radpsrtHz);
  q.accel_bias_rw_mps2_rts = Vec3::Constant(1e-5);
  q.gyro_bias_rw_radps_rts = Vec3::Constant(1e-7);
  q.flex_rw_rad_rts = Vec3::Constant(1e-3);
  for (const Vec3& tau : {Vec3::Zero().eval(), Vec3(0.5, 1.0, 2.0)})
    for (double dt : {0.005, 0.01, 0.1}) {
      const Truth t = random_truth(rng);
      const auto top = ProcessModel<L>::jacobian_top(inputs_of(t));
      q.flex_tau_s = tau;
      const auto F = ProcessModel<L>::jacobian(inputs_of(t), true, q);
      const auto qc = ProcessModel<L>::noise_cov(t.C_bn, q);
      const auto d = ProcessModel<L>::discretise(top, qc, dt, q);
      const StateCov<L> phi_exact = expm(F * dt);
      const double fdt = (F * dt).norm();
      EXPECT_LT((d.phi() - phi_exact).norm(), fdt * fdt * fdt) << dt;
      // Van Loan: exp([[-F, Qc], [0, Fᵀ]] dt) = [[., Φ⁻¹ Q_d], [0, Φᵀ]]
      constexpr int N = L::kN;
      Eigen::Matrix<double, 2 * N, 2 * N> a = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
      a.topLeftCorner<N, N>() = -F;
      a.topRightCorner<N, N>() = qc;
      a.bottomRightCorner<N, N>() = F.transpose();
      const Eigen::MatrixXd b = expm(a * dt);
      const StateCov<L> phi_vl = b.bottomRightCorner<N, N>().transpose();
      const StateCov<L> qd_vl = phi_vl * b.topRightCorner<N, N>();
      EXPECT_LT((d.qd - qd_vl).norm(), 1e-3 * qd_vl.norm()) << dt;
      EXPECT_LT((d.qd - d.qd.transpose()).norm(), 1e-14 * d.qd.norm());
    }
}
