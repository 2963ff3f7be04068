// Vibration-band and motion-band tests of the streaming denoiser, on the flight/sensor simulator's
// SIMU data (OnTheSimulatorsSimuData) and on SIMU-like synthetic data with probe tones
// (synthetic_simu() in tests/denoise/measures/denoise_measures.hpp: tones at chosen frequencies
// give the gain per frequency). bench/denoise_figures.cpp prints the figures of the same measurements.
#include <gtest/gtest.h>

#include <cmath>

#include "denoise_measures.hpp"

using namespace tadds::test;

TEST(SimuBands, VibrationBandPowerFallsAndMotionTonesKeepTheirAmplitude) {
  const SimuLikeBands r = simu_like_bands();
  ASSERT_EQ(r.out_size, r.in_size);
  ASSERT_EQ(r.channels.size(), 6u);
  for (const SimuLikeChannel& ch : r.channels) {
    for (std::size_t k = 0; k < ch.tone_hz.size(); ++k) {
      EXPECT_NEAR(ch.amp_ratio[k], 1.0, 0.01) << "channel " << ch.channel << " tone " << ch.tone_hz[k] << " Hz";
    }
    EXPECT_GT(ch.vib_factor, 1e6) << "channel " << ch.channel;  // measured: 1e8 (gyros), 2.4e11 (accelerometers)
  }
}

// The motion-band measurement on the simulator's data: the default scenario (C-manoeuvre, Table 4
// sensors, flexure, vibration modes at 8/20 Hz angular and 12/25 Hz linear) through the streaming
// denoiser at 200 Hz settings, against the same scenario and seed without vibration
// (simulator_bands() says how gain and vibration are measured).
TEST(SimuBands, OnTheSimulatorsSimuData) {
  const SimulatorBands r = simulator_bands();
  ASSERT_EQ(r.out_size, r.in_size);
  ASSERT_EQ(r.channels.size(), 6u);
  for (const SimulatorChannel& ch : r.channels) {
    const int c = ch.channel;
    const bool gyro = c < 3;
    // Measured (seed 20261216): whole band 0.9983-1.0001; 0-1 Hz within 5.3e-4; vibration reduced
    // 26-28x (gyros, 15-30 Hz) and 166-741x (accelerometers, 10-30 Hz). Above 1.5 Hz (accelerometers)
    // and 5 Hz (gyros) the gain falls (docs/denoise.md): that motion is < 0.7 % of the band's power.
    EXPECT_NEAR(ch.gain_band, 1.0, 0.01) << "channel " << c;
    EXPECT_NEAR(ch.gain_0_1, 1.0, 0.002) << "channel " << c;
    EXPECT_GT(ch.vib, gyro ? 10.0 : 50.0) << "channel " << c;
  }
}

// Gain of a single motion tone (0.01 rad/s, 0.5 m/s^2) over the motion band, on the same vibration and
// noise. The requirement "within 1% up to 5 Hz (accelerometers) / 10 Hz (gyros)" does not hold at the
// paper's levels: db8's transition band starts below the edge Fs/2^(L+1), and with vibration in the
// finest band the universal threshold removes band L+1 (see docs/denoise.md).
TEST(SimuBands, MotionBandGainSweep) {
  // Highest probe frequency up to which docs/denoise.md says amplitude stays within 1% (gyro, accel),
  // per configuration of motion_band_sweep().
  const double within_1pct[4][2] = {{3.0, 1.5}, {7.0, 3.5}, {5.0, 2.5}, {10.0, 5.0}};
  const std::vector<SweepResult> sweep = motion_band_sweep();
  ASSERT_EQ(sweep.size(), 8u);  // four configurations, gyro and accelerometer
  for (const SweepResult& k : sweep) {
    ASSERT_LT(k.config, 4u);
    // The shallower levels keep the motion band but let the 20-25 Hz vibration through (gyros).
    EXPECT_GT(k.vib_factor, k.config == 3 ? 10.0 : 1e6) << k.name;
    for (std::size_t i = 0; i < k.f_hz.size(); ++i) {
      if (k.f_hz[i] <= within_1pct[k.config][k.gyro ? 0 : 1]) {
        EXPECT_NEAR(k.gain[i], 1.0, 0.01) << k.name << " " << k.f_hz[i] << " Hz";
      }
    }
  }
}

// Accuracy against delay: the look-ahead option's output against the exact (full-delay) output.
TEST(SimuBands, LookaheadErrorAgainstDelay) {
  const LookaheadErrors r = lookahead_errors();
  double last_gyro = INFINITY, last_accel = INFINITY;
  for (const LookaheadError& e : r.runs) {
    ASSERT_EQ(e.out_size, r.exact_size) << "look-ahead " << e.look;
    // Longer look-ahead, smaller error (up to rounding once it is negligible).
    EXPECT_LE(e.max_gyro, last_gyro + 1e-12);
    EXPECT_LE(e.max_accel, last_accel + 1e-12);
    last_gyro = e.max_gyro;
    last_accel = e.max_accel;
    if (e.look == 0) {
      EXPECT_GT(e.max_accel, 1e-3);  // a real trade-off, not a no-op
    }
  }
  EXPECT_LT(last_accel, 1e-9);
}
