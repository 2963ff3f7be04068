// Strapdown mechanization on increments in NED (model: KF-GINS insMech, with a predictor-corrector
// for the mid-interval earth quantities so the step needs no history but the previous increment,
// and the third-order terms that make a constant-rate motion exact to O(T^4)).
//
// Over the interval (t_{k-1}, t_k] of length T, with Δθ_k, Δv_k the increments of this sample and
// Δθ_{k-1}, Δv_{k-1} those of the one before:
//
//  velocity, in b(k-1):  Δv_b = Δv + ½Δθ×Δv + (Δθ_{k-1}×Δv + Δv_{k-1}×Δθ)/12 + ⅙Δθ×(Δθ×Δv)
//                         (rotation, two-sample sculling, constant-rate third order)
//  to n(k-1) and the rotation of n over the interval, ζ = ω_in^n(mid) T:
//      Δv_f^n = C Δv_b − ½ζ×(CΔv) − ⅓ζ×(C(Δθ×Δv)) + ⅙ζ×(ζ×(CΔv)),   C = C_bn(t_{k-1})
//      (the second-order cross terms of ∫ C_n(k-1)^n(t) C C_b(t)^b(k-1) f dt for constant rates;
//       with them a frame at rest on the earth sees Δv_f^n = f^n T to third order)
//  gravity and Coriolis at the mid point:  Δv_g^n = (g^n − (2ω_ie^n + ω_en^n) × v_mid) T
//      v_k = v_{k-1} + Δv_f^n + Δv_g^n
//  position, midpoint rule on v_mid = (v_{k-1}+v_k)/2 with radii at the mid latitude/height
//  attitude:  q_bn(k) = q(−ζ) ⊗ q_bn(k-1) ⊗ q(Δθ + Δθ_{k-1}×Δθ/12)        (two-sample coning)
//
// The mid-point earth quantities (ω_ie, ω_en, g, radii) come from a predictor pass with the
// quantities at t_{k-1}; one corrector pass makes their error O(T^2), i.e. O(T^3) per step.

#include "tadds/core/mechanization.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"

namespace tadds::core {

namespace {

struct EarthAt {
  double rm_h;  // R_M + h
  double rn_h;  // R_N + h
  Vec3 w_ie;
  Vec3 w_en;
  Vec3 g;
};

// The earth model (earth.hpp) at one point of the predictor-corrector step.
EarthAt earth_at(double lat, double h, const Vec3& v) {
  const EarthRadii r = earth_radii(lat);
  EarthAt e;
  e.rm_h = r.rm_m + h;
  e.rn_h = r.rn_m + h;
  e.w_ie = omega_ie_n(lat);
  e.w_en = omega_en_n(lat, h, v);
  e.g = gravity_n(lat, h);
  return e;
}

void check_sample(const ImuIncrement& s) {
  if (!(s.dt_s > 0.0) || !std::isfinite(s.dt_s))
    throw Error(fmt::format("mechanize_step: IMU sample seq {} at t = {} s: dt_s = {} must be finite and > 0", s.seq,
                            ns_to_s(s.stamp_ns), s.dt_s));
  if (!s.dtheta_b_rad.allFinite() || !s.dv_b_mps.allFinite())
    throw Error(
        fmt::format("mechanize_step: IMU sample seq {} at t = {} s: non-finite increment", s.seq, ns_to_s(s.stamp_ns)));
}

// The two-sample corrections hold only when imu_prev is the interval just before imu_cur and of
// about the same length (a gap or a rate change would make them wrong, not just inexact).
bool contiguous(const ImuIncrement& prev, const ImuIncrement& cur) {
  if (prev.stamp_ns >= cur.stamp_ns) return false;  // first sample (prev == cur) or out of order
  const double gap_s = ns_to_s(cur.stamp_ns - prev.stamp_ns);
  return std::abs(gap_s - cur.dt_s) <= 0.25 * cur.dt_s && std::abs(prev.dt_s - cur.dt_s) <= 0.25 * cur.dt_s;
}

}  // namespace

NavState mechanize_step(const NavState& prev, const ImuIncrement& imu_prev, const ImuIncrement& imu_cur,
                        const MechanizationOptions& opt) {
  check_sample(imu_cur);
  const double T = imu_cur.dt_s;
  const Vec3& dth = imu_cur.dtheta_b_rad;
  const Vec3& dv = imu_cur.dv_b_mps;
  const bool two = contiguous(imu_prev, imu_cur);
  const Vec3 dth_p = two ? imu_prev.dtheta_b_rad : Vec3::Zero().eval();
  const Vec3 dv_p = two ? imu_prev.dv_b_mps : Vec3::Zero().eval();

  const Mat3 C = prev.q_bn.toRotationMatrix();
  const Vec3 dth_x_dv = dth.cross(dv);
  Vec3 dv_b = dv;
  Vec3 rot_n = Vec3::Zero();  // C (Δθ×Δv), for the cross term with the n-frame rotation
  if (opt.sculling) {
    dv_b += 0.5 * dth_x_dv + (dth_p.cross(dv) + dv_p.cross(dth)) / 12.0 + dth.cross(dth_x_dv) / 6.0;
    rot_n = C * dth_x_dv;
  }
  const Vec3 Cdv_b = C * dv_b;
  const Vec3 Cdv = C * dv;

  // theta_in: rotation vector of the n frame over the interval (ω_in T).
  auto dv_f_of = [&](const Vec3& theta_in) {
    return Vec3(Cdv_b - 0.5 * theta_in.cross(Cdv) - theta_in.cross(rot_n) / 3.0 +
                theta_in.cross(theta_in.cross(Cdv)) / 6.0);
  };

  // Predictor: earth quantities at t_{k-1}.
  const EarthAt e0 = earth_at(prev.lat_rad, prev.h_m, prev.vel_n_mps);
  Vec3 dv_f = dv_f_of((e0.w_ie + e0.w_en) * T);
  Vec3 dv_g = (e0.g - (2.0 * e0.w_ie + e0.w_en).cross(prev.vel_n_mps)) * T;
  Vec3 v_mid = prev.vel_n_mps + 0.5 * (dv_f + dv_g);
  double h_mid = prev.h_m - 0.5 * v_mid.z() * T;
  double lat_mid = prev.lat_rad + 0.5 * v_mid.x() / e0.rm_h * T;

  // Corrector: earth quantities at the mid point.
  const EarthAt em = earth_at(lat_mid, h_mid, v_mid);
  dv_f = dv_f_of((em.w_ie + em.w_en) * T);
  dv_g = (em.g - (2.0 * em.w_ie + em.w_en).cross(v_mid)) * T;

  NavState cur;
  cur.stamp_ns = imu_cur.stamp_ns;
  cur.vel_n_mps = prev.vel_n_mps + dv_f + dv_g;

  // Position: midpoint rule with the final mid velocity and the radii at the mid point.
  v_mid = 0.5 * (prev.vel_n_mps + cur.vel_n_mps);
  cur.h_m = prev.h_m - v_mid.z() * T;
  h_mid = 0.5 * (prev.h_m + cur.h_m);
  const EarthRadii r_mid = earth_radii(lat_mid);
  cur.lat_rad = prev.lat_rad + v_mid.x() / (r_mid.rm_m + h_mid) * T;
  lat_mid = 0.5 * (prev.lat_rad + cur.lat_rad);
  const EarthRadii r_mid2 = earth_radii(lat_mid);
  cur.lon_rad = prev.lon_rad + v_mid.y() / ((r_mid2.rn_m + h_mid) * std::cos(lat_mid)) * T;

  // Attitude: rotation of n over the interval at the final mid point, body rotation with coning.
  const EarthAt ea = earth_at(lat_mid, h_mid, v_mid);
  const Vec3 theta_in = (ea.w_ie + ea.w_en) * T;
  Vec3 phi_b = dth;
  if (opt.coning) phi_b += dth_p.cross(dth) / 12.0;
  cur.q_bn = (rotvec_to_quat(-theta_in) * prev.q_bn * rotvec_to_quat(phi_b)).normalized();
  return cur;
}

}  // namespace tadds::core
