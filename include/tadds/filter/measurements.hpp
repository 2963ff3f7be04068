#pragma once
// The two measurement types of the transfer-alignment filter, each with z (from the data),
// h(x) (predicted from the state), H = ∂h/∂x and R.
//
// Velocity matching (paper eqs. 5-8), lever-arm-compensated MINS velocity (eq. 7):
//   V_m^comp = V_m^n + C_an [(ω_ia^a − ω_ie^a) × r^a],   ω_ea^a = ω_ia^a − C_na ω_ie^n
//   z_v = Ṽ_s^n − V_m^comp = δV + C_an [ω_ea^a×] δr + v_v           (eq. 8; exactly linear)
//   H_v = [ I  0  0  0  0  0  C_an[ω_ea^a×] ]
// v_v = C_an (ω_ea^a × r_f + ṙ_f) is the linear flexure; the 30-state layout carries r_f, ṙ_f as
// states, so h gains C_an [ω_ea^a×] r_f + C_an ṙ_f and only the rest stays in R.
//
// Attitude matching (paper eqs. 10-15), observation from the computed SIMU attitude C̃_bn, the
// nominal mounting C̃_ab and the MINS attitude C_an:
//   Z_obs = C̃_bn C̃_ab C_na                                          (eq. 10)
// With C̃_bn = exp(−[φ×]) C_bn and C̃_ab = exp(−[ζ×]) C_ab (true C_an = C_bn C_ab), exactly
//   Z_obs = exp(−[(C̃_bn ζ)×]) exp(−[φ×]),
// so the measurement is the rotation vector z with Z_obs = exp(−[z×]) (the sign that matches
// I − [z×]; its small-angle reading is the paper's [Z(2,3), Z(3,1), Z(1,2)], eq. 15) and
//   h(x) = log( exp([φ×]) exp([u×]) ),   u = C̃_bn ζ,   ζ = ζ_stat (+ ζ_flex)
//   H_φ = J_l⁻¹(h) J_l(φ),   H_ζ = J_r⁻¹(h) J_r(u) C̃_bn                (exact, BCH)
// At φ = 0, ζ = 0 this is the paper's H_att = [0 I 0 0 C̃_bn C̃_bn 0]; the exact form matters
// once ζ reaches a degree (a 1° ζ changes H_φ by ~1 %).

#include <array>

#include "tadds/core/rotations.hpp"
#include "tadds/filter/layout.hpp"
#include "tadds/filter/so3.hpp"

namespace tadds::filter {

struct VelocityMatch {
  core::Vec3 vel_simu_n_mps = core::Vec3::Zero();    ///< Ṽ_s: computed SIMU velocity
  core::Vec3 vel_mins_n_mps = core::Vec3::Zero();    ///< V_m: MINS velocity, same time tag
  core::Mat3 C_an = core::Mat3::Identity();          ///< MINS attitude a -> n
  core::Vec3 omega_ia_a_radps = core::Vec3::Zero();  ///< MINS body rate w.r.t. inertial space
  core::Vec3 omega_ie_n_radps = core::Vec3::Zero();  ///< earth rate at the MINS
  core::Vec3 lever_arm_a_m = core::Vec3::Zero();     ///< nominal lever arm r^a (SIMU w.r.t. MINS)
  core::Mat3 R = core::Mat3::Identity();             ///< measurement noise covariance [(m/s)²]

  core::Vec3 omega_ea_a() const { return omega_ia_a_radps - C_an.transpose() * omega_ie_n_radps; }
  /// Eq. 7.
  core::Vec3 compensated_mins_velocity() const { return vel_mins_n_mps + C_an * omega_ea_a().cross(lever_arm_a_m); }
  /// Eq. 8, left-hand side.
  core::Vec3 z() const { return vel_simu_n_mps - compensated_mins_velocity(); }

  template <class L>
  core::Vec3 h(const StateVec<L>& x) const {
    core::Vec3 r = x.template segment<3>(L::kLeverArm);
    core::Vec3 v = x.template segment<3>(L::kDv);
    if constexpr (kHasLeverFlex<L>) {
      r += x.template segment<3>(L::kLeverFlex);
      v += C_an * x.template segment<3>(L::kLeverFlexRate);
    }
    return v + C_an * omega_ea_a().cross(r);
  }
  template <class L>
  MeasJac<L, 3> H() const {
    MeasJac<L, 3> j = MeasJac<L, 3>::Zero();
    j.template block<3, 3>(0, L::kDv).setIdentity();
    j.template block<3, 3>(0, L::kLeverArm) = C_an * core::skew(omega_ea_a());
    if constexpr (kHasLeverFlex<L>) {
      j.template block<3, 3>(0, L::kLeverFlex) = C_an * core::skew(omega_ea_a());
      j.template block<3, 3>(0, L::kLeverFlexRate) = C_an;
    }
    return j;
  }
};

struct AttitudeMatch {
  core::Mat3 C_bn_simu = core::Mat3::Identity();     ///< C̃_bn: computed SIMU attitude
  core::Mat3 C_ab_nominal = core::Mat3::Identity();  ///< C̃_ab: nominal (assumed) mounting
  core::Mat3 C_an = core::Mat3::Identity();          ///< MINS attitude a -> n, same time tag
  core::Mat3 R = core::Mat3::Identity();             ///< measurement noise covariance [rad²]
  /// The ζ_flex block is a rotation of the computed attitude, not of the mounting: a resonance of
  /// the SIMU's outputs that the true attitude does not follow, C̃_bn = exp(−[φ×]) C_bn exp(−[ζ_f×]).
  /// It then composes next to φ instead of adding to ζ_stat,
  ///   h = log(exp(φ) exp(C̃_bn ζ_f) exp(C̃_bn ζ_s)),
  /// which differs from the sum's h by ½ C̃_bn(ζ_f × ζ_s): with a 1° boresight, a 4′ output
  /// resonance leaks 0.03′ into the cross axes, where no state can explain it.
  bool flex_is_output_rotation = false;

  /// Eq. 10.
  core::Mat3 z_obs() const { return C_bn_simu * C_ab_nominal * C_an.transpose(); }
  /// Exact reading: Z_obs = exp(−[z×]).
  core::Vec3 z() const { return so3::log(z_obs().transpose()); }
  /// The paper's small-angle reading (eq. 15), 1-based (2,3), (3,1), (1,2).
  core::Vec3 z_small_angle() const {
    const core::Mat3 m = z_obs();
    return core::Vec3(m(1, 2), m(2, 0), m(0, 1));
  }

  template <class L>
  static core::Vec3 zeta(const StateVec<L>& x) {
    static_assert(kHasZeta<L>, "attitude matching needs a layout with mounting states");
    core::Vec3 s = x.template segment<3>(L::kZetaStat);
    if constexpr (kHasFlex<L>) s += x.template segment<3>(L::kZetaFlex);
    return s;
  }

  template <class L>
  core::Vec3 h(const StateVec<L>& x) const {
    if constexpr (kHasFlex<L>) {
      if (flex_is_output_rotation) {
        const core::Vec3 u_f = C_bn_simu * x.template segment<3>(L::kZetaFlex);
        const core::Vec3 u_s = C_bn_simu * x.template segment<3>(L::kZetaStat);
        return so3::log(so3::exp(x.template segment<3>(L::kPhi)) * so3::exp(u_f) * so3::exp(u_s));
      }
    }
    const core::Vec3 u = C_bn_simu * zeta<L>(x);
    return so3::log(so3::exp(x.template segment<3>(L::kPhi)) * so3::exp(u));
  }

  template <class L>
  MeasJac<L, 3> H(const StateVec<L>& x) const {
    const core::Vec3 phi = x.template segment<3>(L::kPhi);
    if constexpr (kHasFlex<L>) {
      if (flex_is_output_rotation) {
        // exp(u + δ) = exp(u) exp(J_r(u) δ), and exp(w) exp(u_s) = exp(u_s) exp(exp(u_s)ᵀ w)
        const core::Vec3 u_f = C_bn_simu * x.template segment<3>(L::kZetaFlex);
        const core::Vec3 u_s = C_bn_simu * x.template segment<3>(L::kZetaStat);
        const core::Mat3 E_s = so3::exp(u_s);
        const core::Vec3 hx = so3::log(so3::exp(phi) * so3::exp(u_f) * E_s);
        const core::Mat3 Jr_inv = so3::right_jacobian_inv(hx);
        MeasJac<L, 3> j = MeasJac<L, 3>::Zero();
        j.template block<3, 3>(0, L::kPhi) = so3::left_jacobian_inv(hx) * so3::left_jacobian(phi);
        j.template block<3, 3>(0, L::kZetaStat) = Jr_inv * so3::right_jacobian(u_s) * C_bn_simu;
        j.template block<3, 3>(0, L::kZetaFlex) = Jr_inv * E_s.transpose() * so3::right_jacobian(u_f) * C_bn_simu;
        return j;
      }
    }
    const core::Vec3 u = C_bn_simu * zeta<L>(x);
    const core::Vec3 hx = so3::log(so3::exp(phi) * so3::exp(u));
    MeasJac<L, 3> j = MeasJac<L, 3>::Zero();
    j.template block<3, 3>(0, L::kPhi) = so3::left_jacobian_inv(hx) * so3::left_jacobian(phi);
    const core::Mat3 hz = so3::right_jacobian_inv(hx) * so3::right_jacobian(u) * C_bn_simu;
    j.template block<3, 3>(0, L::kZetaStat) = hz;
    if constexpr (kHasFlex<L>) j.template block<3, 3>(0, L::kZetaFlex) = hz;
    return j;
  }
};

// Attitude matching on the mean of a match interval (the samples k = 1..N since the last match,
// the last one now). Each sample's rotation vector z_k (n axes) is taken to the SIMU axes of its
// own instant, where the mounting is constant, and averaged:
//   z̄ = (1/N) Σ C̃_bnₖᵀ z_k,   h̄(x) = (1/N) Σ C̃_bnₖᵀ h_k(x_k),   H̄ = (1/N) Σ C̃_bnₖᵀ H_k(x_k) ∂x_k/∂x
// with x_k the state at sample k from the state x now: the same, except the flexure of a layout with
// its rate, ζ_f,k = ζ_f − Δt_k ζ̇_f (Δt_k = now − t_k; first order, Δt_k ≤ the interval). A
// vibration of the SIMU at the match rate f_a or a multiple averages out (the mean's response has
// its zeros there) instead of aliasing into a constant; R is the variance of the mean, SIMU axes.
struct AttitudeMatchMean {
  static constexpr int kMaxSamples = 256;
  struct Sample {
    AttitudeMatch m;   // its C_bn_simu, C_ab_nominal and C_an (R unused)
    double t_s = 0.0;  // its time [s]
  };
  std::array<Sample, kMaxSamples> samples{};
  int count = 0;
  double now_s = 0.0;                     ///< the time of the match, where the state x is [s]
  core::Mat3 R = core::Mat3::Identity();  ///< variance of the mean, SIMU axes [rad²]

  bool add(const AttitudeMatch& m, double t_s) {
    if (count >= kMaxSamples) return false;
    samples[static_cast<std::size_t>(count++)] = Sample{m, t_s};
    return true;
  }
  void clear() { count = 0; }

  core::Vec3 z() const {
    core::Vec3 s = core::Vec3::Zero();
    for (int k = 0; k < count; ++k) s += samples[k].m.C_bn_simu.transpose() * samples[k].m.z();
    return s / count;
  }

  template <class L>
  StateVec<L> at_sample(const StateVec<L>& x, double dt_s) const {
    StateVec<L> xk = x;
    if constexpr (kHasFlexRate<L>)
      xk.template segment<3>(L::kZetaFlex) -= dt_s * x.template segment<3>(L::kZetaFlexRate);
    return xk;
  }

  template <class L>
  core::Vec3 h(const StateVec<L>& x) const {
    core::Vec3 s = core::Vec3::Zero();
    for (int k = 0; k < count; ++k)
      s += samples[k].m.C_bn_simu.transpose() * samples[k].m.template h<L>(at_sample<L>(x, now_s - samples[k].t_s));
    return s / count;
  }

  template <class L>
  MeasJac<L, 3> H(const StateVec<L>& x) const {
    MeasJac<L, 3> j = MeasJac<L, 3>::Zero();
    for (int k = 0; k < count; ++k) {
      const Sample& sk = samples[k];
      const double dt = now_s - sk.t_s;
      MeasJac<L, 3> jk = sk.m.C_bn_simu.transpose() * sk.m.template H<L>(at_sample<L>(x, dt));
      if constexpr (kHasFlexRate<L>)
        jk.template block<3, 3>(0, L::kZetaFlexRate) -= dt * jk.template block<3, 3>(0, L::kZetaFlex);
      j += jk;
    }
    return j / count;
  }
};

}  // namespace tadds::filter
