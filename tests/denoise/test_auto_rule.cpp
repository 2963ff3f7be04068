// The `denoise: auto` rule on synthetic SIMU streams: white noise of the stated density reads as
// ratio 1; a tone above a cascade edge is seen; the same tone inside the passband, and a large
// manoeuvre, are not; too little data decides nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/denoise/auto_rule.hpp"

using namespace tadds;
using namespace tadds::denoise;
using core::Vec3;

namespace {

constexpr double kFs = 200.0;
const Vec3 kGyroN = Vec3::Constant(1.8 * units::kDegToRad / 3600.0);  // 1.8 °/h/√Hz [rad/s/√Hz]
const Vec3 kAccelN = Vec3::Constant(50e-6 * 9.80665);                 // 50 µg/√Hz [m/s²/√Hz]

struct Tone {
  bool gyro = true;
  double f_hz = 0.0, amplitude = 0.0;  // rad/s or m/s²
};

/// n samples at kFs: white noise of the densities above (an increment's noise has variance
/// N² dt, the ARW/VRW convention), 1 g on z, optional tones on x, and a slow manoeuvre.
std::vector<core::ImuIncrement> stream(std::size_t n, const std::vector<Tone>& tones, double turn_radps = 0.0,
                                       unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double dt = 1.0 / kFs;
  std::vector<core::ImuIncrement> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    core::ImuIncrement& s = out[k];
    s.stamp_ns = static_cast<core::TimeNs>(std::llround((t + dt) * 1e9));
    s.dt_s = dt;
    s.seq = k;
    Vec3 w = Vec3(0.0, 0.0, turn_radps * std::sin(0.5 * t)), f(0.0, 0.0, -9.80665 + 3.0 * std::sin(0.3 * t));
    for (const Tone& x : tones) (x.gyro ? w : f).x() += x.amplitude * std::sin(2.0 * units::kPi * x.f_hz * t);
    for (int a = 0; a < 3; ++a) {
      s.dtheta_b_rad[a] = w[a] * dt + kGyroN[a] * std::sqrt(dt) * g(rng);
      s.dv_b_mps[a] = f[a] * dt + kAccelN[a] * std::sqrt(dt) * g(rng);
    }
  }
  return out;
}

CascadeConfig cascade() {
  return CascadeConfig::for_rate(kFs);  // edges 12.5 Hz (gyros), 6.25 Hz (accelerometers)
}

}  // namespace

TEST(DenoiseAutoRule, SensorNoiseAloneReadsAsOneAndStaysOff) {
  // one record's ratio is a χ² estimate over ~220 Hann-windowed bins (relative σ ≈ √(1.5/220) ≈
  // 0.08); the mean over 8 records has σ ≈ 0.03, so ±0.1 is > 3σ, and a wrong convention (a
  // factor 2 in the density) would be off by 0.5 or 1
  Vec3 gyro = Vec3::Zero(), accel = Vec3::Zero();
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const AutoDecision d = decide_denoise(stream(512, {}, 0.0, seed), cascade(), kGyroN, kAccelN);
    ASSERT_TRUE(d.decided);
    EXPECT_FALSE(d.on) << d.describe();
    EXPECT_DOUBLE_EQ(d.gyro_edge_hz, 12.5);
    EXPECT_DOUBLE_EQ(d.accel_edge_hz, 6.25);
    EXPECT_EQ(d.samples, 512u);
    gyro += d.gyro_ratio / 8.0;
    accel += d.accel_ratio / 8.0;
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(gyro[a], 1.0, 0.1) << a;
    EXPECT_NEAR(accel[a], 1.0, 0.1) << a;
  }
}

TEST(DenoiseAutoRule, ATurnAndTheLevelOfGravityAreNotHighBandPower) {
  // 10 °/s of turn rate and 1 g + 0.3 g of slow specific force: far larger than the noise, but
  // below the edges (the series is detrended and windowed before the DFT)
  const AutoDecision d = decide_denoise(stream(512, {}, 10.0 * units::kDegToRad), cascade(), kGyroN, kAccelN);
  EXPECT_FALSE(d.on);
  EXPECT_LT(d.gyro_ratio.maxCoeff(), 1.5);
  EXPECT_LT(d.accel_ratio.maxCoeff(), 1.5);
}

TEST(DenoiseAutoRule, AToneAboveAnEdgeTurnsItOnAndTheSameToneInsideDoesNot) {
  // a gyro tone of 0.05 °/s at 20 Hz (the white noise's rms over 100 Hz is 0.007 °/s)
  const double a = 0.05 * units::kDegToRad;
  const AutoDecision above = decide_denoise(stream(512, {{true, 20.0, a}}), cascade(), kGyroN, kAccelN);
  EXPECT_TRUE(above.on);
  // expected ratio: (a²/2) / (N² fs (1 − 2 f_e/fs)) + 1
  const double expect = 0.5 * a * a / (kGyroN.x() * kGyroN.x() * kFs * (1.0 - 25.0 / kFs)) + 1.0;
  EXPECT_NEAR(above.gyro_ratio.x(), expect, 0.1 * expect);
  EXPECT_NEAR(above.gyro_ratio.y(), 1.0, 0.15);
  const AutoDecision inside = decide_denoise(stream(512, {{true, 8.0, 40.0 * a}}), cascade(), kGyroN, kAccelN);
  EXPECT_FALSE(inside.on) << inside.describe();  // 40× the amplitude, 8 Hz: 4.5 Hz under the edge
  const AutoDecision acc = decide_denoise(stream(512, {{false, 10.0, 0.02}}), cascade(), kGyroN, kAccelN);
  EXPECT_TRUE(acc.on);  // 2 mg at 10 Hz: above the accelerometers' 6.25 Hz edge
  EXPECT_GT(acc.accel_ratio.x(), 4.0);
  EXPECT_LT(acc.gyro_ratio.maxCoeff(), 1.5);
  EXPECT_NE(acc.describe().find("accelerometers (> 6.25 Hz)"), std::string::npos) << acc.describe();
}

TEST(DenoiseAutoRule, TooFewSamplesDecideNothingAndBadRulesAreNamed) {
  const AutoDecision d = decide_denoise(stream(100, {{true, 20.0, 0.1}}), cascade(), kGyroN, kAccelN);
  EXPECT_FALSE(d.decided);
  EXPECT_FALSE(d.on);
  EXPECT_NE(d.describe().find("too few"), std::string::npos);
  AutoRuleConfig r;
  r.on_ratio = 0.5;
  try {
    decide_denoise(stream(512, {}), cascade(), kGyroN, kAccelN, r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("on_ratio"), std::string::npos);
  }
  r = {};
  r.probe_s = 0.0;
  EXPECT_THROW(r.validate(), Error);
}
