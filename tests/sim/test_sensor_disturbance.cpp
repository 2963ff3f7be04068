// Sensor-level disturbance: on the SIMU's outputs only (the truth does not move), with the
// spectrum the scenario gives (tones at their amplitude, bands flat with their rms, nothing
// outside), read from and written to scenario files with errors that name the key.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

using namespace tadds;
using namespace tadds::sim;

namespace {

constexpr double kPi = units::kPi;

/// The default scenario's first straight leg; ideal sensors apart from the disturbance given.
Scenario short_flight(const SensorDisturbance& d) {
  Scenario sc = default_scenario();
  sc.flight.segments.resize(1);
  sc.simu[0].sensors.disturbance = d;
  return sc;
}

/// The disturbance alone, as a rate (gyro) or specific force (accel) per sample: (measured with
/// it − measured without it) / dt, same seed, so every other error cancels exactly.
std::vector<double> disturbance_of(const SimResult& with, const SimResult& without, bool gyro, int axis) {
  std::vector<double> x;
  const auto& a = with.simu[0].imu;
  const auto& b = without.simu[0].imu;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d =
        gyro ? a[k].dtheta_b_rad[axis] - b[k].dtheta_b_rad[axis] : a[k].dv_b_mps[axis] - b[k].dv_b_mps[axis];
    x.push_back(d / a[k].dt_s);
  }
  return x;
}

/// Power of `x` (sampled at fs) in [lo, hi] Hz, by the DFT of the Hann-windowed record (Parseval:
/// the sum over the band of |X_k|², divided by the window's mean square, so that a sinusoid of
/// amplitude A has power A²/2). The window keeps the leakage of a finite record out of the
/// neighbouring bands (the record's edges, not the signal, would put power there).
double band_power(const std::vector<double>& x, double fs, double lo, double hi) {
  const std::size_t n = x.size();
  std::vector<double> w(n);
  double w2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n));
    w2 += w[i] * w[i] / static_cast<double>(n);
  }
  double p = 0.0;
  for (std::size_t k = 1; k < n / 2; ++k) {
    const double f = fs * static_cast<double>(k) / static_cast<double>(n);
    if (f < lo || f > hi) continue;
    std::complex<double> s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      s += w[i] * x[i] * std::polar(1.0, -2.0 * kPi * static_cast<double>(k * i) / static_cast<double>(n));
    p += 2.0 * std::norm(s) / (static_cast<double>(n * n) * w2);
  }
  return p;
}

double rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

}  // namespace

TEST(SensorDisturbance, LeavesTheTruthAndTheIdealIncrementsUnchanged) {
  SensorDisturbance d;
  d.gyro.tones.push_back({30.0, Vec3(units::deg(0.5), units::deg(0.2), 0.0)});
  d.accel.bands.push_back({8.0, 25.0, Vec3(0.3, 0.3, 0.6)});
  SimOptions opt;
  opt.imu_ideal = true;
  const SimResult a = simulate(short_flight(d), 4, opt), b = simulate(short_flight({}), 4, opt);
  ASSERT_EQ(a.simu[0].truth.size(), b.simu[0].truth.size());
  for (std::size_t k = 0; k < a.simu[0].truth.size(); k += 7) {
    EXPECT_EQ(a.simu[0].truth[k].q_bn.coeffs(), b.simu[0].truth[k].q_bn.coeffs());
    EXPECT_EQ(a.simu[0].truth[k].zeta_rad, b.simu[0].truth[k].zeta_rad);
    EXPECT_EQ(a.simu[0].truth[k].vel_n_mps, b.simu[0].truth[k].vel_n_mps);
    EXPECT_EQ(a.simu[0].imu_ideal[k].dtheta_b_rad, b.simu[0].imu_ideal[k].dtheta_b_rad);
    EXPECT_EQ(a.simu[0].imu_ideal[k].dv_b_mps, b.simu[0].imu_ideal[k].dv_b_mps);
  }
  ASSERT_EQ(a.mins.size(), b.mins.size());
  for (std::size_t k = 0; k < a.mins.size(); k += 11) EXPECT_EQ(a.mins[k].q_an.coeffs(), b.mins[k].q_an.coeffs());
  // and the measured increments do carry it
  EXPECT_GT(rms(disturbance_of(a, b, true, 0)), units::deg(0.3));
}

TEST(SensorDisturbance, HasTheSpectrumTheScenarioGives) {
  SensorDisturbance d;
  const double fs = 200.0, f_tone = 30.0, a_tone = units::deg(0.5);
  d.gyro.tones.push_back({f_tone, Vec3(a_tone, 0.0, 0.0)});
  d.accel.bands.push_back({8.0, 25.0, Vec3(0.0, 0.4, 0.0)});
  const SimResult a = simulate(short_flight(d), 5), b = simulate(short_flight({}), 5);
  ASSERT_EQ(a.simu[0].spec.rate_hz, fs);
  // Each increment is the integral over its interval T: a tone of amplitude A shows as
  // A·sinc(f·T) in increment/T (the interval's mean).
  const double T = 1.0 / fs, sinc = std::sin(kPi * f_tone * T) / (kPi * f_tone * T);
  const auto g = disturbance_of(a, b, true, 0);
  EXPECT_NEAR(std::sqrt(2.0 * band_power(g, fs, f_tone - 0.5, f_tone + 0.5)), a_tone * sinc, 0.01 * a_tone);
  EXPECT_LT(band_power(g, fs, 0.0, f_tone - 0.5) + band_power(g, fs, f_tone + 0.5, fs / 2), 1e-4 * a_tone * a_tone);
  EXPECT_LT(rms(disturbance_of(a, b, true, 1)), 1e-12);  // only the axis given
  // The band: its power (the rms given, less the interval mean's small loss up to 25 Hz) inside
  // 8-25 Hz and nothing outside.
  const auto f = disturbance_of(a, b, false, 1);
  const double inside = band_power(f, fs, 8.0, 25.0),
               outside = band_power(f, fs, 0.0, 7.5) + band_power(f, fs, 25.5, fs / 2);
  EXPECT_NEAR(std::sqrt(inside), 0.4, 0.04);  // 64 lines of random phase: the rms within 10 %
  EXPECT_LT(outside, 1e-3 * inside);
  EXPECT_LT(rms(disturbance_of(a, b, false, 0)), 1e-12);
}

TEST(SensorDisturbance, ScenarioKeysRoundTripAndBadValuesAreNamed) {
  const std::string yaml =
      "truth:\n"
      "  - sensor_id: 1\n"
      "    sensor_disturbance:\n"
      "      gyro:\n"
      "        tones: [{frequency_hz: 30, amplitude_dps: [0.5, 0.2, 0]}]\n"
      "      accel:\n"
      "        bands: [{lo_hz: 8, hi_hz: 25, rms_mps2: [0.3, 0.3, 0.6]}]\n";
  const Scenario s = parse_scenario(yaml, "d.yaml");
  const SensorDisturbance& d = s.simu[0].sensors.disturbance;
  ASSERT_EQ(d.gyro.tones.size(), 1u);
  EXPECT_NEAR(d.gyro.tones[0].amplitude.x(), units::deg(0.5), 1e-15);
  ASSERT_EQ(d.accel.bands.size(), 1u);
  EXPECT_EQ(d.accel.bands[0].hi_hz, 25.0);
  const Scenario back = parse_scenario(scenario_to_yaml(s), "back");
  EXPECT_EQ(back.simu[0].sensors.disturbance.accel.bands[0].rms, d.accel.bands[0].rms);
  EXPECT_NEAR(back.simu[0].sensors.disturbance.gyro.tones[0].amplitude.y(), units::deg(0.2), 1e-15);

  const auto error_of = [](const std::string& y) {
    try {
      parse_scenario(y, "bad.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = error_of(
      "truth:\n  - sensor_id: 1\n    sensor_disturbance:\n      gyro:\n        tones: "
      "[{frequency_hz: 150, amplitude_dps: [1, 1, 1]}]\n");
  EXPECT_NE(e.find("bad.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("truth[0].sensor_disturbance.gyro.tones[0].frequency_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("rate/2 = 100"), std::string::npos) << e;
  e = error_of(
      "truth:\n  - sensor_id: 1\n    sensor_disturbance:\n      accel:\n        bands: "
      "[{lo_hz: 20, hi_hz: 10, rms_mps2: [1, 1, 1]}]\n");
  EXPECT_NE(e.find("hi_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("must be above lo_hz"), std::string::npos) << e;
  e = error_of(
      "truth:\n  - sensor_id: 1\n    sensor_disturbance:\n      accel:\n        bands: "
      "[{lo_hz: 1, hi_hz: 10, rms_mps2: [1e9, 1, 1]}]\n");
  EXPECT_NE(e.find("rms_mps2"), std::string::npos) << e;
  e = error_of("truth:\n  - sensor_id: 1\n    sensor_disturbance:\n      gyro:\n        tonez: []\n");
  EXPECT_NE(e.find("unknown key 'tonez'"), std::string::npos) << e;
}
