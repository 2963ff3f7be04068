#pragma once
// Test signals for the denoise tests.

#include <cmath>
#include <random>
#include <vector>

#include "tadds/core/types.hpp"

namespace tadds::test {

/// Six channels of IMU-like increments at fs_hz with content in every band (DC, motion,
/// vibration, white noise), n samples, stamps from t0_ns.
inline std::vector<core::ImuIncrement> imu_like(std::size_t n, double fs_hz, unsigned seed,
                                                core::TimeNs t0_ns = 1'000'000'000) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double dt = 1.0 / fs_hz;
  const auto step_ns = static_cast<core::TimeNs>(std::llround(1e9 / fs_hz));
  std::vector<core::ImuIncrement> v(n);
  const double kPi = 3.14159265358979323846;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    core::ImuIncrement& s = v[i];
    s.stamp_ns = t0_ns + static_cast<core::TimeNs>(i) * step_ns;
    s.dt_s = dt;
    s.seq = 100 + i;
    s.status = (i % 97 == 0) ? 4U : 0U;
    for (int a = 0; a < 3; ++a) {
      const double ph = 0.7 * a;
      const double w = 0.02 * std::sin(2 * kPi * (0.3 + 0.2 * a) * t + ph) + 0.01 * std::sin(2 * kPi * 6.0 * t + ph) +
                       0.004 * std::sin(2 * kPi * (35.0 + 5 * a) * t) + 0.002 * gauss(rng);
      const double f = (a == 2 ? -9.80665 : 0.0) + 1.0 * std::sin(2 * kPi * (0.2 + 0.1 * a) * t + ph) +
                       0.3 * std::sin(2 * kPi * 3.0 * t) + 2.0 * std::sin(2 * kPi * (45.0 + 7 * a) * t + ph) +
                       0.05 * gauss(rng);
      s.dtheta_b_rad[a] = w * dt;
      s.dv_b_mps[a] = f * dt;
    }
  }
  return v;
}

/// One channel of an IMU record: 0-2 gyro x, y, z (dtheta), 3-5 accelerometer x, y, z (dv).
inline std::vector<double> channel(const std::vector<core::ImuIncrement>& v, int c) {
  std::vector<double> x(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) x[i] = c < 3 ? v[i].dtheta_b_rad[c] : v[i].dv_b_mps[c - 3];
  return x;
}

}  // namespace tadds::test

#include <Eigen/Dense>
#include <complex>

namespace tadds::test {

/// Least-squares fit y[n] ~ a cos(2 pi f n) + b sin(2 pi f n) + c over [from, to), f in cycles per
/// sample. Returns A = a - j b, so that y ~ Re(A e^(j 2 pi f n)) + c.
inline std::complex<double> fit_tone(const std::vector<double>& y, double f, std::size_t from, std::size_t to) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  const double kTwoPi = 6.283185307179586476925;
  for (std::size_t n = from; n < to; ++n) {
    const double th = kTwoPi * f * static_cast<double>(n);
    const Eigen::Vector3d phi(std::cos(th), std::sin(th), 1.0);
    m += phi * phi.transpose();
    r += phi * y[n];
  }
  const Eigen::Vector3d p = m.ldlt().solve(r);
  return {p[0], -p[1]};
}

}  // namespace tadds::test
