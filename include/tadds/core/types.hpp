#pragma once
// Fixed-size Eigen aliases and the two sample types that flow through the core: one IMU output
// sample (increments, the form real IMUs deliver) and one MINS navigation solution.
// Time stamps are integer nanoseconds on the network's common time base at every boundary;
// arithmetic inside the math uses seconds (double).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace tadds::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Nanoseconds on the common time base.
using TimeNs = std::int64_t;

/// The double nearest t_ns / 1e9 (a correctly rounded division: 30 s prints as 30, where a
/// product with the inexact 1e-9 gives 30.000000000000004).
inline constexpr double ns_to_s(TimeNs t_ns) {
  return static_cast<double>(t_ns) / 1e9;
}
/// Seconds (e.g. as read from a file) to ns, rounded to the nearest ns.
inline TimeNs s_to_ns(double t_s) {
  return static_cast<TimeNs>(std::llround(t_s * 1e9));
}

/// One IMU output sample: angle and velocity increments over [stamp_ns - interval, stamp_ns].
struct ImuIncrement {
  TimeNs stamp_ns = 0;               ///< end of the integration interval [ns]
  double dt_s = 0.0;                 ///< integration interval [s]
  Vec3 dtheta_b_rad = Vec3::Zero();  ///< angle increment, b frame [rad]
  Vec3 dv_b_mps = Vec3::Zero();      ///< velocity increment (integrated specific force), b frame [m/s]
  std::uint64_t seq = 0;             ///< per-sensor sequence number
  std::uint32_t status = 0;          ///< ImuStatus bits (0 = good)
};

/// Bits of ImuIncrement::status (same values as idl/ImuSample.idl IMU_STATUS_*).
enum ImuStatus : std::uint32_t {
  kImuGyroSaturated = 1,   ///< a gyro channel hit its range
  kImuAccelSaturated = 2,  ///< an accelerometer channel hit its range
  kImuSensorFault = 4,     ///< built-in test failed
  kImuSimulated = 256,     ///< produced by the tadds simulator (informative)
  /// Set by the pipeline on the increments it interpolates across a gap (the filter adds the
  /// interpolation's error to its covariance); never on the wire: cleared on input.
  kImuBridged = 1u << 31,
  /// With kImuBridged, on the first increment of a gap only: the gap's length in samples (bits
  /// 24..30, saturated at 127). Also cleared on input.
  kImuBridgeGapMask = 0x7Fu << 24,
  /// The bits that make a sample unusable.
  kImuErrorBits = kImuGyroSaturated | kImuAccelSaturated | kImuSensorFault,
};

/// Validity bits of NavSample::validity (same values as idl/NavSolution.idl).
enum NavValidity : std::uint32_t {
  kNavValidPosition = 1,
  kNavValidVelocity = 2,
  kNavValidAttitude = 4,
  kNavValidRate = 8,
  kNavValidForce = 16,
  kNavValidAll = 31,
};

/// One MINS navigation solution. n = NED, a = MINS body frame.
struct NavSample {
  TimeNs stamp_ns = 0;                   ///< validity time [ns]
  double lat_rad = 0.0;                  ///< geodetic latitude [rad]
  double lon_rad = 0.0;                  ///< longitude [rad]
  double h_m = 0.0;                      ///< ellipsoidal height [m]
  Vec3 vel_n_mps = Vec3::Zero();         ///< velocity w.r.t. Earth in n (N, E, D) [m/s]
  Quat q_an = Quat::Identity();          ///< attitude a -> n
  Vec3 omega_ia_a_radps = Vec3::Zero();  ///< body rate w.r.t. inertial space, in a [rad/s]
  Vec3 f_a_mps2 = Vec3::Zero();          ///< specific force, in a [m/s^2]
  std::uint64_t seq = 0;
  std::uint32_t validity = kNavValidAll;
};

}  // namespace tadds::core
