#pragma once
// Rotations with the frame convention of docs/ALGORITHM.md:
//   C_bn takes a vector from frame b to frame n (v_n = C_bn * v_b); q_bn is the same rotation.
//   Euler angles are roll-pitch-yaw of the 3-2-1 (z-y-x) sequence: C_bn = Rz(yaw) Ry(pitch) Rx(roll).
//   [x×] is the skew matrix: skew(a) * b = a.cross(b).
//   Small-angle errors: C̃ = (I - [φ×]) C  ⇔  C̃ = exp(-[φ×]) C to first order.
//   SO(3) Jacobians (left/right, and the inverse of the left) for rates of rotation vectors.

#include <cmath>

#include "tadds/core/types.hpp"

namespace tadds::core {

/// [v×]: skew(v) * w == v.cross(w).
inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

/// The vector of a skew-symmetric matrix (its antisymmetric part, for a general matrix).
inline Vec3 vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

/// C_bn from roll, pitch, yaw [rad] (3-2-1).
inline Mat3 euler_to_dcm(const Vec3& rpy_rad) {
  const double sr = std::sin(rpy_rad.x()), cr = std::cos(rpy_rad.x());
  const double sp = std::sin(rpy_rad.y()), cp = std::cos(rpy_rad.y());
  const double sy = std::sin(rpy_rad.z()), cy = std::cos(rpy_rad.z());
  Mat3 c;
  c << cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy,  //
      cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy,   //
      -sp, sr * cp, cr * cp;
  return c;
}

/// Roll, pitch, yaw [rad] of C_bn; yaw in (-pi, pi], pitch in [-pi/2, pi/2].
inline Vec3 dcm_to_euler(const Mat3& c_bn) {
  const double s = std::fmax(-1.0, std::fmin(1.0, -c_bn(2, 0)));
  return Vec3(std::atan2(c_bn(2, 1), c_bn(2, 2)), std::asin(s), std::atan2(c_bn(1, 0), c_bn(0, 0)));
}

inline Quat euler_to_quat(const Vec3& rpy_rad) {
  return Quat(euler_to_dcm(rpy_rad)).normalized();
}
inline Vec3 quat_to_euler(const Quat& q_bn) {
  return dcm_to_euler(q_bn.toRotationMatrix());
}

/// Quaternion of the rotation vector `rv` (axis * angle [rad]); exact for any angle, stable near 0.
inline Quat rotvec_to_quat(const Vec3& rv) {
  const double a2 = rv.squaredNorm();
  const double a = std::sqrt(a2);
  double half_sinc;  // sin(a/2)/a
  double c;
  if (a < 1e-4) {
    half_sinc = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
    c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
  } else {
    half_sinc = std::sin(0.5 * a) / a;
    c = std::cos(0.5 * a);
  }
  return Quat(c, half_sinc * rv.x(), half_sinc * rv.y(), half_sinc * rv.z());
}

/// Rotation vector of a unit quaternion, angle in [0, pi].
inline Vec3 quat_to_rotvec(const Quat& q_in) {
  Quat q = q_in.w() < 0.0 ? Quat(-q_in.w(), -q_in.x(), -q_in.y(), -q_in.z()) : q_in;
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-8) {
    return (2.0 / q.w()) * (1.0 - s * s / (3.0 * q.w() * q.w())) * v;  // series of 2*atan2(s,w)/s
  }
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

/// exp([rv×]): the DCM of a rotation vector.
inline Mat3 rotvec_to_dcm(const Vec3& rv) {
  return rotvec_to_quat(rv).toRotationMatrix();
}
inline Vec3 dcm_to_rotvec(const Mat3& c) {
  return quat_to_rotvec(Quat(c));
}

/// Left Jacobian of SO(3): d/dt exp([θ×]) = [(J_l(θ) θ̇)×] exp([θ×]), and
/// exp([(θ + δ)×]) = exp([(J_l(θ) δ)×]) exp([θ×]) to first order in δ.
///   J_l = I + (1 − cos a)/a² [θ×] + (a − sin a)/a³ [θ×]²,  a = |θ|.
inline Mat3 so3_left_jacobian(const Vec3& rv) {
  const double a2 = rv.squaredNorm();
  double c1, c2;  // (1 - cos a)/a^2, (a - sin a)/a^3
  if (a2 < 1e-6) {
    c1 = 0.5 - a2 / 24.0 + a2 * a2 / 720.0;
    c2 = 1.0 / 6.0 - a2 / 120.0 + a2 * a2 / 5040.0;
  } else {
    const double a = std::sqrt(a2);
    c1 = (1.0 - std::cos(a)) / a2;
    c2 = (a - std::sin(a)) / (a2 * a);
  }
  const Mat3 k = skew(rv);
  return Mat3::Identity() + c1 * k + c2 * k * k;
}

/// Right Jacobian: exp([(θ + δ)×]) = exp([θ×]) exp([(J_r(θ) δ)×]); J_r(θ) = J_l(−θ).
inline Mat3 so3_right_jacobian(const Vec3& rv) {
  return so3_left_jacobian(-rv);
}

/// Inverse of the left Jacobian: I − ½[θ×] + (1/a² − (1 + cos a)/(2 a sin a)) [θ×]² (a < π).
inline Mat3 so3_left_jacobian_inv(const Vec3& rv) {
  const double a2 = rv.squaredNorm();
  double c;
  if (a2 < 1e-6) {
    c = 1.0 / 12.0 + a2 / 720.0 + a2 * a2 / 30240.0;
  } else {
    const double a = std::sqrt(a2);
    c = 1.0 / a2 - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  }
  const Mat3 k = skew(rv);
  return Mat3::Identity() - 0.5 * k + c * k * k;
}

/// The coning between two parts of a split stream of increments: R integrates the whole
/// increments a_k + r_k, D the kept ones a_k plus this term, ρ_k = ρ_{k−1} + r_k is the split-off
/// part as an angle, and then R_k = D_k exp([ρ_k×]). By Baker-Campbell-Hausdorff to second order,
///   log(exp(ρ_{k−1}) exp(a_k + r_k) exp(−ρ_k)) = a_k + ρ_{k−1}×a_k + ½ ρ_{k−1}×r_k + ½ r_k×a_k.
/// Without it D drifts from R exp(−ρ): products of two oscillations of one band rectify. `a_k` may
/// be the kept increment's oscillating part only (its slow part against a zero-mean ρ is a
/// first-order wobble that does not accumulate).
inline Vec3 split_coning(const Vec3& a_k, const Vec3& rho_prev, const Vec3& r_k) {
  return rho_prev.cross(a_k) + 0.5 * rho_prev.cross(r_k) + 0.5 * r_k.cross(a_k);
}

}  // namespace tadds::core
