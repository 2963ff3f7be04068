#pragma once
// Flight trajectory generator: a flight plan (start state + list of segments) becomes a truth that
// can be evaluated at any time, and IMU increments that are exact for that truth.
//
// Kinematics (no wind, no sideslip). The velocity frame w has x along the velocity; its 3-2-1 Euler
// angles are (bank φ, flight-path angle γ, heading ψ). The body frame a is w pitched up by the
// angle of attack α about y:  C_an = C_wn(φ, γ, ψ) · R_y(α).
//   v^n = V [cos γ cos ψ, cos γ sin ψ, −sin γ]
//   coordinated bank  φ = atan(u) + φ_rock,  u = V ψ̇ / g0   (exact for a level turn at g0)
//   α = α_1g · sqrt(1 + u²)                                   (lift ∝ load factor in the turn)
// Each segment shapes the heading rate ψ̇, γ, V or φ_rock with C²-smooth closed-form profiles
// (quintic smoothstep ramps, sin³ weaves), so rates and accelerations are continuous at segment
// boundaries and ψ(t) is available in closed form. Body rate and angular acceleration follow from
// the Euler-angle rates analytically:
//   ω_ia^a = ω_na^a + C_na ω_in^n,   ω̇_ia^a = ω̇_na^a − ω_na^a × (C_na ω_in^n) + C_na ω̇_in^n
//   f^a    = C_na (v̇^n + (2ω_ie^n + ω_en^n) × v^n − g^n)
// Position (lat, lon, h) is the only quantity without a closed form: RK4 on the exact position
// rate at a fixed internal step, cubic Hermite (value + exact derivative) in between.
// IMU increments ∫ω_ib^b dt and ∫f^b dt are Gauss-Legendre integrals of these closed forms,
// split at segment boundaries, i.e. exact to rounding for the truth (not differences of samples).

#include <cstdint>
#include <string>
#include <vector>

#include "tadds/core/types.hpp"

namespace tadds::sim {

using core::Mat3;
using core::Quat;
using core::TimeNs;
using core::Vec3;

/// One flight segment. All fields SI (rad, rad/s, m/s, s); the scenario file carries the units.
struct Segment {
  enum class Type { kStraight, kTurn, kClimb, kSpeed, kWingRock, kSWeave };
  Type type = Type::kStraight;
  double duration_s = 0.0;       ///< all types; for a turn given by heading change: Δψ/|rate| + roll_s
  double turn_rate_radps = 0.0;  ///< turn: held heading rate, + = right (clockwise from above); s_weave: peak
  double roll_s = 0.0;           ///< turn: roll-in time = roll-out time (heading-rate ramp)
  double flight_path_rad = 0.0;  ///< climb: flight-path angle held in the middle (+ up, − descent)
  double transition_s = 0.0;     ///< climb: pull-up time = push-over time
  double speed_mps = 0.0;        ///< speed: speed at the end of the segment
  double amplitude_rad = 0.0;    ///< wing_rock: roll amplitude about the velocity vector
  double frequency_hz = 0.0;     ///< wing_rock: roll oscillation frequency
  double period_s = 0.0;         ///< s_weave: period of one full left-right weave
  int cycles = 0;                ///< wing_rock, s_weave: whole cycles (duration = cycles · period)

  static const char* type_name(Type t);
};

struct FlightStart {
  double time_s = 0.0;  ///< start on the common time base
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;
  double heading_rad = 0.0;  ///< initial heading ψ (true north = 0, east = π/2)
  double speed_mps = 200.0;
};

struct FlightPlan {
  FlightStart start;
  double angle_of_attack_rad = 0.0;  ///< α at 1 g
  std::vector<Segment> segments;

  double duration_s() const;
  /// Throws tadds::Error naming the segment (index and type) when a segment cannot be flown.
  void validate() const;
};

/// The paper's C-manoeuvre at 200 m/s (docs/simulation.md), 45°N 126°E, 5000 m, α = 3°:
/// straight and level 10 s; a 90° coordinated right turn at 3°/s (bank ≈ 47°, roll-in/out 3 s,
/// 10–43 s); a 10 s straight leg with a gentle 3° climb (3 s pull-up, 3 s push-over; pitch
/// changes); a second identical turn (53–86 s); straight and level 10 s. 96 s in all, heading
/// 0° → 180°, roll, pitch and yaw all change.
FlightPlan c_manoeuvre_plan();

/// Truth of a rigid body (the aircraft's MINS frame a, or a SIMU frame b) at one instant.
struct TruthSample {
  TimeNs stamp_ns = 0;
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;
  Vec3 vel_n_mps = Vec3::Zero();         ///< velocity w.r.t. earth, NED
  Vec3 accel_n_mps2 = Vec3::Zero();      ///< d(vel_n)/dt
  Quat q_bn = Quat::Identity();          ///< attitude body -> n
  Vec3 omega_ib_b_radps = Vec3::Zero();  ///< body rate w.r.t. inertial space, in body
  Vec3 omega_dot_ib_b_radps2 = Vec3::Zero();
  Vec3 f_b_mps2 = Vec3::Zero();  ///< specific force, in body
};

/// An error-free navigation solution of the body of `t` (every validity bit set): what a perfect
/// MINS would publish at that instant.
core::NavSample nav_of(const TruthSample& t, std::uint64_t seq = 0);

/// Rate and specific force only (what the increments integrate).
struct RateForce {
  Vec3 omega_ib_b_radps = Vec3::Zero();
  Vec3 f_b_mps2 = Vec3::Zero();
};

class Trajectory {
 public:
  /// Validates the plan and integrates the position; `position_step_s` is the RK4 step.
  explicit Trajectory(const FlightPlan& plan, double position_step_s = 0.02);

  const FlightPlan& plan() const { return plan_; }
  /// Start and end, seconds from the plan's start (the time argument of everything below).
  double duration_s() const { return duration_s_; }
  TimeNs start_ns() const { return start_ns_; }
  /// Stamp of a time `t_s` seconds after the start.
  TimeNs stamp_of(double t_s) const;

  /// Full truth at `t_s` in [0, duration_s()] (clamped within 1 µs, else tadds::Error).
  TruthSample at(double t_s) const;
  /// Exact increments over (t0_s, t1_s]: stamp = stamp_of(t1_s), dt_s = t1_s - t0_s.
  core::ImuIncrement increment(double t0_s, double t1_s) const;
  /// Segment boundaries inside (0, duration): where the third derivatives jump.
  const std::vector<double>& knots_s() const { return knots_; }

  /// Aircraft kinematics at `t_s`, without the quaternion (what the SIMU synthesiser needs at
  /// every quadrature node): position, velocity and its rate, C_an, ω_ia^a and its rate, f^a,
  /// the earth rate in a, and the earth model at the position.
  struct Kinematics {
    double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;
    Vec3 vel_n_mps, accel_n_mps2;
    Mat3 c_an;
    Vec3 omega_ia_a_radps, omega_dot_ia_a_radps2, f_a_mps2;
    Vec3 omega_ie_a;
    double rm_h = 0.0, rn_h = 0.0;  ///< R_M + h, R_N + h
    double gamma_mps2 = 0.0;        ///< normal gravity γ(L, h)
    double dgamma_dlat = 0.0;       ///< ∂γ/∂L [m/s²/rad]
    double dgamma_dh = 0.0;         ///< ∂γ/∂h [1/s²]
  };
  Kinematics kinematics(double t_s) const;
  /// The TruthSample of kinematics(t_s).
  TruthSample truth(const Kinematics& k, double t_s) const;

 private:
  struct Channels;
  Channels channels(double t_s) const;
  Vec3 velocity_n(double t_s) const;
  void position(double t_s, double& lat, double& lon, double& h) const;

  FlightPlan plan_;
  double duration_s_ = 0.0;
  TimeNs start_ns_ = 0;
  std::vector<double> seg_t0_;                          // start time of each segment
  std::vector<double> seg_psi0_, seg_v0_, seg_gamma0_;  // channel values at each start
  std::vector<double> knots_;
  double step_s_ = 0.02;
  std::vector<Vec3> grid_llh_, grid_rate_;  // RK4 grid: (lat, lon, h) and its time derivative
};

}  // namespace tadds::sim
