// VibrationMeter: the variance of angle and velocity above its corner, from the increments: a
// tone's A²/2 through the high-pass's gain, nothing of gravity, a steady turn or a roll-in, little
// of a slow (flexure-like) oscillation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/rotations.hpp"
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

TEST(VibrationMeter, TheProbeSeesAboveItsOwnCornerOnly) {
  // A flexure-like 3 Hz swing of 1′ and a 0.2′ tone at 8 or at 20 Hz: above the 2 Hz corner the
  // swing dominates, above the 5 Hz probe the tone does, at its variance (through the probe's
  // gain), and the mean of 10 samples keeps (sin(Nπf/f_s) / (N sin(πf/f_s)))² of it: 0.57 at
  // 8 Hz, nothing at 20 Hz — what the attitude match's rate choice reads (the swing's share
  // would make 20 Hz read 0.9 above the 2 Hz corner).
  const double dt = 1.0 / kFs, swing = units::arcmin(1.0), tone = units::arcmin(0.2);
  for (const double f : {8.0, 20.0}) {
    VibrationMeter::Config cfg;
    cfg.angle_mean_samples = 10;
    cfg.probe_corner_hz = 5.0;
    VibrationMeter m(cfg);
    const auto angle = [&](double t) {
      return swing * std::sin(2.0 * units::kPi * 3.0 * t) + tone * std::sin(2.0 * units::kPi * f * t);
    };
    for (int k = 0; k < static_cast<int>(20.0 * kFs); ++k) {
      core::ImuIncrement inc;
      inc.dt_s = dt;
      inc.dtheta_b_rad.x() = angle((k + 1) * dt) - angle(k * dt);
      m.push(inc);
    }
    ASSERT_TRUE(m.ready());
    const double want = 0.5 * tone * tone * gain(f, 5.0) + 0.5 * swing * swing * gain(3.0, 5.0);
    EXPECT_NEAR(m.probe_var_rad2().x(), want, 0.05 * want) << f;
    EXPECT_GT(m.angle_var_rad2().x(), 3.0 * m.probe_var_rad2().x()) << f;  // the swing, above 2 Hz
    const double x = units::kPi * f / kFs, keep = std::pow(std::sin(10.0 * x) / (10.0 * std::sin(x)), 2);
    const double ratio = m.probe_mean_var_rad2().x() / m.probe_var_rad2().x();
    EXPECT_NEAR(ratio, (0.5 * tone * tone * gain(f, 5.0) * keep + 0.5 * swing * swing * gain(3.0, 5.0) * 0.93) / want,
                0.05)
        << f;
    EXPECT_EQ(m.probe_var_rad2().y(), 0.0);
    const double above_corner = m.angle_mean_var_rad2().x() / m.angle_var_rad2().x();
    if (f == 20.0) {  // folds at 20 Hz: the probe says so, the 2 Hz corner's ratio does not
      EXPECT_LT(ratio, 4.0 / (units::kPi * units::kPi));
      EXPECT_GT(above_corner, 0.8);
    } else {
      EXPECT_GT(ratio, 4.0 / (units::kPi * units::kPi));
    }
  }
  VibrationMeter::Config none;
  EXPECT_EQ(VibrationMeter(none).probe_var_rad2(), Vec3::Zero());
  VibrationMeter::Config bad;
  bad.probe_corner_hz = 100.0;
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

namespace {

/// Feeds `seconds` of a stationary Gauss-Markov angle on x into a meter with estimate_mode;
/// returns the x modes read every second once ready. With `bandpass` the angle is the process's
/// rate ẋ and the meter reads band-pass modes.
std::vector<VibrationMeter::Mode> modes_of(const core::GaussMarkov& gm, double seconds, std::uint64_t seed,
                                           bool bandpass = false) {
  VibrationMeter::Config cfg;
  cfg.estimate_mode = true;
  cfg.bandpass_modes = bandpass;
  const int component = bandpass ? 1 : 0;
  VibrationMeter m(cfg);
  const core::GaussMarkov::Discrete d = gm.discretize(1.0 / kFs);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  Eigen::VectorXd z(gm.order());
  for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
  Eigen::VectorXd s = gm.stationary_sqrt() * z;
  std::vector<VibrationMeter::Mode> out;
  for (int k = 0; k < static_cast<int>(seconds * kFs); ++k) {
    for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
    const Eigen::VectorXd next = d.phi * s + d.l * z;
    core::ImuIncrement inc;
    inc.dt_s = 1.0 / kFs;
    inc.dtheta_b_rad.x() = next(component) - s(component);
    m.push(inc);
    s = next;
    if (m.ready() && k % 200 == 0) {
      const auto modes = m.angular_modes();
      EXPECT_FALSE(modes[1].valid || modes[2].valid) << "a mode on an axis without signal";
      out.push_back(modes[0]);
    }
  }
  return out;
}

}  // namespace

TEST(VibrationMeter, AResonanceIsReadOffTheAutocorrelationAtItsFrequencyDampingAndSigma) {
  // the regime map's two motion modes (8 Hz, ξ 0.1; 20 Hz, ξ 0.05) and a stiffer, more damped one
  struct Case {
    double f_hz, xi, sigma_arcmin;
  };
  for (const Case c : {Case{8.0, 0.1, 0.2}, Case{20.0, 0.05, 0.1}, Case{12.0, 0.2, 1.0}}) {
    const auto modes = modes_of(core::GaussMarkov::resonant2(c.f_hz, c.xi, units::arcmin(c.sigma_arcmin)), 120.0, 3);
    ASSERT_GT(modes.size(), 100u);
    double f = 0.0, xi = 0.0, sig = 0.0;
    int valid = 0;
    for (const auto& m : modes) {
      if (!m.valid) continue;
      ++valid;
      f += m.frequency_hz;
      xi += m.damping;
      sig += m.sigma_rad;
    }
    ASSERT_EQ(valid, static_cast<int>(modes.size())) << c.f_hz << " Hz: every reading finds the mode";
    // the mean of the readings (each a 5 s exponential mean): the estimator's bias
    EXPECT_NEAR(f / valid, c.f_hz, 0.02 * c.f_hz);
    EXPECT_NEAR(xi / valid, c.xi, 0.2 * c.xi);
    EXPECT_NEAR(units::to_arcmin(sig / valid), c.sigma_arcmin, 0.05 * c.sigma_arcmin);
    // each reading once the 5 s memory is full (from 10 s on): its sampling spread
    double fx = 0.0, xx = 0.0, sx = 0.0;
    for (std::size_t i = 10; i < modes.size(); ++i) {
      fx = std::max(fx, std::abs(modes[i].frequency_hz / c.f_hz - 1.0));
      xx = std::max(xx, std::abs(modes[i].damping / c.xi - 1.0));
      sx = std::max(sx, std::abs(modes[i].sigma_rad / units::arcmin(c.sigma_arcmin) - 1.0));
    }
    // measured with this seed: f 1–3 %, ξ 17–26 %, σ 4–10 %
    EXPECT_LT(fx, 0.05) << c.f_hz << " Hz";
    EXPECT_LT(xx, 0.4) << c.f_hz << " Hz";
    EXPECT_LT(sx, 0.2) << c.f_hz << " Hz";
  }
}

TEST(VibrationMeter, ABandPassModeIsReadAtItsFrequencyDampingAndSigma) {
  // an output disturbance's shape: the rate of a resonance (no power at zero frequency), σ of
  // that rate; the map's sensor band (6.4–9.6 Hz) reads as ~8 Hz, ξ ~0.045
  struct Case {
    double f_hz, xi, sigma_arcmin;
  };
  for (const Case c : {Case{8.0, 0.045, 2.0}, Case{20.0, 0.05, 0.1}, Case{12.0, 0.2, 1.0}}) {
    const double w = 2.0 * units::kPi * c.f_hz;
    const auto modes =
        modes_of(core::GaussMarkov::resonant2(c.f_hz, c.xi, units::arcmin(c.sigma_arcmin) / w), 120.0, 3, true);
    ASSERT_GT(modes.size(), 100u);
    double f = 0.0, xi = 0.0, sig = 0.0;
    for (const auto& m : modes) {
      ASSERT_TRUE(m.valid) << c.f_hz << " Hz: every reading finds the mode";
      EXPECT_TRUE(m.bandpass);
      f += m.frequency_hz;
      xi += m.damping;
      sig += m.sigma_rad;
    }
    const double n = static_cast<double>(modes.size());
    EXPECT_NEAR(f / n, c.f_hz, 0.02 * c.f_hz);
    EXPECT_NEAR(xi / n, c.xi, 0.2 * c.xi);
    EXPECT_NEAR(units::to_arcmin(sig / n), c.sigma_arcmin, 0.05 * c.sigma_arcmin);
  }
}

TEST(VibrationMeter, NoModeInAFlexureOrWithoutEstimateMode) {
  // a critically damped flexure has no oscillation to read a mode off
  const auto flex = modes_of(core::GaussMarkov::critically_damped(2, units::arcmin(3.0), 0.5), 60.0, 5);
  ASSERT_FALSE(flex.empty());
  for (const auto& m : flex) EXPECT_FALSE(m.valid) << m.frequency_hz << " Hz, damping " << m.damping;
  // and without estimate_mode, nothing is read
  const VibrationMeter plain = run({units::arcmin(0.5), 8.0, 0.0, 0.0, 0.0}, 5.0);
  for (const auto& m : plain.angular_modes()) EXPECT_FALSE(m.valid);
}

TEST(VibrationMeter, TheRandomWalkTheIntegrationMakesOfAnOutputDisturbanceIsReadAtItsLevel) {
  // Independent 8 Hz resonances on the x and y gyros (4′) and on the y accelerometer's velocity
  // (5 cm/s), as disturbances of the outputs: integrating their increments as rotations drifts
  // the attitude about z (coning) and the velocity along z (sculling) by a zero-mean random walk.
  // Its level, measured here as Var(drift over 5 s)/5 s on the exact product of the increments'
  // rotations and the rotated velocity increments, is what the meter reads off the data.
  const core::GaussMarkov gm = core::GaussMarkov::resonant2(8.0, 0.1, 1.0);
  const core::GaussMarkov::Discrete d = gm.discretize(1.0 / kFs);
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n01;
  const double sigma[3] = {units::arcmin(4.0), units::arcmin(4.0), 0.05};  // θx, θy [rad], vy [m/s]
  std::vector<Eigen::VectorXd> st;
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd z(gm.order());
    for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
    st.push_back(gm.stationary_sqrt() * z);
  }
  VibrationMeter::Config cfg;
  cfg.estimate_rectification = true;
  cfg.mode_memory_s = 1e4;  // the mean over the whole run
  VibrationMeter m(cfg);
  core::Mat3 E = core::Mat3::Identity();  // the integrated rotation
  Vec3 theta = Vec3::Zero(), v_rot = Vec3::Zero(), v_sum = Vec3::Zero();
  constexpr double kSeg = 5.0, kSeconds = 600.0;
  const int per_seg = static_cast<int>(kSeg * kFs);
  Vec3 cone_start = Vec3::Zero(), scull_start = Vec3::Zero(), cone_var = Vec3::Zero(), scull_var = Vec3::Zero();
  int segments = 0;
  for (int k = 1; k <= static_cast<int>(kSeconds * kFs); ++k) {
    double inc[3];
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd z(gm.order());
      for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
      const Eigen::VectorXd next = d.phi * st[static_cast<std::size_t>(c)] + d.l * z;
      inc[c] = sigma[c] * (next(0) - st[static_cast<std::size_t>(c)](0));
      st[static_cast<std::size_t>(c)] = next;
    }
    core::ImuIncrement s;
    s.dt_s = 1.0 / kFs;
    s.dtheta_b_rad = Vec3(inc[0], inc[1], 0.0);
    s.dv_b_mps = Vec3(0.0, inc[2], 0.0);
    m.push(s);
    // the strapdown velocity update, first order in the increment's rotation, then the attitude
    v_rot += E * (s.dv_b_mps + 0.5 * s.dtheta_b_rad.cross(s.dv_b_mps));
    E = E * core::rotvec_to_dcm(s.dtheta_b_rad);
    theta += s.dtheta_b_rad;
    v_sum += s.dv_b_mps;
    if (k % per_seg == 0) {
      const Vec3 cone = core::dcm_to_rotvec(E) - theta, scull = v_rot - v_sum;
      if (k / per_seg > 1) {  // the first segment holds the meter's start-up
        cone_var += (cone - cone_start).cwiseAbs2();
        scull_var += (scull - scull_start).cwiseAbs2();
        ++segments;
      }
      cone_start = cone;
      scull_start = scull;
    }
  }
  const double cone_q = cone_var.z() / segments / kSeg, scull_q = scull_var.z() / segments / kSeg;
  const Vec3 cone_read = m.coning_psd_rad2ps(), scull_read = m.sculling_psd_m2ps3();
  std::printf("coning q_z: integrated %.3g, read %.3g rad²/s; sculling q_z: integrated %.3g, read %.3g m²/s³\n", cone_q,
              cone_read.z(), scull_q, scull_read.z());
  // 118 segments: the integrated level is known to ±13 % (1σ). Over seeds 41..45 the coning
  // read 0.96–1.05 of it, the sculling 0.79–1.05 (the low-pass's 1 s sees a little less of the
  // products' power than a 5 s segment does)
  EXPECT_NEAR(cone_read.z() / cone_q, 1.0, 0.3);
  EXPECT_NEAR(scull_read.z() / scull_q, 1.0, 0.3);
}
