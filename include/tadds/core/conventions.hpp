#pragma once
// Conversions between tadds's axes and those of ENU / right-forward-up toolboxes (e.g. PSINS),
// docs/conventions.md. In tadds the navigation frame n is NED (north, east, down) and every body
// frame (MINS a, SIMU b) is FRD (x forward, y right, z down). Both changes of axes are the same
// constant matrix
//     P = [0 1 0; 1 0 0; 0 0 −1],   P = Pᵀ = P⁻¹,  det P = +1 (180° about (1, 1, 0)/√2),
//   vectors in n:          v_enu = C_ned_enu v_ned = (v_E, v_N, −v_D)
//   vectors in a body:     v_rfu = C_frd_rfu v_frd = (v_y, v_x, −v_z)
//   attitude b -> n:       C_bn(ENU, RFU) = C_ned_enu C_bn(NED, FRD) C_rfu_frd
//   mounting a -> b:       C_ab(RFU) = C_frd_rfu C_ab(FRD) C_rfu_frd
//   quaternions (w, x, y, z) of either:  (w, y, x, −z)
//   φ (in n), ζ (in b), rates, increments, forces, lever arm: vectors of their frame (signs kept,
//   because P is a rotation: exp(−[(Pφ)×]) = P exp(−[φ×]) P).
//   Euler angles: tadds's roll, pitch, yaw (3-2-1, NED/FRD) are the 3-1-2 angles (pitch, roll,
//   yaw) of C_bn(ENU, RFU), PSINS's att = [pitch; roll; yaw], with the yaw negated.
// Every conversion is its own inverse; the functions of both directions exist so that call sites
// name the frames they go from and to.

#include <cmath>

#include "tadds/core/types.hpp"

namespace tadds::core {

/// C_ned_enu: v_enu = C_ned_enu v_ned (= C_enu_ned).
inline Mat3 C_ned_enu() {
  Mat3 c;
  c << 0.0, 1.0, 0.0,  //
      1.0, 0.0, 0.0,   //
      0.0, 0.0, -1.0;
  return c;
}
inline Mat3 C_enu_ned() {
  return C_ned_enu();
}
/// C_frd_rfu: v_rfu = C_frd_rfu v_frd (= C_rfu_frd); the same matrix as C_ned_enu.
inline Mat3 C_frd_rfu() {
  return C_ned_enu();
}
inline Mat3 C_rfu_frd() {
  return C_ned_enu();
}

/// A vector in n: (N, E, D) -> (E, N, U).
inline Vec3 vec_ned_to_enu(const Vec3& v_ned) {
  return Vec3(v_ned.y(), v_ned.x(), -v_ned.z());
}
/// (E, N, U) -> (N, E, D).
inline Vec3 vec_enu_to_ned(const Vec3& v_enu) {
  return Vec3(v_enu.y(), v_enu.x(), -v_enu.z());
}
/// A vector in a body frame: (forward, right, down) -> (right, forward, up).
inline Vec3 vec_frd_to_rfu(const Vec3& v_frd) {
  return Vec3(v_frd.y(), v_frd.x(), -v_frd.z());
}
/// (right, forward, up) -> (forward, right, down).
inline Vec3 vec_rfu_to_frd(const Vec3& v_rfu) {
  return Vec3(v_rfu.y(), v_rfu.x(), -v_rfu.z());
}

/// Attitude b -> n: C_bn with n = NED, b = FRD  ->  C_bn with n = ENU, b = RFU.
inline Mat3 C_bn_ned_frd_to_enu_rfu(const Mat3& C_bn) {
  return C_ned_enu() * C_bn * C_rfu_frd();
}
inline Mat3 C_bn_enu_rfu_to_ned_frd(const Mat3& C_bn) {
  return C_enu_ned() * C_bn * C_frd_rfu();
}
/// Quaternion q_bn (Hamilton, w first, b -> n): (w, x, y, z) -> (w, y, x, −z).
inline Quat q_bn_ned_frd_to_enu_rfu(const Quat& q_bn) {
  return Quat(q_bn.w(), q_bn.y(), q_bn.x(), -q_bn.z());
}
inline Quat q_bn_enu_rfu_to_ned_frd(const Quat& q_bn) {
  return Quat(q_bn.w(), q_bn.y(), q_bn.x(), -q_bn.z());
}

/// Mounting a -> b (both bodies FRD -> both RFU).
inline Mat3 C_ab_frd_to_rfu(const Mat3& C_ab) {
  return C_frd_rfu() * C_ab * C_rfu_frd();
}
inline Mat3 C_ab_rfu_to_frd(const Mat3& C_ab) {
  return C_rfu_frd() * C_ab * C_frd_rfu();
}
inline Quat q_ab_frd_to_rfu(const Quat& q_ab) {
  return Quat(q_ab.w(), q_ab.y(), q_ab.x(), -q_ab.z());
}
inline Quat q_ab_rfu_to_frd(const Quat& q_ab) {
  return Quat(q_ab.w(), q_ab.y(), q_ab.x(), -q_ab.z());
}

/// An angle in (−π, π].
inline double wrap_pi(double a_rad) {
  constexpr double kPi = 3.14159265358979323846;
  a_rad = std::remainder(a_rad, 2.0 * kPi);
  return a_rad <= -kPi ? a_rad + 2.0 * kPi : a_rad;
}

/// C_bn (n = ENU, b = RFU) of the 3-1-2 Euler angles pry = (pitch, roll, yaw) [rad] (PSINS's att,
/// a2mat): C_bn = Rz(yaw) Rx(pitch) Ry(roll). Yaw is positive counter-clockwise seen from above
/// (from north toward west), pitch positive nose up, roll positive right side down.
inline Mat3 euler312_to_dcm(const Vec3& pry_rad) {
  const double sp = std::sin(pry_rad.x()), cp = std::cos(pry_rad.x());
  const double sr = std::sin(pry_rad.y()), cr = std::cos(pry_rad.y());
  const double sy = std::sin(pry_rad.z()), cy = std::cos(pry_rad.z());
  Mat3 c;
  c << cr * cy - sp * sr * sy, -cp * sy, sr * cy + sp * cr * sy,  //
      cr * sy + sp * sr * cy, cp * cy, sr * sy - sp * cr * cy,    //
      -cp * sr, sp, cp * cr;
  return c;
}

/// (pitch, roll, yaw) [rad] of C_bn (ENU, RFU), 3-1-2 (PSINS m2att): pitch in [−π/2, π/2], roll
/// and yaw from atan2.
inline Vec3 dcm_to_euler312(const Mat3& C_bn) {
  const double s = std::fmax(-1.0, std::fmin(1.0, C_bn(2, 1)));
  return Vec3(std::asin(s), std::atan2(-C_bn(2, 0), C_bn(2, 2)), std::atan2(-C_bn(0, 1), C_bn(1, 1)));
}

/// tadds's roll, pitch, yaw (3-2-1 of C_bn in NED/FRD) -> (pitch, roll, yaw) 3-1-2 of the same
/// attitude in ENU/RFU: (pitch, roll, −yaw), the yaw wrapped to (−π, π].
inline Vec3 rpy_ned_frd_to_pry_enu_rfu(const Vec3& rpy_rad) {
  return Vec3(rpy_rad.y(), rpy_rad.x(), wrap_pi(-rpy_rad.z()));
}
/// (pitch, roll, yaw) 3-1-2 in ENU/RFU -> roll, pitch, yaw 3-2-1 in NED/FRD.
inline Vec3 pry_enu_rfu_to_rpy_ned_frd(const Vec3& pry_rad) {
  return Vec3(pry_rad.y(), pry_rad.x(), wrap_pi(-pry_rad.z()));
}

}  // namespace tadds::core
