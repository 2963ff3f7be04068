#include "tadds/core/limits.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tadds::core::limits {

std::string outside(double v, const Range& r) {
  if (r.contains(v)) return {};
  if (!std::isfinite(v)) return fmt::format("{} is not finite", v);
  return fmt::format("{} outside [{:g}, {:g}] {}", v, r.lo, r.hi, r.unit);
}

namespace {

/// Accumulates the first violation, "name = <why>".
struct First {
  std::optional<std::string> msg;
  void operator()(const char* name, double v, const Range& r) {
    if (msg) return;
    std::string why = outside(v, r);
    if (!why.empty()) msg = fmt::format("{} = {}", name, why);
  }
};

}  // namespace

std::optional<std::string> check(const ImuIncrement& s) {
  First f;
  f("t_s", ns_to_s(s.stamp_ns), kTime_s);
  f("dt_s", s.dt_s, kImuInterval_s);
  if (f.msg) return f.msg;  // the increment ranges follow from dt_s
  static const char* dth[3] = {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad"};
  static const char* dv[3] = {"dv_x_mps", "dv_y_mps", "dv_z_mps"};
  for (int i = 0; i < 3; ++i) f(dth[i], s.dtheta_b_rad[i], angle_increment(s.dt_s));
  for (int i = 0; i < 3; ++i) f(dv[i], s.dv_b_mps[i], velocity_increment(s.dt_s));
  return f.msg;
}

std::optional<std::string> check(const NavSample& s) {
  First f;
  static const Range kUnit{-1.0 - 1e-3, 1.0 + 1e-3, ""};
  f("t_s", ns_to_s(s.stamp_ns), kTime_s);
  f("lat_rad", s.lat_rad, kLatitude_rad);
  f("lon_rad", s.lon_rad, kLongitude_rad);
  f("h_m", s.h_m, kHeight_m);
  f("vn_mps", s.vel_n_mps.x(), kVelocity_mps);
  f("ve_mps", s.vel_n_mps.y(), kVelocity_mps);
  f("vd_mps", s.vel_n_mps.z(), kVelocity_mps);
  f("qw_an", s.q_an.w(), kUnit);
  f("qx_an", s.q_an.x(), kUnit);
  f("qy_an", s.q_an.y(), kUnit);
  f("qz_an", s.q_an.z(), kUnit);
  // Rate and force matter only where flagged valid, but a NaN is never let through.
  const bool rate = (s.validity & kNavValidRate) != 0, force = (s.validity & kNavValidForce) != 0;
  static const char* w[3] = {"wx_ia_a_radps", "wy_ia_a_radps", "wz_ia_a_radps"};
  static const char* fa[3] = {"fx_a_mps2", "fy_a_mps2", "fz_a_mps2"};
  for (int i = 0; i < 3; ++i) f(w[i], s.omega_ia_a_radps[i], rate ? kRate_radps : kFinite);
  for (int i = 0; i < 3; ++i) f(fa[i], s.f_a_mps2[i], force ? kSpecificForce_mps2 : kFinite);
  return f.msg;
}

}  // namespace tadds::core::limits
