#pragma once
// AlignmentEstimate: the alignment state of one SIMU, field for field the DDS type
// idl/AlignmentState.idl (same names, same order, same units, same HEALTH_* bit values), so the
// DDS layer converts it without any math. Frames and error conventions as in the IDL:
// computed C_bn = (I − [φ×]) true C_bn; nominal C_ab = (I − [ζ×]) true C_ab; sigmas are 1σ.

#include <cstdint>

#include "tadds/core/types.hpp"

namespace tadds::pipeline {

/// Same values as the IDL enum FilterVariant (and filter::Variant).
enum class FilterVariant : std::uint32_t { kV = 0, kVAtt = 1, kVAttWavelet = 2 };

/// Bits of AlignmentEstimate::health: the IDL's HEALTH_* constants.
enum HealthBits : std::uint32_t {
  kHealthConverged = 1,         ///< mounting σ (every axis) below the convergence threshold
  kHealthDegraded = 2,          ///< estimate usable, but one of the bits below is set
  kHealthMinsStale = 4,         ///< no fresh MINS data at the last SIMU sample: filter coasting
  kHealthImuGap = 8,            ///< a gap or sequence jump in the SIMU stream, recently
  kHealthCovarianceFault = 16,  ///< P lost positive definiteness (repaired/reset), recently
  kHealthInnovationGated = 32,  ///< measurements rejected by the χ² gate, recently
  kHealthDeadlineMissed = 64,   ///< an input topic missed its QoS deadline (raised by the DDS layer)
  kHealthBadInput = 128,        ///< invalid samples (NaN, time backwards, duplicate) dropped, recently
  kHealthWarmStart =
      256,  ///< started from an earlier estimate (calibration, resumed state), not the installation prior
};
/// The bits that make an estimate "degraded".
inline constexpr std::uint32_t kHealthFaultMask = kHealthMinsStale | kHealthImuGap | kHealthCovarianceFault |
                                                  kHealthInnovationGated | kHealthDeadlineMissed | kHealthBadInput;

struct AlignmentEstimate {
  std::uint32_t sensor_id = 0;  ///< SIMU station id
  std::uint64_t seq = 0;        ///< per-sensor publication counter (0, 1, 2, ...)
  core::TimeNs stamp_ns = 0;    ///< time stamp of the last SIMU sample used [ns]
  FilterVariant variant = FilterVariant::kVAtt;

  core::Quat q_bn = core::Quat::Identity();  ///< estimated SIMU attitude b->n
  core::Quat q_ab = core::Quat::Identity();  ///< estimated mounting a->b
  /// The mounting as roll, pitch, yaw (3-2-1) of the SIMU axes relative to the MINS axes:
  /// euler_to_dcm(rpy) = C_ba = C_abᵀ (the convention of the scenario's mounting_rpy_deg).
  core::Vec3 mount_rpy_rad = core::Vec3::Zero();
  core::Vec3 phi_rad = core::Vec3::Zero();         ///< SIMU attitude error removed so far (sum of corrections), n
  core::Vec3 phi_sigma_rad = core::Vec3::Zero();   ///< 1σ of the remaining SIMU attitude error, n
  core::Vec3 zeta_rad = core::Vec3::Zero();        ///< mounting misalignment ζ = ζ_stat + ζ_flex, b
  core::Vec3 zeta_sigma_rad = core::Vec3::Zero();  ///< 1σ of ζ, b
  /// The static part ζ_stat of ζ (the boresight a weapon or sensor alignment applies) and its 1σ;
  /// equal to ζ and its 1σ in the models without a flexure state (V, 18 states).
  core::Vec3 zeta_stat_rad = core::Vec3::Zero();
  core::Vec3 zeta_stat_sigma_rad = core::Vec3::Zero();
  /// The flexure part ζ_flex = ζ − ζ_stat and its 1σ; zero (σ 0) in the models without a flexure
  /// state.
  core::Vec3 zeta_flex_rad = core::Vec3::Zero();
  core::Vec3 zeta_flex_sigma_rad = core::Vec3::Zero();
  core::Vec3 vel_err_n_mps = core::Vec3::Zero();  ///< SIMU velocity error removed so far, n
  core::Vec3 vel_err_sigma_n_mps = core::Vec3::Zero();
  core::Vec3 accel_bias_b_mps2 = core::Vec3::Zero();  ///< accelerometer bias estimate, b
  core::Vec3 accel_bias_sigma_b_mps2 = core::Vec3::Zero();
  core::Vec3 gyro_bias_b_radps = core::Vec3::Zero();  ///< gyro bias estimate, b
  core::Vec3 gyro_bias_sigma_b_radps = core::Vec3::Zero();
  core::Vec3 lever_arm_err_a_m = core::Vec3::Zero();  ///< lever-arm error δr (true − nominal), a
  core::Vec3 lever_arm_err_sigma_a_m = core::Vec3::Zero();

  double vel_innov_nis = 0.0;  ///< NIS of the last velocity update attempted (0 before the first)
  double att_innov_nis = 0.0;  ///< NIS of the last attitude update attempted (0 before the first / in V)
  std::uint32_t vel_updates = 0;
  std::uint32_t att_updates = 0;
  std::uint32_t vel_rejected = 0;
  std::uint32_t att_rejected = 0;
  std::uint64_t imu_samples = 0;  ///< SIMU samples run through mechanization and filter
  std::uint32_t imu_gaps = 0;     ///< gaps / sequence jumps seen in the SIMU input
  std::uint32_t bad_samples = 0;  ///< invalid input samples dropped (SIMU and MINS)
  double denoise_delay_s = 0.0;   ///< fixed output delay of the streaming denoiser [s] (0 if off)
  std::uint32_t health = 0;       ///< HealthBits
};

}  // namespace tadds::pipeline
