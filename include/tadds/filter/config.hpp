#pragma once
// Filter tuning: initial covariance P0, process noise Q, measurement noise R and the gates, all SI.
// Where the numbers come from (the installation file: the sensor grade, the tolerances and the
// structure; paper Table 4 by default) is documented in docs/filter.md; config/tuning.hpp derives
// them from the installation.
//
// P0 and the initialisation: the SIMU attitude is initialised from the MINS and the nominal
// mounting, C̃_bn(0) = C_an C̃_ba. With the true mounting C_ab = exp([ζ×]) C̃_ab this makes
//   φ(0) = −C_bn ζ(0)   (ζ(0) = ζ_stat + ζ_flex(0)),
// an exact correlation: the attitude observation is zero at t0 whatever ζ is. P0 carries it:
//   P_φφ = C (P_s + P_f) Cᵀ + P_φ,extra,  P_φs = −C P_s,  P_φf = −C P_f   (C = C_bn(0)),
// where P_φ,extra is a small independent attitude uncertainty (numerics, MINS attitude error).
// The angular vibration at t0 is part of φ(0) too, φ(0) = −C (ζ(0) + ζ_vib(0)), but of no state:
// it stays in the SIMU attitude as an independent error, P_φφ += C P_vib Cᵀ (P_vib the vibration's
// variance, the same that enters R_att). Without it the filter takes the attitude observation to
// be known to P_φ,extra at t0 and puts a persistent ζ_vib(0) into the gyro bias and ζ.
// Without a ζ_flex state (V, 18 states) there is no P_φf: the flexure's part of φ(0) is then an
// independent attitude error (it decays instead of staying in a constant ζ). In V (no ζ states)
// the whole mounting uncertainty is P_φφ.

#include <cstdint>

#include "tadds/core/types.hpp"
#include "tadds/core/units.hpp"
#include "tadds/filter/layout.hpp"
#include "tadds/filter/process_model.hpp"

namespace tadds::filter {

struct FilterConfig {
  // ---- initial 1σ ----
  core::Vec3 init_vel_sigma_n_mps = core::Vec3::Constant(0.1);
  core::Vec3 init_att_extra_sigma_n_rad = core::Vec3::Constant(1e-4);  ///< P_φ,extra (see above)
  core::Vec3 init_accel_bias_sigma_b_mps2 = core::Vec3::Constant(200.0 * units::kMicroG_mps2);
  core::Vec3 init_gyro_bias_sigma_b_radps = core::Vec3::Constant(units::kDegPerHour_radps);  ///< 1 °/h
  core::Vec3 init_mount_sigma_b_rad = core::Vec3::Constant(units::deg(1.0));                 ///< ζ_stat, 1°
  core::Vec3 init_flex_sigma_b_rad = core::Vec3::Zero();     ///< ζ_flex(0) (all layouts: part of φ(0))
  core::Vec3 init_att_vib_sigma_b_rad = core::Vec3::Zero();  ///< ζ_vib(0): the angular vibration's 1σ (SIMU axes)
  /// ζ̇_flex(0) of the second-order flexure (24 states; its stationary 1σ β σ). Uncorrelated with
  /// ζ_flex(0) (a stationary process and its rate are), so it has no share in φ(0).
  core::Vec3 init_flex_rate_sigma_b_radps = core::Vec3::Zero();
  core::Vec3 init_lever_arm_sigma_a_m = core::Vec3::Constant(0.05);
  core::Vec3 init_lever_flex_sigma_a_m = core::Vec3::Zero();         ///< r_f(0) (30 states)
  core::Vec3 init_lever_flex_rate_sigma_a_mps = core::Vec3::Zero();  ///< ṙ_f(0) (30 states)
  // ---- process noise (continuous densities) ----
  ProcessNoise process;
  bool transport_rate_terms = true;  ///< see process_model.hpp
  // ---- measurement noise 1σ ----
  /// Velocity match noise v_v = C_an ṙ^a (eq. 8): 1σ per MINS axis, R_v = C_an diag(σ²) C_na.
  core::Vec3 vel_meas_sigma_a_mps = core::Vec3::Constant(0.01);
  /// Attitude match noise C̃_bn ζ_vib (eq. 15): 1σ per SIMU axis, R_att = C̃_bn diag(σ²) C̃_nb.
  core::Vec3 att_meas_sigma_b_rad = core::Vec3::Constant(1e-4);
  // ---- gates: χ²(3) thresholds on the NIS ----
  double vel_gate_nis = 21.107516;  ///< χ²_3 at 1 − 1e-4
  double att_gate_nis = 21.107516;
  std::uint32_t max_consecutive_rejects = 10;

  /// Throws tadds::Error naming the field for a non-finite or negative value.
  void validate() const;
};

/// P0 of layout L given the SIMU attitude at initialisation (see the header comment).
template <class L>
StateCov<L> initial_covariance(const FilterConfig& c, const core::Mat3& C_bn0) {
  StateCov<L> p = StateCov<L>::Zero();
  const auto d = [](const core::Vec3& s) -> core::Mat3 { return s.cwiseAbs2().asDiagonal(); };
  const core::Mat3 ps = d(c.init_mount_sigma_b_rad), pf = d(c.init_flex_sigma_b_rad);
  p.template block<3, 3>(L::kDv, L::kDv) = d(c.init_vel_sigma_n_mps);
  p.template block<3, 3>(L::kPhi, L::kPhi) =
      C_bn0 * (ps + pf + d(c.init_att_vib_sigma_b_rad)) * C_bn0.transpose() + d(c.init_att_extra_sigma_n_rad);
  p.template block<3, 3>(L::kAccelBias, L::kAccelBias) = d(c.init_accel_bias_sigma_b_mps2);
  p.template block<3, 3>(L::kGyroBias, L::kGyroBias) = d(c.init_gyro_bias_sigma_b_radps);
  p.template block<3, 3>(L::kLeverArm, L::kLeverArm) = d(c.init_lever_arm_sigma_a_m);
  if constexpr (kHasZeta<L>) {
    p.template block<3, 3>(L::kZetaStat, L::kZetaStat) = ps;
    p.template block<3, 3>(L::kPhi, L::kZetaStat) = -C_bn0 * ps;
    p.template block<3, 3>(L::kZetaStat, L::kPhi) = -ps * C_bn0.transpose();
  }
  if constexpr (kHasFlex<L>) {
    p.template block<3, 3>(L::kZetaFlex, L::kZetaFlex) = pf;
    p.template block<3, 3>(L::kPhi, L::kZetaFlex) = -C_bn0 * pf;
    p.template block<3, 3>(L::kZetaFlex, L::kPhi) = -pf * C_bn0.transpose();
  }
  if constexpr (kHasFlexRate<L>) {
    p.template block<3, 3>(L::kZetaFlexRate, L::kZetaFlexRate) = d(c.init_flex_rate_sigma_b_radps);
  }
  if constexpr (kHasLeverFlex<L>) {
    p.template block<3, 3>(L::kLeverFlex, L::kLeverFlex) = d(c.init_lever_flex_sigma_a_m);
    p.template block<3, 3>(L::kLeverFlexRate, L::kLeverFlexRate) = d(c.init_lever_flex_rate_sigma_a_mps);
  }
  // Without a ζ_flex state (V, and the 18-state model with ζ̇ = 0) the flexure at t0 is not part of
  // a constant ζ: its share of φ(0) stays in P_φφ above as an independent uncertainty.
  return p;
}

}  // namespace tadds::filter
