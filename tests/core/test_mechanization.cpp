// Accuracy of the strapdown mechanization on exact increments of closed-form motions
// (the accuracy the simulator and the filter rely on): stationary 1 h at 45°, classic coning, classic sculling.
// The C-manoeuvre case runs on the simulator's trajectory (tests/sim).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference_motion.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"

using namespace tadds;
using namespace tadds::core;
using tadds::testing::NavErrors;
using tadds::testing::RefMotion;
using tadds::testing::run_reference;

namespace {

constexpr double kLat = 45.0 * units::kDegToRad;
constexpr double kLon = 10.0 * units::kDegToRad;

RefMotion stationary(const Vec3& rpy) {
  RefMotion m;
  m.position = [](double, Vec3& p, Vec3& pd, Vec3& pdd) {
    p = Vec3(kLat, kLon, 0.0);
    pd.setZero();
    pdd.setZero();
  };
  const Mat3 c = euler_to_dcm(rpy);
  m.attitude = [c](double, Mat3& c_bn, Vec3& w) {
    c_bn = c;
    w.setZero();
  };
  return m;
}

// Classic coning: the body axis x traces a cone of half-angle alpha at angular rate omega.
RefMotion coning(double alpha, double omega) {
  RefMotion m = stationary(Vec3::Zero());
  const Mat3 c0 = euler_to_dcm(Vec3(0.05, -0.1, 0.7));
  m.attitude = [=](double t, Mat3& c_bn, Vec3& w) {
    const double s = std::sin(0.5 * alpha);
    const Quat q(std::cos(0.5 * alpha), 0.0, s * std::cos(omega * t), s * std::sin(omega * t));
    const Quat qd(0.0, 0.0, -s * omega * std::sin(omega * t), s * omega * std::cos(omega * t));
    c_bn = c0 * q.toRotationMatrix();
    w = 2.0 * (q.conjugate() * qd).vec();
  };
  return m;
}

// Classic sculling: roll oscillation theta*sin(omega t) in phase with an east acceleration
// amp*sin(omega t) (body y is east at zero roll).
RefMotion sculling(double theta, double amp, double omega) {
  RefMotion m;
  const EarthRadii r = earth_radii(kLat);
  const double k = r.rn_m * std::cos(kLat);
  m.position = [=](double t, Vec3& p, Vec3& pd, Vec3& pdd) {
    p = Vec3(kLat, kLon - amp / (omega * omega) * std::sin(omega * t) / k, 0.0);
    pd = Vec3(0.0, -amp / omega * std::cos(omega * t) / k, 0.0);
    pdd = Vec3(0.0, amp * std::sin(omega * t) / k, 0.0);
  };
  m.attitude = [=](double t, Mat3& c_bn, Vec3& w) {
    c_bn = euler_to_dcm(Vec3(theta * std::sin(omega * t), 0.0, 0.0));
    w = Vec3(theta * omega * std::cos(omega * t), 0.0, 0.0);
  };
  return m;
}

}  // namespace

TEST(ReferenceMotion, BodyRateMatchesAttitudeDerivative) {
  // Self-check of the test helper: C_bn' = C_bn [ω_nb^b ×] by central differences.
  for (const RefMotion& m :
       {coning(units::deg(2.0), 2.0 * units::kPi * 2.0), sculling(units::deg(2.0), 5.0, 2.0 * units::kPi * 4.0)}) {
    for (double t : {0.013, 0.31, 0.77}) {
      Mat3 c0, c1, c2;
      Vec3 w, wd;
      const double h = 1e-6;
      m.attitude(t - h, c0, wd);
      m.attitude(t, c1, w);
      m.attitude(t + h, c2, wd);
      const Mat3 dc = (c2 - c0) / (2.0 * h);
      EXPECT_LT((dc - c1 * skew(w)).norm(), 1e-8 * std::max(1.0, w.norm()));
    }
  }
}

TEST(Mechanization, StationaryOneHourAt45Deg) {
  const RefMotion m = stationary(Vec3(0.1, -0.2, 1.0));
  const NavErrors e = run_reference(m, 100.0, 3600.0, {}, 100);
  std::printf("stationary 1 h: att %.3g rad, vel %.3g m/s, pos %.3g m\n", e.att_rad, e.vel_mps, e.pos_m);
  EXPECT_LT(e.pos_m, 1e-3);
  EXPECT_LT(e.vel_mps, 1e-6);
  EXPECT_LT(e.att_rad, 1e-8);
}

TEST(Mechanization, ClassicConing) {
  const double alpha = units::deg(2.0), omega = 2.0 * units::kPi * 2.0, rate = 200.0, dur = 60.0;
  const RefMotion m = coning(alpha, omega);
  const NavErrors e = run_reference(m, rate, dur, {}, 20);
  std::printf("coning 60 s: att %.3g rad, vel %.3g m/s, pos %.3g m\n", e.att_rad, e.vel_mps, e.pos_m);
  EXPECT_LT(e.att_rad, 1e-6);
  // What is left is the truncation of the previous-sample coning term, a drift of
  // Ω sin²α (ΩT)⁴/60 (series of the exact ½Ω sin²α (1 − sin ΩT/ΩT) against the algorithm's
  // sin²α (4 sin²(ΩT/2) sin ΩT)/(12T)); the run must show exactly that, nothing else.
  const double x = omega / rate;
  const double drift = omega * std::pow(std::sin(alpha), 2) * std::pow(x, 4) / 60.0 * dur;
  EXPECT_NEAR(e.att_rad, drift, 0.15 * drift);
  EXPECT_LT(e.vel_mps, 1e-3);
  EXPECT_LT(e.pos_m, 0.1);
  // The same run without the coning term drifts: the test can see what the term is for.
  MechanizationOptions no_coning;
  no_coning.coning = false;
  const NavErrors e0 = run_reference(m, 200.0, 60.0, no_coning, 20);
  EXPECT_GT(e0.att_rad, 100.0 * e.att_rad);
  EXPECT_GT(e0.att_rad, 1e-5);
  std::printf("coning without the coning term: att %.3g rad\n", e0.att_rad);
}

TEST(Mechanization, ClassicSculling) {
  const RefMotion m = sculling(units::deg(2.0), 5.0, 2.0 * units::kPi * 4.0);
  const NavErrors e = run_reference(m, 200.0, 60.0, {}, 20);
  std::printf("sculling 60 s: att %.3g rad, vel %.3g m/s, pos %.3g m\n", e.att_rad, e.vel_mps, e.pos_m);
  EXPECT_LT(e.att_rad, 1e-6);
  EXPECT_LT(e.vel_mps, 1e-3);
  EXPECT_LT(e.pos_m, 0.1);
  MechanizationOptions no_sculling;
  no_sculling.sculling = false;
  const NavErrors e0 = run_reference(m, 200.0, 60.0, no_sculling, 20);
  EXPECT_GT(e0.vel_mps, 100.0 * e.vel_mps);
  EXPECT_GT(e0.vel_mps, 1e-2);
  std::printf("sculling without rotation/sculling terms: vel %.3g m/s\n", e0.vel_mps);
}

TEST(Mechanization, StatelessAndDeterministic) {
  const RefMotion m = coning(units::deg(2.0), 2.0 * units::kPi * 2.0);
  const NavState s0 = tadds::testing::ref_nav(m, 0.0);
  const ImuIncrement a = tadds::testing::ref_increment(m, 0.0, 0.005, 0);
  const ImuIncrement b = tadds::testing::ref_increment(m, 0.005, 0.005, 1);
  const NavState x = mechanize_step(mechanize_step(s0, a, a), a, b);
  const NavState y = mechanize_step(mechanize_step(s0, a, a), a, b);
  EXPECT_EQ(x.q_bn.coeffs(), y.q_bn.coeffs());
  EXPECT_EQ(x.vel_n_mps, y.vel_n_mps);
  EXPECT_EQ(x.lat_rad, y.lat_rad);
  EXPECT_EQ(x.stamp_ns, b.stamp_ns);
  // The wrapper equals the stateless chain.
  Strapdown ins(s0);
  ins.update(a);
  const NavState z = ins.update(b);
  EXPECT_EQ(z.q_bn.coeffs(), x.q_bn.coeffs());
  EXPECT_EQ(z.h_m, x.h_m);
}

TEST(Mechanization, GapDisablesTwoSampleTerms) {
  // A sample that does not follow its predecessor is treated like the first sample.
  const RefMotion m = coning(units::deg(2.0), 2.0 * units::kPi * 2.0);
  const NavState s0 = tadds::testing::ref_nav(m, 0.0);
  const ImuIncrement a = tadds::testing::ref_increment(m, 0.0, 0.005, 0);
  const ImuIncrement far = tadds::testing::ref_increment(m, 0.5, 0.005, 7);
  const NavState with_gap = mechanize_step(s0, a, far);
  const NavState first = mechanize_step(s0, far, far);
  EXPECT_EQ(with_gap.q_bn.coeffs(), first.q_bn.coeffs());
  EXPECT_EQ(with_gap.vel_n_mps, first.vel_n_mps);
}

TEST(Mechanization, BadSamplesAreErrorsNamingTheSample) {
  NavState s;
  ImuIncrement bad;
  bad.seq = 42;
  bad.stamp_ns = 1'500'000'000;
  bad.dt_s = 0.0;
  try {
    mechanize_step(s, bad, bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seq 42"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dt_s"), std::string::npos) << e.what();
  }
  bad.dt_s = 0.01;
  bad.dv_b_mps.x() = std::nan("");
  EXPECT_THROW(mechanize_step(s, bad, bad), Error);
}
