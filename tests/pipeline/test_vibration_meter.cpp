// VibrationMeter: the variance of angle and velocity above its corner, from the increments: a
// tone's A²/2 through the high-pass's gain, nothing of gravity, a steady turn or a roll-in, little
// of a slow (flexure-like) oscillation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <utility>

#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/units.hpp"
#include "tadds/pipeline/vibration_meter.hpp"

using namespace tadds;
using namespace tadds::pipeline;
using core::Vec3;

namespace {

constexpr double kFs = 200.0;

/// Power gain of the meter's two high-pass sections at f (corner fc).
double gain(double f, double fc) {
  const double r4 = std::pow(f / fc, 4.0);
  return (r4 / (1.0 + r4)) * (r4 / (1.0 + r4));
}

struct Signal {
  double angle_amp_rad = 0.0, angle_f_hz = 0.0;  // on x: θ(t) = A sin(2π f t)
  double vel_amp_mps = 0.0, vel_f_hz = 0.0;      // on y: v(t) = B sin(2π f t)
  double turn_radps = 0.0;                       // on z, reached by a 3 s roll-in (a cubic, then a ramp)
};

VibrationMeter run(const Signal& s, double seconds) {
  VibrationMeter m({});
  const double dt = 1.0 / kFs;
  const auto angle = [&](double t) {
    const double ramp = t < 3.0 ? s.turn_radps * t * t * t / 27.0 * (3.0 - 0.5 * t) : s.turn_radps * (t - 1.5);
    return Vec3(s.angle_amp_rad * std::sin(2.0 * units::kPi * s.angle_f_hz * t), 0.0, ramp);
  };
  const auto vel = [&](double t) {
    return Vec3(0.0, s.vel_amp_mps * std::sin(2.0 * units::kPi * s.vel_f_hz * t), -9.80665 * t);
  };
  for (int k = 0; k < static_cast<int>(seconds * kFs); ++k) {
    const double t0 = k * dt, t1 = t0 + dt;
    core::ImuIncrement inc;
    inc.dt_s = dt;
    inc.dtheta_b_rad = angle(t1) - angle(t0);
    inc.dv_b_mps = vel(t1) - vel(t0);
    m.push(inc);
  }
  return m;
}

}  // namespace

TEST(VibrationMeter, AToneAboveTheCornerIsMeasuredAtItsVariance) {
  const double a = units::arcmin(0.5), b = 0.01;
  const VibrationMeter m = run({a, 8.0, b, 4.0, 0.0}, 20.0);
  ASSERT_TRUE(m.ready());
  EXPECT_NEAR(m.angle_var_rad2().x(), 0.5 * a * a * gain(8.0, 2.0), 0.03 * 0.5 * a * a);
  EXPECT_NEAR(m.vel_var_mps2().y(), 0.5 * b * b * gain(4.0, 2.0), 0.03 * 0.5 * b * b);
  EXPECT_LT(m.angle_var_rad2().y(), 1e-20);
  EXPECT_LT(m.vel_var_mps2().x(), 1e-20);
}

TEST(VibrationMeter, GravityATurnAndItsRollInAreNotVibration) {
  // 10 °/s of turn reached by a 3 s roll-in, and 1 g for 40 s: only round-off is left
  const VibrationMeter m = run({0.0, 0.0, 0.0, 0.0, units::deg(10.0)}, 40.0);
  EXPECT_LT(std::sqrt(m.angle_var_rad2().z()), units::arcmin(0.001));
  EXPECT_LT(std::sqrt(m.vel_var_mps2().z()), 1e-5);
}

TEST(VibrationMeter, ASlowOscillationIsMostlyRejected) {
  const double a = units::arcmin(3.0);  // a flexure-sized swing at 0.5 Hz
  const VibrationMeter m = run({a, 0.5, 0.0, 0.0, 0.0}, 30.0);
  EXPECT_LT(m.angle_var_rad2().x(), 1e-3 * 0.5 * a * a);
  EXPECT_NEAR(m.angle_var_rad2().x(), 0.5 * a * a * gain(0.5, 2.0), 0.2 * 0.5 * a * a * gain(0.5, 2.0));
}

TEST(VibrationMeter, NotReadyBeforeItSettlesAndBadConfigurationsAreNamed) {
  EXPECT_FALSE(run({units::arcmin(1.0), 8.0, 0.0, 0.0, 0.0}, 0.9).ready());  // settling
  EXPECT_FALSE(run({units::arcmin(1.0), 8.0, 0.0, 0.0, 0.0}, 1.9).ready());  // 0.9 s of the mean
  EXPECT_TRUE(run({units::arcmin(1.0), 8.0, 0.0, 0.0, 0.0}, 2.1).ready());
  VibrationMeter::Config c;
  c.corner_hz = 150.0;
  try {
    VibrationMeter m(c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("corner_hz"), std::string::npos);
  }
}

TEST(VibrationMeter, WhatItReadsOfAGaussMarkovProcessIsItsVarianceAboveTheCorner) {
  // core::GaussMarkov::variance_above is what the tuning subtracts from the meter's reading for
  // the installation's own flexure and vibration modes: it must be what the meter reads of them.
  struct Case {
    core::GaussMarkov gm;
    int component;  // 0: an angle (on x), 1: a velocity, the rate of a position (on y)
  };
  const Case cases[] = {
      {core::GaussMarkov::critically_damped(2, units::arcmin(3.0), 0.5), 0},  // angular flexure
      {core::GaussMarkov::resonant2(8.0, 0.1, units::arcmin(2.0)), 0},        // an angular mode
      {core::GaussMarkov::critically_damped(3, 0.01, 1.0), 1},                // linear flexure
  };
  for (const Case& c : cases) {
    const core::GaussMarkov::Discrete d = c.gm.discretize(1.0 / kFs);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n01;
    Eigen::VectorXd s = c.gm.stationary_sqrt() * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).head(c.gm.order());
    VibrationMeter m({});
    double sum = 0.0;
    int count = 0;
    for (int k = 0; k < static_cast<int>(600.0 * kFs); ++k) {
      Eigen::VectorXd z(c.gm.order());
      for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
      const Eigen::VectorXd next = d.phi * s + d.l * z;
      core::ImuIncrement inc;
      inc.dt_s = 1.0 / kFs;
      if (c.component == 0) {
        inc.dtheta_b_rad.x() = next(0) - s(0);
      } else {
        inc.dv_b_mps.y() = next(1) - s(1);
      }
      m.push(inc);
      s = next;
      if (m.ready() && k % 200 == 0) {
        sum += c.component == 0 ? m.angle_var_rad2().x() : m.vel_var_mps2().y();
        ++count;
      }
    }
    const double want = c.gm.variance_above(2.0, c.component);
    // the mean of ~600 s of a 5 s exponential mean: a few % of sampling spread
    EXPECT_NEAR(sum / count / want, 1.0, 0.08) << "order " << c.gm.order() << ", component " << c.component;
    EXPECT_LT(want, c.gm.p_inf()(c.component, c.component));
  }
}

TEST(GaussMarkovVarianceAbove, AllOfItFarAboveTheCornerTheFlatPartBelowItRemovedAndBadArgumentsNamed) {
  // A corner far below the process: what the high-pass removes is the flat low end of the
  // spectrum, S(0) ω_c K / π with K = ∫₀^∞ (1 − |H(u)|²) du (u = ω/ω_c) and S(0) = q / a₀².
  double k = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double u = (i + 0.5) * 1e-4, u4 = std::pow(u, 4);
    k += (1.0 - (u4 / (1.0 + u4)) * (u4 / (1.0 + u4))) * 1e-4;
  }
  const core::GaussMarkov mode = core::GaussMarkov::resonant2(8.0, 0.1, units::arcmin(2.0));
  const core::GaussMarkov flex = core::GaussMarkov::critically_damped(2, units::arcmin(3.0), 0.5);
  for (const core::GaussMarkov* gm : {&mode, &flex}) {
    const double a0 = -gm->a()(1, 0), fc = 0.01, wc = 2.0 * units::kPi * fc;
    const double removed = gm->q() / (a0 * a0) * wc * k / units::kPi;
    EXPECT_NEAR((gm->p_inf()(0, 0) - gm->variance_above(fc)) / removed, 1.0, 0.01);
  }
  EXPECT_NEAR(mode.variance_above(0.01, 1) / mode.p_inf()(1, 1), 1.0, 1e-6);  // the rate has no low end
  EXPECT_LT(mode.variance_above(500.0) / mode.p_inf()(0, 0), 1e-6);
  EXPECT_THROW(flex.variance_above(0.0), Error);
  EXPECT_THROW(flex.variance_above(2.0, 2), Error);
}

TEST(VibrationMeter, TheMeanOfAMatchIntervalIsReadAtTheVarianceOfThatMean) {
  // With angle_mean_samples = N the meter also reads the variance of the mean of N consecutive
  // angles (the interval-mean attitude match), which GaussMarkov::variance_above_mean predicts;
  // a mode at the match rate (20 Hz, N = 10 at 200 Hz) all but vanishes from that mean.
  for (const auto& [f_hz, damping] : {std::pair<double, double>{8.0, 0.1}, {20.0, 0.05}}) {
    const core::GaussMarkov gm = core::GaussMarkov::resonant2(f_hz, damping, units::arcmin(2.0));
    const core::GaussMarkov::Discrete d = gm.discretize(1.0 / kFs);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01;
    Eigen::VectorXd s = gm.stationary_sqrt() * Eigen::Vector2d(n01(rng), n01(rng));
    VibrationMeter::Config cfg;
    cfg.angle_mean_samples = 10;
    VibrationMeter m(cfg);
    double point = 0.0, mean = 0.0;
    int count = 0;
    for (int k = 0; k < static_cast<int>(600.0 * kFs); ++k) {
      const Eigen::VectorXd next = d.phi * s + d.l * Eigen::Vector2d(n01(rng), n01(rng));
      core::ImuIncrement inc;
      inc.dt_s = 1.0 / kFs;
      inc.dtheta_b_rad.x() = next(0) - s(0);
      m.push(inc);
      s = next;
      if (m.ready() && k % 200 == 0) {
        point += m.angle_var_rad2().x();
        mean += m.angle_mean_var_rad2().x();
        ++count;
      }
    }
    const double want_point = gm.variance_above(2.0), want_mean = gm.variance_above_mean(2.0, 10, kFs);
    EXPECT_NEAR(point / count / want_point, 1.0, 0.08) << f_hz;
    EXPECT_NEAR(mean / count / want_mean, 1.0, 0.10) << f_hz;
    if (f_hz == 20.0) {
      EXPECT_LT(want_mean, 0.05 * want_point);
    } else {
      EXPECT_GT(want_mean, 0.3 * want_point);
    }
  }
  VibrationMeter::Config bad;
  bad.angle_mean_samples = 0;
  EXPECT_THROW(VibrationMeter{bad}, Error);
  bad.angle_mean_samples = VibrationMeter::kMaxMean + 1;
  EXPECT_THROW(VibrationMeter{bad}, Error);
}

TEST(GaussMarkovVarianceAbove, TheMeanOfNSamplesAgreesWithItsAutocorrelationSum) {
  // Frequency domain (variance_above_mean, a corner far below the mode) against time domain:
  // Var(mean of N) = σ²/N² (N + 2 Σ_{j<N} (N − j) ρ(j/f_s)).
  for (const auto& [f_hz, damping, n] :
       {std::tuple<double, double, int>{8.0, 0.1, 10}, {20.0, 0.05, 10}, {3.0, 0.2, 4}}) {
    const core::GaussMarkov gm = core::GaussMarkov::resonant2(f_hz, damping, 1.0);
    double f = n;
    for (int j = 1; j < n; ++j) f += 2.0 * (n - j) * gm.autocorrelation(j / kFs);
    const double time_domain = f / (static_cast<double>(n) * n);
    EXPECT_NEAR(gm.variance_above_mean(0.01, n, kFs) / time_domain, 1.0, 0.01) << f_hz;
  }
  const core::GaussMarkov gm = core::GaussMarkov::resonant2(8.0, 0.1, 1.0);
  EXPECT_DOUBLE_EQ(gm.variance_above_mean(2.0, 1, kFs), gm.variance_above(2.0));
  EXPECT_THROW(gm.variance_above_mean(2.0, 0, kFs), Error);
  EXPECT_THROW(gm.variance_above_mean(2.0, 10, 0.0), Error);
}
