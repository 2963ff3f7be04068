// Trajectory generator: internal consistency of the truth (finite differences), exactness of the
// increments, the C-manoeuvre's shape, and the mechanization accuracy on it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/mechanization.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/trajectory.hpp"

using namespace tadds;
using namespace tadds::sim;
using core::Mat3;
using core::Vec3;
using units::deg;

namespace {

// Every segment type once, with quick manoeuvres.
FlightPlan all_segments_plan() {
  FlightPlan p = c_manoeuvre_plan();
  p.start.heading_rad = deg(30.0);
  Segment s;
  s.type = Segment::Type::kStraight;
  s.duration_s = 4.0;
  p.segments = {s};
  Segment climb;
  climb.type = Segment::Type::kClimb;
  climb.flight_path_rad = deg(8.0);
  climb.transition_s = 3.0;
  climb.duration_s = 15.0;
  Segment speed;
  speed.type = Segment::Type::kSpeed;
  speed.speed_mps = 240.0;
  speed.duration_s = 8.0;
  Segment rock;
  rock.type = Segment::Type::kWingRock;
  rock.amplitude_rad = deg(10.0);
  rock.frequency_hz = 0.5;
  rock.cycles = 3;
  rock.duration_s = 6.0;
  Segment weave;
  weave.type = Segment::Type::kSWeave;
  weave.turn_rate_radps = deg(4.0);
  weave.period_s = 12.0;
  weave.cycles = 2;
  weave.duration_s = 24.0;
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_rate_radps = deg(-5.0);
  turn.roll_s = 2.0;
  turn.duration_s = 60.0 / 5.0 + 2.0;
  Segment descent = climb;
  descent.flight_path_rad = deg(-5.0);
  p.segments.insert(p.segments.end(), {climb, speed, rock, weave, turn, s, descent, s});
  return p;
}

Vec3 ned_of(const TruthSample& a, const TruthSample& ref) {
  const core::EarthRadii r = core::earth_radii(ref.lat_rad);
  return Vec3((a.lat_rad - ref.lat_rad) * (r.rm_m + ref.h_m),
              (a.lon_rad - ref.lon_rad) * (r.rn_m + ref.h_m) * std::cos(ref.lat_rad), ref.h_m - a.h_m);
}

struct Worst {
  double att = 0, vel = 0, pos = 0;
};

Worst mechanize_against_truth(const Trajectory& traj, double rate_hz) {
  const TruthSample t0 = traj.at(0.0);
  core::NavState init;
  init.stamp_ns = t0.stamp_ns;
  init.lat_rad = t0.lat_rad;
  init.lon_rad = t0.lon_rad;
  init.h_m = t0.h_m;
  init.vel_n_mps = t0.vel_n_mps;
  init.q_bn = t0.q_bn;
  core::Strapdown ins(init);
  const auto n = static_cast<long>(std::floor(traj.duration_s() * rate_hz + 1e-9));
  Worst w;
  for (long k = 1; k <= n; ++k) {
    const double ta = static_cast<double>(k - 1) / rate_hz, tb = static_cast<double>(k) / rate_hz;
    core::ImuIncrement inc = traj.increment(ta, tb);
    inc.seq = static_cast<std::uint64_t>(k);
    const core::NavState& s = ins.update(inc);
    const TruthSample t = traj.at(tb);
    w.att = std::max(w.att, core::quat_to_rotvec(s.q_bn * t.q_bn.conjugate()).norm());
    w.vel = std::max(w.vel, (s.vel_n_mps - t.vel_n_mps).norm());
    TruthSample e = t;
    e.lat_rad = s.lat_rad;
    e.lon_rad = s.lon_rad;
    e.h_m = s.h_m;
    w.pos = std::max(w.pos, ned_of(e, t).norm());
  }
  return w;
}

}  // namespace

TEST(Trajectory, CManoeuvreShape) {
  const Trajectory traj(c_manoeuvre_plan());
  EXPECT_DOUBLE_EQ(traj.duration_s(), 96.0);
  EXPECT_EQ(traj.knots_s(), (std::vector<double>{10.0, 43.0, 53.0, 86.0}));
  EXPECT_GE(traj.duration_s(), 60.0);
  EXPECT_LE(traj.duration_s(), 120.0);
  double roll_min = 1e9, roll_max = -1e9, pitch_min = 1e9, pitch_max = -1e9;
  for (double t = 0.0; t <= 96.0; t += 0.5) {
    const TruthSample s = traj.at(t);
    EXPECT_NEAR(s.vel_n_mps.norm(), 200.0, 1e-9);
    const Vec3 e = core::quat_to_euler(s.q_bn);
    roll_min = std::min(roll_min, e.x());
    roll_max = std::max(roll_max, e.x());
    pitch_min = std::min(pitch_min, e.y());
    pitch_max = std::max(pitch_max, e.y());
    if (t <= 10.0) {
      EXPECT_NEAR(std::atan2(s.vel_n_mps.y(), s.vel_n_mps.x()), 0.0, 1e-12) << t;
    }
  }
  // Bank of a 3°/s coordinated turn at 200 m/s: atan(200 * 0.05236 / 9.80665) = 46.9°.
  EXPECT_NEAR(units::to_deg(roll_max), 46.9, 0.1);
  EXPECT_NEAR(roll_min, 0.0, 1e-12);
  // Pitch = α (3°) in level flight, also in the level turns (α grows with the load factor as
  // 1/cos φ, the bank turns it back by cos φ); the 3° climb of the middle leg adds 3°.
  EXPECT_NEAR(units::to_deg(pitch_min), 3.0, 2e-3);
  EXPECT_NEAR(units::to_deg(pitch_max), 6.0, 2e-3);
  // Heading: 0° straight, 90° after the first turn (43 s), 180° after the second (86 s); it
  // changes already between 10 and 20 s.
  auto heading = [&](double t) { return units::to_deg(core::quat_to_euler(traj.at(t).q_bn).z()); };
  auto track = [&](double t) {
    const Vec3 v = traj.at(t).vel_n_mps;
    return units::to_deg(std::atan2(v.y(), v.x()));
  };
  EXPECT_NEAR(track(48.0), 90.0, 1e-9);
  EXPECT_NEAR(std::abs(track(96.0)), 180.0, 1e-9);
  EXPECT_GT(track(20.0) - track(10.0), 15.0);
  EXPECT_NEAR(heading(48.0), 90.0, 1e-9);
  // Height: level turns, the middle leg climbs 200 m/s * sin 3° * (10 - 3) s.
  EXPECT_NEAR(traj.at(43.0).h_m, 5000.0, 1e-6);
  EXPECT_NEAR(traj.at(96.0).h_m - 5000.0, 200.0 * std::sin(deg(3.0)) * 7.0, 0.1);
}

TEST(Trajectory, TruthIsSelfConsistent) {
  // Velocity = d(position)/dt, accel = d(velocity)/dt, C_bn' = C_bn [ω_nb×], ω̇ = d(ω)/dt and
  // f = C_nb (v̇ + (2ω_ie + ω_en) × v − g), all by central differences on the closed forms.
  for (const FlightPlan& plan : {c_manoeuvre_plan(), all_segments_plan()}) {
    const Trajectory traj(plan);
    for (double t = 0.37; t < traj.duration_s() - 0.01; t += 1.37) {
      const double h = 1e-3, h2 = 1e-4;
      const TruthSample a = traj.at(t - h), s = traj.at(t), b = traj.at(t + h);
      const TruthSample a2 = traj.at(t - h2), b2 = traj.at(t + h2);
      const Vec3 v_fd = (ned_of(b, s) - ned_of(a, s)) / (2 * h);
      EXPECT_LT((v_fd - s.vel_n_mps).norm(), 5e-6) << t;  // rounding of lat/lon differences: ~2e-6
      EXPECT_LT(((b.vel_n_mps - a.vel_n_mps) / (2 * h) - s.accel_n_mps2).norm(), 1e-5) << t;
      EXPECT_LT(((b2.omega_ib_b_radps - a2.omega_ib_b_radps) / (2 * h2) - s.omega_dot_ib_b_radps2).norm(), 1e-7) << t;
      const Mat3 c = s.q_bn.toRotationMatrix();
      const Vec3 w_in = core::omega_ie_n(s.lat_rad) + core::omega_en_n(s.lat_rad, s.h_m, s.vel_n_mps);
      const Vec3 w_nb = s.omega_ib_b_radps - c.transpose() * w_in;
      const Mat3 dc = (b2.q_bn.toRotationMatrix() - a2.q_bn.toRotationMatrix()) / (2 * h2);
      EXPECT_LT((dc - c * core::skew(w_nb)).norm(), 1e-7) << t;  // O(h2²) truncation: 3e-8 in the wing rock
      const Vec3 w_ie = core::omega_ie_n(s.lat_rad);
      const Vec3 f_n =
          s.accel_n_mps2 + (2 * w_ie + (w_in - w_ie)).cross(s.vel_n_mps) - core::gravity_n(s.lat_rad, s.h_m);
      EXPECT_LT((c * s.f_b_mps2 - f_n).norm(), 1e-12) << t;
    }
  }
}

TEST(Trajectory, IncrementsAreExactIntegrals) {
  // Against a 16-fold composite of the same rule, across a segment boundary too.
  const Trajectory traj(all_segments_plan());
  for (double t0 : {0.0, 3.9975, 11.2, 33.3, 41.0, 70.01}) {
    const double t1 = t0 + 0.005;
    const core::ImuIncrement inc = traj.increment(t0, t1);
    core::ImuIncrement ref;
    for (int i = 0; i < 16; ++i) {
      const core::ImuIncrement p = traj.increment(t0 + 0.005 * i / 16.0, t0 + 0.005 * (i + 1) / 16.0);
      ref.dtheta_b_rad += p.dtheta_b_rad;
      ref.dv_b_mps += p.dv_b_mps;
    }
    EXPECT_LT((inc.dtheta_b_rad - ref.dtheta_b_rad).norm(), 1e-16) << t0;
    EXPECT_LT((inc.dv_b_mps - ref.dv_b_mps).norm(), 1e-15) << t0;
    EXPECT_EQ(inc.stamp_ns, traj.stamp_of(t1));
    EXPECT_NEAR(inc.dt_s, 0.005, 1e-13);
  }
}

TEST(Trajectory, MechanizationThroughTheCManoeuvre) {
  // Error-free IMU through the default C-manoeuvre: attitude < 1e-6 rad,
  // velocity < 1e-3 m/s, position < 0.1 m against truth, at both IMU rates.
  const Trajectory traj(c_manoeuvre_plan());
  for (double rate : {100.0, 200.0}) {
    const Worst w = mechanize_against_truth(traj, rate);
    std::printf("C-manoeuvre at %g Hz: att %.3g rad, vel %.3g m/s, pos %.3g m\n", rate, w.att, w.vel, w.pos);
    EXPECT_LT(w.att, 1e-6);
    EXPECT_LT(w.vel, 1e-3);
    EXPECT_LT(w.pos, 0.1);
  }
}

TEST(Trajectory, MechanizationThroughEverySegmentType) {
  const Trajectory traj(all_segments_plan());
  const Worst w = mechanize_against_truth(traj, 200.0);
  std::printf("all segment types at 200 Hz (%g s): att %.3g rad, vel %.3g m/s, pos %.3g m\n", traj.duration_s(), w.att,
              w.vel, w.pos);
  EXPECT_LT(w.att, 1e-6);
  EXPECT_LT(w.vel, 1e-3);
  EXPECT_LT(w.pos, 0.1);
}

TEST(Trajectory, SegmentProfiles) {
  const Trajectory traj(all_segments_plan());
  // climb: 8° held in the middle of 4..19 s; back to level after.
  EXPECT_NEAR(units::to_deg(std::asin(-traj.at(11.5).vel_n_mps.z() / traj.at(11.5).vel_n_mps.norm())), 8.0, 1e-9);
  EXPECT_NEAR(traj.at(19.5).vel_n_mps.z(), 0.0, 1e-12);
  EXPECT_GT(traj.at(19.5).h_m - traj.at(0.0).h_m, 200.0 * 9.0 * std::sin(deg(8.0)));
  // speed: 200 -> 240 m/s over 19..27 s.
  EXPECT_NEAR(traj.at(27.0).vel_n_mps.norm(), 240.0, 1e-9);
  // wing rock: roll oscillates ±10° about the velocity vector (27..33 s) with zero heading rate.
  double roll_max = 0;
  for (double t = 27.0; t < 33.0; t += 0.05)
    roll_max = std::max(roll_max, std::abs(core::quat_to_euler(traj.at(t).q_bn).x()));
  EXPECT_NEAR(units::to_deg(roll_max), 10.0, 0.2);
  // s-weave returns to the heading it started with (30°), the turn changes it by -60°.
  auto track = [&](double t) {
    const Vec3 v = traj.at(t).vel_n_mps;
    return units::to_deg(std::atan2(v.y(), v.x()));
  };
  EXPECT_NEAR(track(57.0), 30.0, 1e-9);
  EXPECT_NEAR(track(traj.duration_s()), -30.0, 1e-9);
}

TEST(Trajectory, BadPlansAreErrorsNamingTheSegment) {
  FlightPlan p = c_manoeuvre_plan();
  p.segments[1].roll_s = 20.0;
  try {
    Trajectory t(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1 (turn)"), std::string::npos) << e.what();
  }
  p = c_manoeuvre_plan();
  p.segments[1].turn_rate_radps = deg(30.0);  // bank 84.6°
  EXPECT_THROW(Trajectory{p}, Error);
  p = c_manoeuvre_plan();
  p.segments.clear();
  EXPECT_THROW(Trajectory{p}, Error);
  const Trajectory t(c_manoeuvre_plan());
  EXPECT_THROW(t.at(97.0), Error);
  EXPECT_NO_THROW(t.at(96.0 + 1e-7));
}
