// Statistics of the simulated randomness over long (but cheap) runs: normal variates,
// Allan deviation of the sensor noise at τ = 1 s, biases from long averages, and variance and
// correlation time of every Markov process, each within 10 % of its configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tadds/core/markov.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/random.hpp"
#include "tadds/sim/simulate.hpp"

using namespace tadds;
using namespace tadds::sim;
using core::GaussMarkov;
using core::MatN;
using core::Vec3;
using core::VecN;

namespace {

double variance(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// Normalised sample autocorrelation at lag `lag` samples.
double autocorr(const std::vector<double>& x, std::size_t lag) {
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double c0 = 0, c = 0;
  for (std::size_t i = 0; i < x.size(); ++i) c0 += (x[i] - m) * (x[i] - m);
  for (std::size_t i = 0; i + lag < x.size(); ++i) c += (x[i] - m) * (x[i + lag] - m);
  return c / c0;
}

// Lag [s] where the sample autocorrelation first falls to 1/e (linear interpolation).
double corr_time(const std::vector<double>& x, double dt) {
  const double target = std::exp(-1.0);
  double prev = 1.0;
  for (std::size_t lag = 1; lag < x.size() / 10; ++lag) {
    const double r = autocorr(x, lag);
    if (r <= target) return dt * (static_cast<double>(lag) - (target - r) / (prev - r));
    prev = r;
  }
  return NAN;
}

// Overlapping Allan deviation at τ = m·dt of rate samples y.
double allan_dev(const std::vector<double>& y, std::size_t m, double dt) {
  std::vector<double> th(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) th[i + 1] = th[i] + y[i] * dt;
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 * m < th.size(); ++i, ++n) {
    const double d = th[i + 2 * m] - 2.0 * th[i + m] + th[i];
    s += d * d;
  }
  const double tau = static_cast<double>(m) * dt;
  return std::sqrt(s / (2.0 * tau * tau * static_cast<double>(n)));
}

std::vector<double> run_process(const GaussMarkov& gm, double dt, std::size_t n, std::uint64_t seed, int component) {
  Rng rng(seed);
  const GaussMarkov::Discrete d = gm.discretize(dt);
  VecN s = gm.draw_stationary(rng);
  std::vector<double> out(n);
  VecN z(gm.order());
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = s(component);
    for (int i = 0; i < gm.order(); ++i) z(i) = rng.normal();
    s = d.phi * s + d.l * z;
  }
  return out;
}

Scenario straight(double duration_s) {
  Scenario sc = default_scenario();
  Segment s;
  s.type = Segment::Type::kStraight;
  s.duration_s = duration_s;
  sc.flight.segments = {s};
  sc.mins.rate_hz = 1.0;
  return sc;
}

}  // namespace

TEST(SimStatistics, NormalVariates) {
  Rng rng(123);
  const int n = 2'000'000;
  double m1 = 0, m2 = 0, m4 = 0;
  int beyond3 = 0, beyond4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
    beyond3 += std::abs(x) > 3.0;
    beyond4 += std::abs(x) > 4.0;
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / n));
  // P(|x| > 3) = 2.6998e-3, P(|x| > 4) = 6.334e-5 (the tail algorithm beyond r = 3.44 matters here).
  EXPECT_NEAR(beyond3 / double(n), 2.6998e-3, 5.0 * std::sqrt(2.6998e-3 / n));
  EXPECT_NEAR(beyond4 / double(n), 6.334e-5, 5.0 * std::sqrt(6.334e-5 / n));
  // Reproducible from the seed.
  Rng a(77), b(77);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(SimStatistics, MarkovShapesAndConstants) {
  // β τ_c of the critically damped shapes, against the closed forms e^{-x}(1 + x) = 1/e and
  // e^{-x}(1 + x + x²/3) = 1/e (2.1461932, 2.9046300).
  EXPECT_NEAR(GaussMarkov::critically_damped_beta_tau(1), 1.0, 1e-9);
  EXPECT_NEAR(GaussMarkov::critically_damped_beta_tau(2), 2.1461932206205825, 1e-12);
  EXPECT_NEAR(GaussMarkov::critically_damped_beta_tau(3), 2.9046299750299145, 1e-12);
  // docs/ALGORITHM.md: q = 4 β³ σ² for the second-order model.
  const double sigma = units::arcmin(3.0), tau = 0.5, beta = 2.1461932206205825 / tau;
  const GaussMarkov g2 = GaussMarkov::critically_damped(2, sigma, tau);
  EXPECT_NEAR(g2.q(), 4.0 * beta * beta * beta * sigma * sigma, 1e-12 * g2.q());
  EXPECT_NEAR(std::sqrt(g2.p_inf()(0, 0)), sigma, 1e-15);
  EXPECT_NEAR(g2.correlation_time_s(), tau, 1e-9);
  for (double t : {0.1, 0.5, 1.3}) EXPECT_NEAR(g2.autocorrelation(t), std::exp(-beta * t) * (1 + beta * t), 1e-13);
  const GaussMarkov g3 = GaussMarkov::critically_damped(3, 0.01, 1.0);
  const double b3 = 2.9046299750299145;
  for (double t : {0.2, 1.0, 2.5})
    EXPECT_NEAR(g3.autocorrelation(t), std::exp(-b3 * t) * (1 + b3 * t + b3 * b3 * t * t / 3), 1e-12);
  // Resonances: σ is of x (angular) or of ẍ (linear).
  EXPECT_NEAR(std::sqrt(GaussMarkov::resonant2(8.0, 0.1, 1e-4).p_inf()(0, 0)), 1e-4, 1e-18);
  EXPECT_NEAR(std::sqrt(GaussMarkov::resonant3_accel(12.0, 0.1, 0.2).p_inf()(2, 2)), 0.2, 1e-14);
  // The exact discretisation keeps the stationary covariance: Φ P Φᵀ + Q_d = P.
  for (const GaussMarkov& g : {g2, g3, GaussMarkov::resonant3_accel(25.0, 0.05, 0.2)}) {
    const GaussMarkov::Discrete d = g.discretize(0.005);
    const MatN p = g.p_inf();
    const MatN p1 = d.phi * p * d.phi.transpose() + d.l * d.l.transpose();
    for (int i = 0; i < g.order(); ++i)
      for (int j = 0; j < g.order(); ++j) EXPECT_LT(std::abs(p1(i, j) - p(i, j)), 1e-12 * std::sqrt(p(i, i) * p(j, j)));
  }
}

TEST(SimStatistics, MarkovVarianceAndCorrelationTimeOverLongRuns) {
  // Flexure shapes as the simulator configures them: 2nd order 3', 0.5 s; 3rd order 5 mm, 1 s.
  struct Case {
    int order;
    double sigma, tau, duration_s;
  };
  for (const Case& c : {Case{2, units::arcmin(3.0), 0.5, 2500.0}, Case{3, 0.005, 1.0, 5000.0}}) {
    const double dt = 0.01;
    const auto x = run_process(GaussMarkov::critically_damped(c.order, c.sigma, c.tau), dt,
                               static_cast<std::size_t>(c.duration_s / dt), 1000 + c.order, 0);
    const double sd = std::sqrt(variance(x)), tc = corr_time(x, dt);
    std::printf("Markov order %d: sigma %.4g (set %.4g), tau %.4g s (set %.4g s)\n", c.order, sd, c.sigma, tc, c.tau);
    EXPECT_NEAR(sd * sd, c.sigma * c.sigma, 0.1 * c.sigma * c.sigma);
    EXPECT_NEAR(tc, c.tau, 0.1 * c.tau);
  }
  // Vibration modes: variance, and the sample autocorrelation follows the model's.
  const double dt = 0.002;
  const GaussMarkov v2 = GaussMarkov::resonant2(8.0, 0.1, 1e-4);
  const auto x2 = run_process(v2, dt, 300'000, 7, 0);
  EXPECT_NEAR(variance(x2), 1e-8, 0.1e-8);
  const GaussMarkov v3 = GaussMarkov::resonant3_accel(12.0, 0.1, 0.2);
  const auto a3 = run_process(v3, dt, 300'000, 8, 2);
  EXPECT_NEAR(variance(a3), 0.04, 0.004);
  for (std::size_t lag : {10u, 30u, 60u}) {
    EXPECT_NEAR(autocorr(x2, lag), v2.autocorrelation(dt * static_cast<double>(lag)), 0.05) << lag;
  }
}

TEST(SimStatistics, SensorNoiseAllanDeviationAndBias) {
  // 1000 s of straight flight; sensor error = output − exact increment = bias·T + noise.
  Scenario sc = straight(1000.0);
  SimuSpec& s = sc.simu[0];
  s.flexure.angular_sigma_rad.setZero();
  s.flexure.linear_sigma_m.setZero();
  s.vibration = {};
  SimOptions opt;
  opt.simu_truth = false;
  const SimResult r = simulate(sc, 2024, opt);
  const SimuStream& st = r.simu[0];
  const double T = 1.0 / s.rate_hz;
  const std::size_t n = st.imu.size();
  const double L = static_cast<double>(n) * T;
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<double> eg(n), ea(n);
    for (std::size_t k = 0; k < n; ++k) {
      eg[k] = (st.imu[k].dtheta_b_rad[ax] - st.imu_ideal[k].dtheta_b_rad[ax]) / T;
      ea[k] = (st.imu[k].dv_b_mps[ax] - st.imu_ideal[k].dv_b_mps[ax]) / T;
    }
    const double adev_g = allan_dev(eg, static_cast<std::size_t>(s.rate_hz), T);
    const double adev_a = allan_dev(ea, static_cast<std::size_t>(s.rate_hz), T);
    std::printf("axis %d: gyro ADEV(1 s) %.4g deg/h (set %.4g deg/(h rtHz)), accel ADEV(1 s) %.4g ug (set %.4g)\n", ax,
                adev_g / units::kDegPerHour_radps, s.sensors.gyro_noise_radps_rthz / units::kDegPerHour_radps,
                adev_a / units::kMicroG_mps2, s.sensors.accel_noise_mps2_rthz / units::kMicroG_mps2);
    EXPECT_NEAR(adev_g, s.sensors.gyro_noise_radps_rthz, 0.1 * s.sensors.gyro_noise_radps_rthz);
    EXPECT_NEAR(adev_a, s.sensors.accel_noise_mps2_rthz, 0.1 * s.sensors.accel_noise_mps2_rthz);
    // The long average is the bias, within 4 standard errors of white noise over L.
    double mg = 0, ma = 0;
    for (std::size_t k = 0; k < n; ++k) {
      mg += eg[k];
      ma += ea[k];
    }
    mg /= static_cast<double>(n);
    ma /= static_cast<double>(n);
    EXPECT_NEAR(mg, st.gyro_bias_radps[ax], 4.0 * s.sensors.gyro_noise_radps_rthz / std::sqrt(L));
    EXPECT_NEAR(ma, st.accel_bias_mps2[ax], 4.0 * s.sensors.accel_noise_mps2_rthz / std::sqrt(L));
  }
}

TEST(SimStatistics, BiasDrawsHaveTheConfiguredSpread) {
  // Random-constant biases (and misalignment / lever-arm draws) over 300 seeds of a 1 s flight.
  Scenario sc = straight(1.0);
  SimuSpec& s = sc.simu[0];
  s.flexure.angular_sigma_rad.setZero();
  s.flexure.linear_sigma_m.setZero();
  s.vibration = {};
  s.misalignment_rad.setZero();
  s.misalignment_sigma_rad = Vec3::Constant(units::deg(0.2));
  s.lever_arm_error_sigma_m = Vec3::Constant(0.03);
  s.sensors.gyro_scale_sigma = 300e-6;
  double sg = 0, sa = 0, sz = 0, sr = 0, ss = 0;
  const int runs = 300;
  SimResult r;
  for (int i = 0; i < runs; ++i) {
    simulate(sc, 5000 + i, r);
    const SimuStream& st = r.simu[0];
    sg += st.gyro_bias_radps.squaredNorm();
    sa += st.accel_bias_mps2.squaredNorm();
    sz += (st.zeta_stat_rad - s.misalignment_rad).squaredNorm();
    sr += st.dlever_stat_m.squaredNorm();
    ss += st.gyro_scale.squaredNorm();
  }
  const double n = 3.0 * runs;
  EXPECT_NEAR(std::sqrt(sg / n), s.sensors.gyro_bias_sigma_radps, 0.1 * s.sensors.gyro_bias_sigma_radps);
  EXPECT_NEAR(std::sqrt(sa / n), s.sensors.accel_bias_sigma_mps2, 0.1 * s.sensors.accel_bias_sigma_mps2);
  EXPECT_NEAR(std::sqrt(sz / n), units::deg(0.2), 0.1 * units::deg(0.2));
  EXPECT_NEAR(std::sqrt(sr / n), 0.03, 0.003);
  EXPECT_NEAR(std::sqrt(ss / n), 300e-6, 30e-6);
}

TEST(SimStatistics, SimulatedFlexureAndVibrationOverALongRun) {
  // The simulator's own processes (not just the class): a 3000 s flight at a 50 Hz SIMU with
  // flexure (σ = 3', τ = 0.5 s angular; σ = 5 mm, τ = 1 s linear), read back through the truth.
  Scenario sc = straight(3000.0);
  SimuSpec& s = sc.simu[0];
  s.rate_hz = 50.0;
  s.vibration = {};
  s.flexure.angular_sigma_rad = Vec3::Constant(units::arcmin(3.0));
  s.flexure.angular_tau_s = Vec3::Constant(0.5);
  s.flexure.linear_sigma_m = Vec3::Constant(0.005);
  s.flexure.linear_tau_s = Vec3::Constant(1.0);
  SimOptions opt;
  opt.simu_truth = false;
  opt.imu_ideal = false;
  const SimResult r = simulate(sc, 99, opt);
  const std::vector<SimuTruthSample> tr = r.simu_truth(0, 25.0);
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<double> za(tr.size()), rl(tr.size());
    for (std::size_t k = 0; k < tr.size(); ++k) {
      za[k] = tr[k].zeta_flex_rad[ax];
      rl[k] = tr[k].dlever_flex_m[ax];
    }
    const double sa = std::sqrt(variance(za)), ta = corr_time(za, 0.04);
    const double sl = std::sqrt(variance(rl)), tl = corr_time(rl, 0.04);
    std::printf("simulated flexure axis %d: angular %.3f' tau %.3f s, linear %.3f mm tau %.3f s\n", ax,
                units::to_arcmin(sa), ta, sl * 1e3, tl);
    EXPECT_NEAR(sa * sa, std::pow(units::arcmin(3.0), 2), 0.1 * std::pow(units::arcmin(3.0), 2));
    EXPECT_NEAR(ta, 0.5, 0.05);
    EXPECT_NEAR(sl * sl, 0.005 * 0.005, 0.1 * 0.005 * 0.005);
    EXPECT_NEAR(tl, 1.0, 0.1);
  }
}

TEST(SimStatistics, SimulatedVibrationLevels) {
  // The default scenario's angular vibration (96 s is hundreds of correlation times at 8 and 20 Hz).
  const SimResult r = simulate(default_scenario(), 31);
  const SimuSpec& s = r.scenario.simu[0];
  double want_ang = 0;
  for (const VibrationMode& m : s.vibration.angular) want_ang += m.sigma.x() * m.sigma.x();
  // Sum over axes of the sample variances, against 3 × the configured sum over modes.
  double ang = 0;
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<double> z(r.simu[0].truth.size());
    for (std::size_t k = 0; k < z.size(); ++k) z[k] = r.simu[0].truth[k].zeta_vib_rad[ax];
    ang += variance(z);
  }
  EXPECT_NEAR(ang, 3.0 * want_ang, 0.1 * 3.0 * want_ang);
}
