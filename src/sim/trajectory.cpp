#include "tadds/sim/trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"

namespace tadds::sim {

namespace {

constexpr double kG0 = units::kG0_mps2;

// Quintic smoothstep S(x) = 6x⁵ − 15x⁴ + 10x³ on [0, 1]: S, S', S'' vanish at both ends except
// S(1) = 1, so ramps built from it are C² at their ends.
struct Smooth {
  double s, d1, d2, integral;  // S, S', S'', ∫_0^x S
};
Smooth smoothstep(double x) {
  const double x2 = x * x, x3 = x2 * x;
  return {x3 * (10.0 + x * (-15.0 + 6.0 * x)), 30.0 * x2 * (1.0 - x) * (1.0 - x),
          60.0 * x * (1.0 - x) * (1.0 - 2.0 * x), x2 * x2 * (2.5 + x * (-3.0 + x))};
}

// Value and two derivatives of a symmetric "ramp up over tr, hold, ramp down over tr" profile of
// height 1 on [0, T], plus its integral from 0.
struct Plateau {
  double v, d1, d2, integral;
};
Plateau plateau(double tau, double T, double tr) {
  if (tau < tr) {
    const Smooth s = smoothstep(tau / tr);
    return {s.s, s.d1 / tr, s.d2 / (tr * tr), tr * s.integral};
  }
  if (tau <= T - tr) return {1.0, 0.0, 0.0, 0.5 * tr + (tau - tr)};
  const Smooth s = smoothstep((T - tau) / tr);
  return {s.s, -s.d1 / tr, s.d2 / (tr * tr), (T - tr) - tr * s.integral};
}

}  // namespace

const char* Segment::type_name(Type t) {
  switch (t) {
    case Type::kStraight:
      return "straight";
    case Type::kTurn:
      return "turn";
    case Type::kClimb:
      return "climb";
    case Type::kSpeed:
      return "speed";
    case Type::kWingRock:
      return "wing_rock";
    case Type::kSWeave:
      return "s_weave";
  }
  return "?";
}

double FlightPlan::duration_s() const {
  double d = 0.0;
  for (const Segment& s : segments) d += s.duration_s;
  return d;
}

void FlightPlan::validate() const {
  auto fail = [](std::size_t i, const Segment& s, const std::string& what) {
    throw Error(fmt::format("flight segment {} ({}): {}", i, Segment::type_name(s.type), what));
  };
  if (segments.empty()) throw Error("flight plan: no segments");
  if (!(start.speed_mps > 0.0)) throw Error(fmt::format("flight start: speed_mps = {} must be > 0", start.speed_mps));
  if (!(std::abs(start.lat_rad) < units::deg(89.0)))
    throw Error("flight start: latitude must be within ±89° (the NED mechanization is singular at the poles)");
  if (!(std::abs(angle_of_attack_rad) < units::deg(20.0))) throw Error("flight: angle_of_attack must be within ±20°");
  double v = start.speed_mps;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s)) fail(i, s, "duration must be finite and > 0");
    switch (s.type) {
      case Segment::Type::kStraight:
        break;
      case Segment::Type::kTurn:
        if (s.turn_rate_radps == 0.0 || !std::isfinite(s.turn_rate_radps)) fail(i, s, "turn_rate must be nonzero");
        if (!(s.roll_s > 0.0) || 2.0 * s.roll_s > s.duration_s + 1e-9)
          fail(i, s, "roll_s must be > 0 and roll-in + roll-out must fit in the segment");
        if (std::atan(v * std::abs(s.turn_rate_radps) / kG0) > units::deg(80.0))
          fail(i, s,
               fmt::format("bank angle {:.1f}° exceeds 80°", units::to_deg(std::atan(v * s.turn_rate_radps / kG0))));
        break;
      case Segment::Type::kClimb:
        if (!(std::abs(s.flight_path_rad) < units::deg(60.0))) fail(i, s, "flight_path must be within ±60°");
        if (!(s.transition_s > 0.0) || 2.0 * s.transition_s > s.duration_s + 1e-9)
          fail(i, s, "transition_s must be > 0 and both transitions must fit in the segment");
        break;
      case Segment::Type::kSpeed:
        if (!(s.speed_mps > 0.0)) fail(i, s, "speed must be > 0");
        v = std::max(v, s.speed_mps);
        break;
      case Segment::Type::kWingRock:
        if (!(s.amplitude_rad > 0.0 && s.amplitude_rad < units::deg(45.0))) fail(i, s, "amplitude must be in (0, 45°)");
        if (!(s.frequency_hz > 0.0)) fail(i, s, "frequency must be > 0");
        if (s.cycles < 2) fail(i, s, "cycles must be >= 2 (one to fade in, one to fade out)");
        break;
      case Segment::Type::kSWeave:
        if (s.turn_rate_radps == 0.0 || !std::isfinite(s.turn_rate_radps)) fail(i, s, "turn_rate must be nonzero");
        if (!(s.period_s > 0.0)) fail(i, s, "period must be > 0");
        if (s.cycles < 1) fail(i, s, "cycles must be >= 1");
        if (std::atan(v * std::abs(s.turn_rate_radps) / kG0) > units::deg(80.0)) fail(i, s, "bank angle exceeds 80°");
        break;
    }
  }
}

FlightPlan c_manoeuvre_plan() {
  FlightPlan p;
  p.start.time_s = 0.0;
  p.start.lat_rad = units::deg(45.0);
  p.start.lon_rad = units::deg(126.0);
  p.start.h_m = 5000.0;
  p.start.heading_rad = 0.0;
  p.start.speed_mps = 200.0;
  p.angle_of_attack_rad = units::deg(3.0);
  Segment straight;
  straight.type = Segment::Type::kStraight;
  straight.duration_s = 10.0;
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_rate_radps = units::deg(3.0);
  turn.roll_s = 3.0;
  turn.duration_s = units::deg(90.0) / turn.turn_rate_radps + turn.roll_s;  // 33 s
  // The middle straight leg climbs gently, so pitch changes too (the paper's Fig. 4 shows roll,
  // pitch and yaw all changing; in a level coordinated turn pitch stays ≈ α).
  Segment climb;
  climb.type = Segment::Type::kClimb;
  climb.flight_path_rad = units::deg(3.0);
  climb.transition_s = 3.0;
  climb.duration_s = 10.0;
  p.segments = {straight, turn, climb, turn, straight};
  return p;
}

// ------------------------------------------------------------------------------------------------

struct Trajectory::Channels {
  double psi, psi_d, psi_dd, psi_ddd;  // heading and its rate (= r), ṙ, r̈
  double v, v_d, v_dd;                 // speed
  double gam, gam_d, gam_dd;           // flight-path angle
  double rock, rock_d, rock_dd;        // extra (uncoordinated) roll
};

Trajectory::Trajectory(const FlightPlan& plan, double position_step_s) : plan_(plan), step_s_(position_step_s) {
  plan_.validate();
  if (!(step_s_ > 0.0 && step_s_ <= 0.1)) throw Error("trajectory: position step must be in (0, 0.1] s");
  start_ns_ = static_cast<TimeNs>(std::llround(plan_.start.time_s * 1e9));
  double t = 0.0, psi = plan_.start.heading_rad, v = plan_.start.speed_mps, gam = 0.0;
  for (const Segment& s : plan_.segments) {
    seg_t0_.push_back(t);
    seg_psi0_.push_back(psi);
    seg_v0_.push_back(v);
    seg_gamma0_.push_back(gam);
    if (t > 0.0) knots_.push_back(t);
    if (s.type == Segment::Type::kTurn) psi += s.turn_rate_radps * (s.duration_s - s.roll_s);
    if (s.type == Segment::Type::kSpeed) v = s.speed_mps;
    t += s.duration_s;
  }
  duration_s_ = t;

  // RK4 on (lat, lon, h)' = position_rate(lat, h, v^n(t)); v^n(t) is closed form.
  const auto n = static_cast<std::size_t>(std::ceil(duration_s_ / step_s_ - 1e-9));
  grid_llh_.resize(n + 1);
  grid_rate_.resize(n + 1);
  auto rate = [this](double tt, const Vec3& y) { return core::position_rate(y.x(), y.z(), velocity_n(tt)); };
  Vec3 y(plan_.start.lat_rad, plan_.start.lon_rad, plan_.start.h_m);
  for (std::size_t k = 0; k <= n; ++k) {
    const double tk = static_cast<double>(k) * step_s_;
    grid_llh_[k] = y;
    grid_rate_[k] = rate(tk, y);
    if (k == n) break;
    const double h = step_s_;
    const Vec3 k1 = grid_rate_[k];
    const Vec3 k2 = rate(tk + 0.5 * h, y + 0.5 * h * k1);
    const Vec3 k3 = rate(tk + 0.5 * h, y + 0.5 * h * k2);
    const Vec3 k4 = rate(tk + h, y + h * k3);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

TimeNs Trajectory::stamp_of(double t_s) const {
  return start_ns_ + static_cast<TimeNs>(std::llround(t_s * 1e9));
}

Trajectory::Channels Trajectory::channels(double t) const {
  // Last segment starting at or before t (segments are few: a linear scan from the end is fine).
  std::size_t i = seg_t0_.size() - 1;
  while (i > 0 && seg_t0_[i] > t) --i;
  const Segment& s = plan_.segments[i];
  const double tau = std::min(std::max(t - seg_t0_[i], 0.0), s.duration_s);
  Channels c{seg_psi0_[i], 0, 0, 0, seg_v0_[i], 0, 0, seg_gamma0_[i], 0, 0, 0, 0, 0};
  switch (s.type) {
    case Segment::Type::kStraight:
      break;
    case Segment::Type::kTurn: {
      const Plateau p = plateau(tau, s.duration_s, s.roll_s);
      const double r = s.turn_rate_radps;
      c.psi += r * p.integral;
      c.psi_d = r * p.v;
      c.psi_dd = r * p.d1;
      c.psi_ddd = r * p.d2;
      break;
    }
    case Segment::Type::kClimb: {
      const Plateau p = plateau(tau, s.duration_s, s.transition_s);
      c.gam += s.flight_path_rad * p.v;
      c.gam_d = s.flight_path_rad * p.d1;
      c.gam_dd = s.flight_path_rad * p.d2;
      break;
    }
    case Segment::Type::kSpeed: {
      const Smooth m = smoothstep(tau / s.duration_s);
      const double dv = s.speed_mps - seg_v0_[i];
      c.v += dv * m.s;
      c.v_d = dv * m.d1 / s.duration_s;
      c.v_dd = dv * m.d2 / (s.duration_s * s.duration_s);
      break;
    }
    case Segment::Type::kWingRock: {
      const double w = 2.0 * units::kPi * s.frequency_hz;
      const Plateau e = plateau(tau, s.duration_s, 1.0 / s.frequency_hz);
      const double sn = std::sin(w * tau), cs = std::cos(w * tau), a = s.amplitude_rad;
      c.rock = a * e.v * sn;
      c.rock_d = a * (e.d1 * sn + e.v * w * cs);
      c.rock_dd = a * (e.d2 * sn + 2.0 * e.d1 * w * cs - e.v * w * w * sn);
      break;
    }
    case Segment::Type::kSWeave: {
      const double w = 2.0 * units::kPi / s.period_s, r = s.turn_rate_radps;
      const double sn = std::sin(w * tau), cs = std::cos(w * tau);
      c.psi += r / w * (2.0 / 3.0 - cs + cs * cs * cs / 3.0);
      c.psi_d = r * sn * sn * sn;
      c.psi_dd = 3.0 * r * w * sn * sn * cs;
      c.psi_ddd = 3.0 * r * w * w * (2.0 * sn * cs * cs - sn * sn * sn);
      break;
    }
  }
  return c;
}

Vec3 Trajectory::velocity_n(double t) const {
  const Channels c = channels(t);
  const double cg = std::cos(c.gam);
  return c.v * Vec3(cg * std::cos(c.psi), cg * std::sin(c.psi), -std::sin(c.gam));
}

void Trajectory::position(double t, double& lat, double& lon, double& h) const {
  // Cubic Hermite on the RK4 grid, with the exact derivative at the grid points.
  const double u = t / step_s_;
  auto k = static_cast<std::size_t>(std::max(0.0, std::floor(u)));
  k = std::min(k, grid_llh_.size() - 2);
  const double x = u - static_cast<double>(k);
  const double x2 = x * x, x3 = x2 * x;
  const double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
  const Vec3 p =
      h00 * grid_llh_[k] + h10 * step_s_ * grid_rate_[k] + h01 * grid_llh_[k + 1] + h11 * step_s_ * grid_rate_[k + 1];
  lat = p.x();
  lon = p.y();
  h = p.z();
}

Trajectory::Kinematics Trajectory::kinematics(double t) const {
  if (t < -1e-6 || t > duration_s_ + 1e-6)
    throw Error(fmt::format("trajectory: time {} s outside the flight [0, {}] s", t, duration_s_));
  t = std::min(std::max(t, 0.0), duration_s_);
  const Channels c = channels(t);
  Kinematics k;

  // Coordinated bank, angle of attack and their derivatives.
  const double u = c.v * c.psi_d / kG0;
  const double ud = (c.v_d * c.psi_d + c.v * c.psi_dd) / kG0;
  const double udd = (c.v_dd * c.psi_d + 2.0 * c.v_d * c.psi_dd + c.v * c.psi_ddd) / kG0;
  const double q = 1.0 + u * u;
  const double phi = std::atan(u) + c.rock;
  const double phi_d = ud / q + c.rock_d;
  const double phi_dd = udd / q - 2.0 * u * ud * ud / (q * q) + c.rock_dd;
  const double sq = std::sqrt(q);
  const double a1 = plan_.angle_of_attack_rad;
  const double al = a1 * sq;
  const double al_d = a1 * u * ud / sq;
  const double al_dd = a1 * ((ud * ud + u * udd) / sq - u * u * ud * ud / (q * sq));

  // Velocity and its derivative.
  const double sp = std::sin(c.psi), cp = std::cos(c.psi), sg = std::sin(c.gam), cg = std::cos(c.gam);
  k.vel_n_mps = c.v * Vec3(cg * cp, cg * sp, -sg);
  k.accel_n_mps2 =
      c.v_d * Vec3(cg * cp, cg * sp, -sg) +
      c.v * Vec3(-sg * c.gam_d * cp - cg * sp * c.psi_d, -sg * c.gam_d * sp + cg * cp * c.psi_d, -cg * c.gam_d);

  // Attitude: C_an = C_wn(φ, γ, ψ) R_y(α), C_wn = Rz(ψ) Ry(γ) Rx(φ).
  const double sf = std::sin(phi), cf = std::cos(phi), sa = std::sin(al), ca = std::cos(al);
  Mat3 c_wn;
  c_wn << cg * cp, sf * sg * cp - cf * sp, cf * sg * cp + sf * sp,  //
      cg * sp, sf * sg * sp + cf * cp, cf * sg * sp - sf * cp,      //
      -sg, sf * cg, cf * cg;
  k.c_an.col(0) = ca * c_wn.col(0) - sa * c_wn.col(2);
  k.c_an.col(1) = c_wn.col(1);
  k.c_an.col(2) = sa * c_wn.col(0) + ca * c_wn.col(2);

  // ω_nw^w from the 3-2-1 Euler rates, and its derivative; then to a: C_wa = R_y(α)ᵀ.
  const Vec3 w_nw(phi_d - c.psi_d * sg, c.gam_d * cf + c.psi_d * sf * cg, -c.gam_d * sf + c.psi_d * cf * cg);
  const Vec3 wd_nw(phi_dd - c.psi_dd * sg - c.psi_d * c.gam_d * cg,
                   c.gam_dd * cf - c.gam_d * phi_d * sf + c.psi_dd * sf * cg + c.psi_d * phi_d * cf * cg -
                       c.psi_d * c.gam_d * sf * sg,
                   -c.gam_dd * sf - c.gam_d * phi_d * cf + c.psi_dd * cf * cg - c.psi_d * phi_d * sf * cg -
                       c.psi_d * c.gam_d * cf * sg);
  auto to_a = [ca, sa](const Vec3& x) { return Vec3(ca * x.x() - sa * x.z(), x.y(), sa * x.x() + ca * x.z()); };
  const Vec3 w_wa(0.0, al_d, 0.0);
  const Vec3 w_nw_a = to_a(w_nw);
  const Vec3 w_na = w_nw_a + w_wa;
  const Vec3 wd_na = to_a(wd_nw) - w_wa.cross(w_nw_a) + Vec3(0.0, al_dd, 0.0);

  // Position and the earth model there (one sin/cos of the latitude for everything).
  position(t, k.lat_rad, k.lon_rad, k.h_m);
  const double h = k.h_m;
  const double sl = std::sin(k.lat_rad), cl = std::cos(k.lat_rad), tl = sl / cl;
  const double e2 = core::wgs84::kE2, s2 = sl * sl;
  const double w2 = 1.0 - e2 * s2, w = std::sqrt(w2);
  const double rn = core::wgs84::kA_m / w, rm = rn * (1.0 - e2) / w2;
  const double drn = rn * e2 * sl * cl / w2, drm = 3.0 * rm * e2 * sl * cl / w2;
  k.rm_h = rm + h;
  k.rn_h = rn + h;
  {  // normal gravity and its partials (earth.hpp: normal_gravity, _dh, _dlat), sharing sin L
    const double ge = core::wgs84::kGammaE_mps2, kk = core::wgs84::kSomiglianaK, a = core::wgs84::kA_m;
    const double fm = 1.0 + core::wgs84::kF + core::wgs84::kM - 2.0 * core::wgs84::kF * s2;
    const double g0 = ge * (1.0 + kk * s2) / w;
    const double dg0 = ge * (kk / w + (1.0 + kk * s2) * 0.5 * e2 / (w2 * w));
    const double hf = 1.0 - 2.0 / a * fm * h + 3.0 / (a * a) * h * h;
    k.gamma_mps2 = g0 * hf;
    k.dgamma_dh = g0 * (-2.0 / a * fm + 6.0 / (a * a) * h);
    k.dgamma_dlat = (dg0 * hf + g0 * 4.0 * core::wgs84::kF * h / a) * 2.0 * sl * cl;
  }
  const Vec3& v = k.vel_n_mps;
  const Vec3& vd = k.accel_n_mps2;
  const double lat_d = v.x() / k.rm_h, h_d = -v.z();
  const double om = core::wgs84::kOmegaIe_radps;
  const Vec3 w_ie(om * cl, 0.0, -om * sl);
  const Vec3 w_en(v.y() / k.rn_h, -v.x() / k.rm_h, -v.y() * tl / k.rn_h);
  const double ia = 1.0 / k.rn_h, ib = 1.0 / k.rm_h;
  const double ia_d = -(drn * lat_d + h_d) * ia * ia, ib_d = -(drm * lat_d + h_d) * ib * ib;
  const Vec3 wd_ie = om * lat_d * Vec3(-sl, 0.0, -cl);
  const Vec3 wd_en(vd.y() * ia + v.y() * ia_d, -vd.x() * ib - v.x() * ib_d,
                   -(vd.y() * tl * ia + v.y() * lat_d / (cl * cl) * ia + v.y() * tl * ia_d));

  const Mat3 c_na = k.c_an.transpose();
  const Vec3 w_in_a = c_na * (w_ie + w_en);
  k.omega_ie_a = c_na * w_ie;
  k.omega_ia_a_radps = w_na + w_in_a;
  k.omega_dot_ia_a_radps2 = wd_na - w_na.cross(w_in_a) + c_na * (wd_ie + wd_en);
  k.f_a_mps2 = c_na * (vd + (2.0 * w_ie + w_en).cross(v) - Vec3(0.0, 0.0, k.gamma_mps2));
  return k;
}

core::NavSample nav_of(const TruthSample& t, std::uint64_t seq) {
  core::NavSample n;
  n.stamp_ns = t.stamp_ns;
  n.seq = seq;
  n.lat_rad = t.lat_rad;
  n.lon_rad = t.lon_rad;
  n.h_m = t.h_m;
  n.vel_n_mps = t.vel_n_mps;
  n.q_an = t.q_bn;
  n.omega_ia_a_radps = t.omega_ib_b_radps;
  n.f_a_mps2 = t.f_b_mps2;
  n.validity = core::kNavValidAll;
  return n;
}

TruthSample Trajectory::truth(const Kinematics& k, double t) const {
  TruthSample s;
  s.stamp_ns = stamp_of(t);
  s.lat_rad = k.lat_rad;
  s.lon_rad = k.lon_rad;
  s.h_m = k.h_m;
  s.vel_n_mps = k.vel_n_mps;
  s.accel_n_mps2 = k.accel_n_mps2;
  s.q_bn = Quat(k.c_an).normalized();
  s.omega_ib_b_radps = k.omega_ia_a_radps;
  s.omega_dot_ib_b_radps2 = k.omega_dot_ia_a_radps2;
  s.f_b_mps2 = k.f_a_mps2;
  return s;
}

TruthSample Trajectory::at(double t_s) const {
  return truth(kinematics(t_s), t_s);
}

core::ImuIncrement Trajectory::increment(double t0, double t1) const {
  // 3-point Gauss-Legendre on each smooth piece of (t0, t1].
  static constexpr std::array<double, 3> x = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static constexpr std::array<double, 3> w = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  core::ImuIncrement inc;
  double a = t0;
  auto it = std::upper_bound(knots_.begin(), knots_.end(), t0);
  while (a < t1) {
    const double b = (it != knots_.end() && *it < t1) ? *it++ : t1;
    for (int i = 0; i < 3; ++i) {
      const Kinematics k = kinematics(0.5 * (a + b) + 0.5 * (b - a) * x[i]);
      inc.dtheta_b_rad += 0.5 * (b - a) * w[i] * k.omega_ia_a_radps;
      inc.dv_b_mps += 0.5 * (b - a) * w[i] * k.f_a_mps2;
    }
    a = b;
  }
  inc.stamp_ns = stamp_of(t1);
  inc.dt_s = t1 - t0;
  return inc;
}

}  // namespace tadds::sim
