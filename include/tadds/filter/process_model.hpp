#pragma once
// Process model of the transfer-alignment error state (docs/ALGORITHM.md "Process model",
// paper eqs. 1-4, 9, 17, 18), its continuous noise and its discretisation.
//
//   δV̇ = [f^n×] φ + C_bn ε_a − [(2ω_ie + ω_en)×] δV + [V×] (∂ω_en/∂V) δV + C_bn w_a      (1)
//   φ̇  = −[ω_in×] φ − C_bn ε_g + (∂ω_en/∂V) δV − C_bn w_g                                 (2)
//   ε̇_a = w_ba,  ε̇_g = w_bg  (random constants in the paper: w_b* = 0 by default)        (3, 4)
//   ζ̇_stat = 0,  ζ̇_flex = η_ζ (or −ζ_flex/τ + η_ζ, see ProcessNoise::flex_tau_s),  δṙ = 0  (17, 18, 9)
//   24, 30 states: ζ̈_flex = −β² ζ_flex − 2ξβ ζ̇_flex + η  (ProcessNoise::flex2_*: ξ = 1, critically
//     damped, for the wing's flexure; ξ < 1 for a vibration mode carried as states, β = 2πf)
//   30 states: r̈_f = −β_r² r_f − 2β_r ṙ_f + η_r  (linear flexure, ProcessNoise::lever_flex_*)
//
// with f^n = C_bn f^b. This is the exact first-order Jacobian of the nonlinear error dynamics
// with respect to the states (tests/filter/test_process_model.cpp checks it against numerical
// perturbation). Its two transport-rate terms in δV (the δV-dependence of ω_en in the Coriolis
// term and δω_in in φ̇) are left out by the paper; they are kept here (`transport_rate_terms`,
// default on). Errors that depend on the SIMU position error (δω_ie, δg) are neglected: position
// is not a state (the pipeline resets the SIMU position from the MINS).
//
// The paper's printed F puts C̃_bn [f̃^b×] in the δV/φ block: φ is an n-frame angle, so the
// coefficient must be [f^n×] = C_bn [f^b×] C_nb. Its φ row also has a spurious C̃_bn in the ε_a
// column. Both are corrected here (the equations (1)-(4) are the reference).
//
// Discretisation over a step Δt (configurable; the IMU interval by default):
//   Φ   = I + FΔt + (FΔt)²/2
//   Q_d = Q_cΔt + (F Q_c + Q_c Fᵀ)Δt²/2 + F Q_c Fᵀ Δt³/3       (Van Loan series, Q_c = G Q Gᵀ)
// Only rows 0..5 (δV, φ) of F couple states (plus the flexure's own block: the diagonal ζ_flex
// decay of a first-order Gauss-Markov flexure, or the 2×2 per-axis (ζ_flex, ζ̇_flex) dynamics of
// the second-order one, discretised exactly), so Φ differs from I only there; the filter
// propagates P with that structure (ekf.hpp).

#include <array>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "tadds/core/earth.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/filter/layout.hpp"

namespace tadds::filter {

/// Linearisation point: the SIMU's computed navigation state over the step.
struct ProcessInputs {
  core::Mat3 C_bn = core::Mat3::Identity();  ///< computed SIMU attitude b -> n
  core::Vec3 f_b_mps2 = core::Vec3::Zero();  ///< bias-corrected specific force (mean over the step), b
  core::Vec3 vel_n_mps = core::Vec3::Zero();
  double lat_rad = 0.0;
  double h_m = 0.0;
};

/// Continuous-time white-noise densities, per axis (1σ of a unit-bandwidth white noise).
struct ProcessNoise {
  core::Vec3 accel_mps2_rthz = core::Vec3::Zero();         ///< accelerometer white noise (VRW) [m/s²/√Hz]
  core::Vec3 gyro_radps_rthz = core::Vec3::Zero();         ///< gyro white noise (ARW) [rad/s/√Hz]
  core::Vec3 accel_bias_rw_mps2_rts = core::Vec3::Zero();  ///< bias random walk [m/s²/√s] (paper: 0)
  core::Vec3 gyro_bias_rw_radps_rts = core::Vec3::Zero();  ///< bias random walk [rad/s/√s] (paper: 0)
  core::Vec3 flex_rw_rad_rts = core::Vec3::Zero();         ///< ζ_flex driving noise √Q_F [rad/√s] (eq. 18)
  /// ζ_flex correlation time [s]: 0 = random walk (paper eq. 18); > 0 = first-order Gauss-Markov
  /// ζ̇_flex = −ζ_flex/τ + η_ζ (bounded: its variance settles at Q_F τ / 2).
  core::Vec3 flex_tau_s = core::Vec3::Zero();
  /// Layouts with a ζ̇_flex block (24 states): ζ_flex is a critically damped second-order
  /// Gauss-Markov process, ζ̈ = −β² ζ − 2β ζ̇ + η with η of density q [rad/s²/√Hz]²; its
  /// stationary variances are q/(4β³) (ζ) and q/(4β) (ζ̇), so q = 4β³σ² for a flexure of 1σ σ.
  core::Vec3 flex2_beta_per_s = core::Vec3::Zero();         ///< β [1/s] (> 0 per axis)
  core::Vec3 flex2_noise_radps2_rthz = core::Vec3::Zero();  ///< √q [rad/s²/√Hz]
  /// Damping ratio ξ of that block: ζ̈ = −β² ζ − 2ξβ ζ̇ + η (1: critically damped; < 1: a
  /// resonance at β rad/s, stationary variance q/(4ξβ³)).
  core::Vec3 flex2_damping = core::Vec3::Ones();
  /// Per axis, that block as a band-pass resonance instead: ζ is the rate of the resonance above,
  /// ζ = ẋ, ẍ = −β² x − 2ξβ ẋ + η, so ζ has no power at zero frequency (a disturbance of the
  /// outputs that is not motion: power at zero frequency would be a bias or a random walk, which
  /// their own states carry). With the second state u = −β² x (observer form, noise on ζ):
  ///   ζ̇ = −2ξβ ζ + u + η,  u̇ = −β² ζ,
  /// stationary variances q/(4ξβ) (ζ) and β² q/(4ξβ) (u), uncorrelated: q = 4ξβσ², η of density q
  /// [rad/s/√Hz]² (flex2_noise_radps2_rthz then holds √q in those units).
  std::array<bool, 3> flex2_bandpass{};
  /// Layouts with r_f, ṙ_f blocks (30 states): the lever arm's linear flexure, the same
  /// critically damped second-order process (per MINS axis, a frame).
  core::Vec3 lever_flex_beta_per_s = core::Vec3::Zero();       ///< β_r [1/s] (> 0 per axis)
  core::Vec3 lever_flex_noise_mps2_rthz = core::Vec3::Zero();  ///< √q_r [m/s²/√Hz]
};

/// Exact discretisation of one axis of the critically damped second-order flexure over dt: x = (ζ, ζ̇),
///   Φ = e^{−βdt} [[1 + βdt, dt], [−β²dt, 1 − βdt]],
///   Q_d = q ∫₀^dt e^{−2βs} (s, 1 − βs)ᵀ(s, 1 − βs) ds.
struct Flex2Step {
  Eigen::Matrix2d phi;
  Eigen::Matrix2d qd;
  static Flex2Step of(double beta, double q, double dt);
  /// Any damping ratio ξ > 0, ζ̈ = −ω² ζ − 2ξω ζ̇ + η (ξ = 1: of(ω, q, dt)). Van Loan: Φ and Φ⁻¹Q_d
  /// from the exponential of [[−A, G q Gᵀ], [0, Aᵀ]] dt (exact; its rounding grows with ‖A dt‖, ~1e-9
  /// relative at ω dt = 6, far beyond a filter step).
  static Flex2Step of_damped(double omega, double xi, double q, double dt);
  /// The band-pass form of ProcessNoise::flex2_bandpass, (ζ, u) with the noise on ζ: the same
  /// process as of_damped's in z = T s, T = [[0, 1], [−ω², 0]] (ζ = ẋ, u = −ω² x), so
  /// Φ_z = T Φ T⁻¹, Q_z = T Q_d Tᵀ.
  static Flex2Step of_bandpass(double omega, double xi, double q, double dt);
};

inline Flex2Step Flex2Step::of_bandpass(double omega, double xi, double q, double dt) {
  const Flex2Step s = of_damped(omega, xi, q, dt);
  Eigen::Matrix2d t, t_inv;
  t << 0.0, 1.0, -omega * omega, 0.0;
  t_inv << 0.0, -1.0 / (omega * omega), 1.0, 0.0;
  Flex2Step st;
  st.phi = t * s.phi * t_inv;
  st.qd = t * s.qd * t.transpose();
  st.qd = 0.5 * (st.qd + st.qd.transpose()).eval();
  return st;
}

inline Flex2Step Flex2Step::of_damped(double omega, double xi, double q, double dt) {
  if (xi == 1.0) return of(omega, q, dt);
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -omega * omega, -2.0 * xi * omega;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<2, 2>() = -a * dt;
  m(1, 3) = q * dt;
  m.bottomRightCorner<2, 2>() = a.transpose() * dt;
  const Eigen::Matrix4d e = m.exp();
  Flex2Step st;
  st.phi = e.bottomRightCorner<2, 2>().transpose();
  st.qd = st.phi * e.topRightCorner<2, 2>();
  st.qd = 0.5 * (st.qd + st.qd.transpose()).eval();
  return st;
}

inline Flex2Step Flex2Step::of(double beta, double q, double dt) {
  // I_n = ∫₀^dt sⁿ e^{−a s} ds, a = 2β; the series dt^{n+1} Σ_k (−a dt)^k / (k! (n+k+1)) has no
  // cancellation for small a·dt (the closed forms lose ~1e-16/(a dt)³), converges for all a·dt.
  const double a = 2.0 * beta, x = a * dt;
  double i[3];
  for (int n = 0; n < 3; ++n) {
    if (x > 1.0) {
      const double e = std::exp(-x);
      i[0] = (1.0 - e) / a;
      i[1] = (1.0 - e * (1.0 + x)) / (a * a);
      i[2] = (2.0 - e * (2.0 + 2.0 * x + x * x)) / (a * a * a);
      break;
    }
    double term = 1.0, sum = 0.0;
    for (int k = 0; k < 40; ++k) {
      sum += term / (n + k + 1);
      term *= -x / (k + 1);
      if (std::fabs(term) < 1e-18) break;
    }
    i[n] = sum * std::pow(dt, n + 1);
  }
  Flex2Step st;
  const double e = std::exp(-beta * dt);
  st.phi << e * (1.0 + beta * dt), e * dt, -e * beta * beta * dt, e * (1.0 - beta * dt);
  st.qd(0, 0) = q * i[2];
  st.qd(0, 1) = st.qd(1, 0) = q * (i[1] - beta * i[2]);
  st.qd(1, 1) = q * (i[0] - 2.0 * beta * i[1] + beta * beta * i[2]);
  return st;
}

/// Rows 0..5 of Φ, the flexure block of Φ (Φ is the identity elsewhere) and the full Q_d of one
/// propagation step.
template <class L>
struct DiscreteModel {
  using FlexPhi = Eigen::Matrix<double, kFlexDim<L>, kFlexDim<L>>;
  using Phi6 = Eigen::Matrix<double, 6, 6>;
  Eigen::Matrix<double, kDyn, L::kN> phi_top;
  /// Φ of the flexure block at L::kZetaFlex: diag e^{−Δt/τ} (1 for a random walk) for ζ_flex, or
  /// the per-axis Flex2Step::phi of (ζ_flex, ζ̇_flex). Unused without a ζ_flex block.
  FlexPhi flex_phi = FlexPhi::Identity();
  /// Φ of the (r_f, ṙ_f) block at L::kLeverFlex (per-axis Flex2Step::phi). Unused without it.
  Phi6 lever_flex_phi = Phi6::Identity();
  StateCov<L> qd;
  /// The full Φ (for tests and reference computations).
  StateCov<L> phi() const {
    StateCov<L> p = StateCov<L>::Identity();
    p.template topRows<kDyn>() = phi_top;
    if constexpr (kHasFlex<L>) {
      p.template block<kFlexDim<L>, kFlexDim<L>>(L::kZetaFlex, L::kZetaFlex) = flex_phi;
    }
    if constexpr (kHasLeverFlex<L>) p.template block<6, 6>(L::kLeverFlex, L::kLeverFlex) = lever_flex_phi;
    return p;
  }
};

namespace detail {
/// F of a second-order block: ẋ = v, v̇ = −β² x − 2ξβ v, per axis (ξ = 1: critically damped); on
/// a band-pass axis ẋ = −2ξβ x + v, v̇ = −β² x (ProcessNoise::flex2_bandpass).
template <class Cov>
void second_order_F(Cov& f, int x_off, int v_off, const core::Vec3& beta, const core::Vec3& xi = core::Vec3::Ones(),
                    const std::array<bool, 3>& bandpass = {}) {
  for (int i = 0; i < 3; ++i) {
    const int x = x_off + i, v = v_off + i;
    f(x, v) = 1.0;
    f(v, x) = -beta[i] * beta[i];
    (bandpass[static_cast<std::size_t>(i)] ? f(x, x) : f(v, v)) = -2.0 * xi[i] * beta[i];
  }
}
/// Exact Φ (into the 6×6 block `phi6`, x then v) and Q_d (into `qd`) of that block over dt; the
/// driving noise density per axis is qc(v, v) (qc(x, x) on a band-pass axis).
template <class Cov>
void second_order_discrete(Eigen::Matrix<double, 6, 6>& phi6, Cov& qd, const Cov& qc, int x_off, int v_off,
                           const core::Vec3& beta, double dt, const core::Vec3& xi = core::Vec3::Ones(),
                           const std::array<bool, 3>& bandpass = {}) {
  for (int i = 0; i < 3; ++i) {
    const int x = x_off + i, v = v_off + i;
    const Flex2Step st = bandpass[static_cast<std::size_t>(i)] ? Flex2Step::of_bandpass(beta[i], xi[i], qc(x, x), dt)
                                                               : Flex2Step::of_damped(beta[i], xi[i], qc(v, v), dt);
    phi6(i, i) = st.phi(0, 0);
    phi6(i, 3 + i) = st.phi(0, 1);
    phi6(3 + i, i) = st.phi(1, 0);
    phi6(3 + i, 3 + i) = st.phi(1, 1);
    qd(x, x) = st.qd(0, 0);
    qd(x, v) = qd(v, x) = st.qd(0, 1);
    qd(v, v) = st.qd(1, 1);
  }
}
}  // namespace detail

template <class L>
class ProcessModel {
 public:
  using Top = Eigen::Matrix<double, kDyn, L::kN>;

  /// Rows 0..5 of F (the rest of F is zero).
  static Top jacobian_top(const ProcessInputs& in, bool transport_rate_terms = true) {
    using core::Mat3;
    using core::Vec3;
    const Vec3 w_ie = core::omega_ie_n(in.lat_rad);
    const Vec3 w_en = core::omega_en_n(in.lat_rad, in.h_m, in.vel_n_mps);
    const Vec3 f_n = in.C_bn * in.f_b_mps2;
    Top f = Top::Zero();
    Mat3 dvdv = -core::skew(2.0 * w_ie + w_en);
    if (transport_rate_terms) {
      const Mat3 j = J_wen_v(in);
      dvdv += core::skew(in.vel_n_mps) * j;
      f.template block<3, 3>(L::kPhi, L::kDv) = j;
    }
    f.template block<3, 3>(L::kDv, L::kDv) = dvdv;
    f.template block<3, 3>(L::kDv, L::kPhi) = core::skew(f_n);
    f.template block<3, 3>(L::kDv, L::kAccelBias) = in.C_bn;
    f.template block<3, 3>(L::kPhi, L::kPhi) = -core::skew(w_ie + w_en);
    f.template block<3, 3>(L::kPhi, L::kGyroBias) = -in.C_bn;
    return f;
  }

  /// The full F (for tests and documentation), including the flexure block (ζ_flex decay −1/τ,
  /// or the second-order (ζ_flex, ζ̇_flex) dynamics) from q.
  static StateCov<L> jacobian(const ProcessInputs& in, bool transport_rate_terms = true, const ProcessNoise& q = {}) {
    StateCov<L> f = StateCov<L>::Zero();
    f.template topRows<kDyn>() = jacobian_top(in, transport_rate_terms);
    if constexpr (kHasFlexRate<L>) {
      detail::second_order_F(f, L::kZetaFlex, L::kZetaFlexRate, q.flex2_beta_per_s, q.flex2_damping, q.flex2_bandpass);
    } else if constexpr (kHasFlex<L>) {
      for (int i = 0; i < 3; ++i) {
        if (q.flex_tau_s[i] > 0.0) f(L::kZetaFlex + i, L::kZetaFlex + i) = -1.0 / q.flex_tau_s[i];
      }
    }
    if constexpr (kHasLeverFlex<L>)
      detail::second_order_F(f, L::kLeverFlex, L::kLeverFlexRate, q.lever_flex_beta_per_s);
    return f;
  }

  /// Q_c = G Q Gᵀ (continuous): G maps w_a, w_g through C_bn (eq. 19 G), the rest directly.
  /// = noise_cov_constant(q) plus noise_cov_top(C_bn, q) in rows/columns 0..5.
  static StateCov<L> noise_cov(const core::Mat3& C_bn, const ProcessNoise& q) {
    StateCov<L> qc = noise_cov_constant(q);
    qc.template topLeftCorner<kDyn, kDyn>() += noise_cov_top(C_bn, q);
    return qc;
  }

  /// The part of Q_c that depends on the attitude: the δV and φ blocks (rows/columns 0..5). The
  /// pipeline averages it over a propagation step; the rest of Q_c is constant.
  static Eigen::Matrix<double, kDyn, kDyn> noise_cov_top(const core::Mat3& C_bn, const ProcessNoise& q) {
    Eigen::Matrix<double, kDyn, kDyn> t = Eigen::Matrix<double, kDyn, kDyn>::Zero();
    t.template block<3, 3>(L::kDv, L::kDv) = C_bn * q.accel_mps2_rthz.cwiseAbs2().asDiagonal() * C_bn.transpose();
    t.template block<3, 3>(L::kPhi, L::kPhi) = C_bn * q.gyro_radps_rthz.cwiseAbs2().asDiagonal() * C_bn.transpose();
    return t;
  }

  /// The constant part of Q_c: bias random walks and the flexure driving noises.
  static StateCov<L> noise_cov_constant(const ProcessNoise& q) {
    StateCov<L> qc = StateCov<L>::Zero();
    qc.template block<3, 3>(L::kAccelBias, L::kAccelBias) = q.accel_bias_rw_mps2_rts.cwiseAbs2().asDiagonal();
    qc.template block<3, 3>(L::kGyroBias, L::kGyroBias) = q.gyro_bias_rw_radps_rts.cwiseAbs2().asDiagonal();
    if constexpr (kHasFlexRate<L>) {
      for (int i = 0; i < 3; ++i) {  // the driving noise on ζ̇ (on ζ on a band-pass axis)
        const int k = (q.flex2_bandpass[static_cast<std::size_t>(i)] ? L::kZetaFlex : L::kZetaFlexRate) + i;
        qc(k, k) = q.flex2_noise_radps2_rthz[i] * q.flex2_noise_radps2_rthz[i];
      }
    } else if constexpr (kHasFlex<L>) {
      qc.template block<3, 3>(L::kZetaFlex, L::kZetaFlex) = q.flex_rw_rad_rts.cwiseAbs2().asDiagonal();
    }
    if constexpr (kHasLeverFlex<L>) {
      qc.template block<3, 3>(L::kLeverFlexRate, L::kLeverFlexRate) =
          q.lever_flex_noise_mps2_rthz.cwiseAbs2().asDiagonal();
    }
    return qc;
  }

  /// Φ and Q_d over dt from F (top rows), the flexure parameters of q and Q_c. The flexure block
  /// is discretised exactly (first order: decay e^{−Δt/τ}, Q_d = Q_F τ/2 (1 − e^{−2Δt/τ}); second
  /// order: Flex2Step); it does not couple to rows 0..5 (F has no ζ columns there).
  static DiscreteModel<L> discretise(const Top& f_top, const StateCov<L>& qc, double dt, const ProcessNoise& q = {}) {
    DiscreteModel<L> d;
    d.phi_top = f_top * dt;
    d.phi_top.template leftCols<kDyn>().diagonal().array() += 1.0;
    d.phi_top.noalias() += (0.5 * dt * dt) * (f_top.template leftCols<kDyn>() * f_top);
    const Top fq = f_top * qc;  // rows 0..5 of F Q_c
    d.qd = qc * dt;
    d.qd.template topRows<kDyn>() += (0.5 * dt * dt) * fq;
    d.qd.template leftCols<kDyn>() += (0.5 * dt * dt) * fq.transpose();
    d.qd.template topLeftCorner<kDyn, kDyn>() += (dt * dt * dt / 3.0) * (fq * f_top.transpose());
    if constexpr (kHasFlexRate<L>) {
      detail::second_order_discrete(d.flex_phi, d.qd, qc, L::kZetaFlex, L::kZetaFlexRate, q.flex2_beta_per_s, dt,
                                    q.flex2_damping, q.flex2_bandpass);
    } else if constexpr (kHasFlex<L>) {
      for (int i = 0; i < 3; ++i) {
        const double tau = q.flex_tau_s[i];
        if (!(tau > 0.0)) continue;
        const int k = L::kZetaFlex + i;
        d.flex_phi(i, i) = std::exp(-dt / tau);
        d.qd(k, k) = qc(k, k) * 0.5 * tau * (1.0 - std::exp(-2.0 * dt / tau));
      }
    }
    if constexpr (kHasLeverFlex<L>) {
      detail::second_order_discrete(d.lever_flex_phi, d.qd, qc, L::kLeverFlex, L::kLeverFlexRate,
                                    q.lever_flex_beta_per_s, dt);
    }
    return d;
  }

  /// ∂ω_en/∂V at the linearisation point (position fixed).
  static core::Mat3 J_wen_v(const ProcessInputs& in) {
    const core::EarthRadii r = core::earth_radii(in.lat_rad);
    const double irn = 1.0 / (r.rn_m + in.h_m), irm = 1.0 / (r.rm_m + in.h_m);
    core::Mat3 j = core::Mat3::Zero();
    j(0, 1) = irn;
    j(1, 0) = -irm;
    j(2, 1) = -std::tan(in.lat_rad) * irn;
    return j;
  }
};

}  // namespace tadds::filter
