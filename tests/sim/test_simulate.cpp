// The SIMU synthesiser and the MINS model: truth consistency (mechanizing error-free SIMU
// increments reproduces the SIMU's own truth), lever-arm and mounting physics, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/mechanization.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/simulate.hpp"

using namespace tadds;
using namespace tadds::sim;
using core::Mat3;
using core::Quat;
using core::Vec3;
using units::deg;

namespace {

struct Worst {
  double att = 0, vel = 0, pos = 0;
};

core::NavState nav_of(const SimuTruthSample& t) {
  core::NavState s;
  s.stamp_ns = t.stamp_ns;
  s.lat_rad = t.lat_rad;
  s.lon_rad = t.lon_rad;
  s.h_m = t.h_m;
  s.vel_n_mps = t.vel_n_mps;
  s.q_bn = t.q_bn;
  return s;
}

double pos_err(double lat, double lon, double h, double lat_t, double lon_t, double h_t) {
  const core::EarthRadii r = core::earth_radii(lat_t);
  return Vec3((lat - lat_t) * (r.rm_m + h_t), (lon - lon_t) * (r.rn_m + h_t) * std::cos(lat_t), h - h_t).norm();
}

// Mechanizes `imu` from the station's initial truth and compares with its truth at every sample.
Worst consistency(const SimuStream& s, const std::vector<core::ImuIncrement>& imu) {
  core::Strapdown ins(nav_of(s.initial));
  Worst w;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const core::NavState& n = ins.update(imu[k]);
    const SimuTruthSample& t = s.truth[k];
    EXPECT_EQ(n.stamp_ns, t.stamp_ns);
    w.att = std::max(w.att, core::quat_to_rotvec(n.q_bn * t.q_bn.conjugate()).norm());
    w.vel = std::max(w.vel, (n.vel_n_mps - t.vel_n_mps).norm());
    w.pos = std::max(w.pos, pos_err(n.lat_rad, n.lon_rad, n.h_m, t.lat_rad, t.lon_rad, t.h_m));
  }
  return w;
}

Scenario two_station_scenario() {
  Scenario sc = default_scenario();
  config::StationSpec b = config::default_station();
  b.sensor_id = 7;
  b.name = "left_tip";
  b.rate_hz = 100.0;
  b.lever_arm_a_m = Vec3(-3.0, -7.5, 0.3);
  b.mounting_rpy_rad = Vec3(deg(180.0), deg(2.0), deg(-90.0));
  b.lever_arm_sigma_a_m = Vec3::Constant(0.05);
  b.mounting_sigma_rad = Vec3::Constant(deg(0.3));
  b.flexure.angular_sigma_rad = Vec3::Constant(units::arcmin(6.0));
  b.flexure.angular_tau_s = Vec3(0.4, 1.0, 2.0);
  b.vibration.angular.resize(1);
  b.vibration.linear.resize(1);
  StationTruth t;
  t.time_offset_s = 0.0037;
  add_station(sc, b, t);
  return sc;
}

}  // namespace

TEST(Simulate, DefaultScenarioShape) {
  const Scenario sc = default_scenario();
  const SimResult r = simulate(sc, 1);
  ASSERT_EQ(r.simu.size(), 1u);
  EXPECT_EQ(r.truth.size(), 9601u);  // 96 s at 100 Hz, both ends
  EXPECT_EQ(r.mins.size(), 9601u);
  EXPECT_TRUE(r.mins_imu.empty());
  const SimuStream& s = r.simu[0];
  EXPECT_EQ(s.imu.size(), 19200u);
  EXPECT_EQ(s.imu_ideal.size(), 19200u);
  EXPECT_EQ(s.truth.size(), 19200u);
  EXPECT_EQ(s.sensor_id, 1u);
  EXPECT_EQ(s.imu.front().stamp_ns, 5'000'000);
  EXPECT_EQ(s.imu.back().stamp_ns, 96'000'000'000);
  EXPECT_DOUBLE_EQ(s.imu[5].dt_s, 0.005);
  EXPECT_EQ(s.imu[5].seq, 5u);
  EXPECT_EQ(s.truth[5].stamp_ns, s.imu[5].stamp_ns);
  EXPECT_EQ(r.mins[3].stamp_ns, 30'000'000);
  // Default mounting misalignment: the paper's roll 0.5°, pitch 1.0°, yaw 1.0°.
  EXPECT_LT((s.zeta_stat_rad - Vec3(deg(0.5), deg(1.0), deg(1.0))).norm(), 1e-15);
  EXPECT_LT((s.truth[100].zeta_stat_rad - s.zeta_stat_rad).norm(), 1e-18);
  // Nominal lever arm and mounting.
  EXPECT_EQ(s.r_a_m, Vec3(-2.0, 4.5, 0.5));
  EXPECT_LT((s.c_ab - Mat3::Identity()).norm(), 1e-15);
}

TEST(Simulate, MinsIsErrorFreeTruthByDefault) {
  Scenario sc = default_scenario();
  sc.mins.imu_output = true;
  const SimResult r = simulate(sc, 3);
  for (std::size_t k = 0; k < r.mins.size(); k += 97) {
    const core::NavSample& n = r.mins[k];
    const TruthSample& t = r.truth[k];
    EXPECT_EQ(n.stamp_ns, t.stamp_ns);
    EXPECT_EQ(n.lat_rad, t.lat_rad);
    EXPECT_EQ(n.h_m, t.h_m);
    EXPECT_EQ(n.vel_n_mps, t.vel_n_mps);
    EXPECT_EQ(n.q_an.coeffs(), t.q_bn.coeffs());
    EXPECT_EQ(n.omega_ia_a_radps, t.omega_ib_b_radps);
    EXPECT_EQ(n.f_a_mps2, t.f_b_mps2);
    EXPECT_EQ(n.validity, core::kNavValidAll);
  }
  // The MINS's own increments navigate like the truth.
  ASSERT_EQ(r.mins_imu.size(), 9600u);
  core::NavState init;
  init.stamp_ns = r.truth[0].stamp_ns;
  init.lat_rad = r.truth[0].lat_rad;
  init.lon_rad = r.truth[0].lon_rad;
  init.h_m = r.truth[0].h_m;
  init.vel_n_mps = r.truth[0].vel_n_mps;
  init.q_bn = r.truth[0].q_bn;
  core::Strapdown ins(init);
  for (const auto& inc : r.mins_imu) ins.update(inc);
  const TruthSample& e = r.truth.back();
  EXPECT_LT(core::quat_to_rotvec(ins.state().q_bn * e.q_bn.conjugate()).norm(), 1e-6);
  EXPECT_LT((ins.state().vel_n_mps - e.vel_n_mps).norm(), 1e-3);
}

TEST(Simulate, MinsErrorsWhenConfigured) {
  Scenario sc = default_scenario();
  sc.simu.clear();
  sc.installation.stations.clear();
  sc.mins.errors.attitude_bias_rad = Vec3(1e-3, -2e-3, 3e-3);
  sc.mins.errors.velocity_noise_mps = 0.1;
  const SimResult r = simulate(sc, 3);
  double sum2 = 0;
  for (std::size_t k = 0; k < r.mins.size(); ++k) {
    const Vec3 phi = core::quat_to_rotvec(r.truth[k].q_bn * r.mins[k].q_an.conjugate());
    EXPECT_LT((phi - sc.mins.errors.attitude_bias_rad).norm(), 1e-12);
    sum2 += (r.mins[k].vel_n_mps - r.truth[k].vel_n_mps).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * r.mins.size())), 0.1, 0.005);
}

TEST(Simulate, SimuTruthConsistency) {
  // Mechanizing error-free SIMU increments reproduces the SIMU's own truth (lever arm,
  // mounting and flexure included) to the order of the mechanization tests.
  const SimResult r = simulate(two_station_scenario(), 11);
  for (const SimuStream& s : r.simu) {
    const Worst w = consistency(s, s.imu_ideal);
    std::printf("SIMU %u (%g Hz): att %.3g rad, vel %.3g m/s, pos %.3g m\n", s.sensor_id, s.spec.rate_hz, w.att, w.vel,
                w.pos);
    EXPECT_LT(w.att, 1e-6);
    EXPECT_LT(w.vel, 1e-3);
    EXPECT_LT(w.pos, 0.1);
  }
  // With the sensor errors the same navigation drifts away: the test sees the errors.
  const Worst noisy = consistency(r.simu[0], r.simu[0].imu);
  EXPECT_GT(noisy.att, 1e-5);
  EXPECT_GT(noisy.vel, 0.01);
}

TEST(Simulate, LeverArmKinematics) {
  // Rigid (no flexure, no vibration, no misalignment): the SIMU moves with the MINS plus ω×r,
  // its attitude is the MINS's (up to the n-frame tilt |r|/R), and its specific force obeys the
  // rigid-body lever-arm equation.
  Scenario sc = default_scenario();
  SimuSpec& s = sc.simu[0];
  s.misalignment_rad.setZero();
  s.misalignment_sigma_rad.setZero();
  s.lever_arm_error_sigma_m.setZero();  // the true lever arm is the nominal one
  s.flexure.angular_sigma_rad.setZero();
  s.flexure.linear_sigma_m.setZero();
  s.vibration = {};
  s.lever_arm_m = Vec3(-3.0, 8.0, 1.0);
  const SimResult r = simulate(sc, 5);
  const Trajectory& traj = *r.trajectory;
  for (std::size_t k = 199; k < r.simu[0].truth.size(); k += 1000) {
    const SimuTruthSample& st = r.simu[0].truth[k];
    const double t = 0.005 * static_cast<double>(k + 1);
    const Trajectory::Kinematics a = traj.kinematics(t);
    const Vec3 w_ea = a.omega_ia_a_radps - a.omega_ie_a;
    const Vec3 v_expect = a.vel_n_mps + a.c_an * w_ea.cross(s.lever_arm_m);
    EXPECT_LT((st.vel_n_mps - v_expect).norm(), 1e-5 * 200.0) << t;  // n-frame tilt ~1.3e-6 rad
    EXPECT_LT(core::quat_to_rotvec(st.q_bn * Quat(a.c_an).conjugate()).norm(), 2e-6) << t;
    const Vec3& w = a.omega_ia_a_radps;
    const Vec3& r_a = s.lever_arm_m;
    // Rigid body in inertial space: f_s = f_m + ω̇×r + ω×(ω×r) − ΔG, with ΔG the difference of
    // gravitation (normal gravity + centrifugal) between the two points, computed here exactly
    // through ECEF at the SIMU's true position.
    const Mat3 c_ne_m = core::dcm_ne(a.lat_rad, a.lon_rad), c_ne_s = core::dcm_ne(st.lat_rad, st.lon_rad);
    const Vec3 dg_e = c_ne_s * Vec3(0, 0, core::normal_gravity(st.lat_rad, st.h_m)) -
                      c_ne_m * Vec3(0, 0, core::normal_gravity(a.lat_rad, a.h_m));
    const Vec3 w_ie = a.omega_ie_a;
    const Vec3 dgrav_a = a.c_an.transpose() * c_ne_m.transpose() * dg_e + w_ie.cross(w_ie.cross(r_a));
    const Vec3 f_rigid = a.f_a_mps2 + a.omega_dot_ia_a_radps2.cross(r_a) + w.cross(w.cross(r_a));
    EXPECT_LT((st.f_b_mps2 - (f_rigid - dgrav_a)).norm(), 1e-10) << t;
    EXPECT_GT(dgrav_a.norm(), 1e-5) << t;  // the gravity gradient over |r| is not negligible
    EXPECT_LT((st.omega_ib_b_radps - w).norm(), 1e-15) << t;
  }
}

TEST(Simulate, MountingMisalignmentDefinition) {
  // docs/ALGORITHM.md: nominal C_ab = (I − [ζ×]) true C_ab; here exactly exp(−[ζ×]).
  const SimResult r = simulate(two_station_scenario(), 2);
  for (const SimuStream& s : r.simu) {
    for (std::size_t k = 0; k < s.truth.size(); k += 1111) {
      const SimuTruthSample& t = s.truth[k];
      const Mat3 c_true = t.q_ab.toRotationMatrix();
      EXPECT_LT((core::rotvec_to_dcm(-t.zeta_rad) * c_true - s.c_ab).norm(), 1e-14);
      EXPECT_LT(((Mat3::Identity() - core::skew(t.zeta_rad)) * c_true - s.c_ab).norm(), t.zeta_rad.squaredNorm());
      EXPECT_LT((t.zeta_rad - (t.zeta_stat_rad + t.zeta_flex_rad + t.zeta_vib_rad)).norm(), 1e-17);
      EXPECT_LT((t.lever_arm_m - (s.r_a_m + t.dlever_stat_m + t.dlever_flex_m + t.dlever_vib_m)).norm(), 1e-15);
      EXPECT_EQ(t.accel_bias_mps2, s.accel_bias_mps2);
      EXPECT_EQ(t.gyro_bias_radps, s.gyro_bias_radps);
    }
  }
  // The second station's nominal mounting is the configured roll/pitch/yaw.
  EXPECT_LT((r.simu[1].c_ab - core::euler_to_dcm(Vec3(deg(180.0), deg(2.0), deg(-90.0))).transpose()).norm(), 1e-15);
}

TEST(Simulate, TruthAtAnyTimeMatchesTheSamples) {
  const SimResult r = simulate(two_station_scenario(), 4);
  const SimuStream& s = r.simu[1];
  for (std::size_t k : {0u, 17u, 4000u, 9598u}) {
    const double t = s.spec.time_offset_s + static_cast<double>(k + 1) / s.spec.rate_hz;
    const SimuTruthSample a = r.simu_truth_at(1, t);
    EXPECT_EQ(a.stamp_ns, s.truth[k].stamp_ns);
    EXPECT_EQ(a.q_bn.coeffs(), s.truth[k].q_bn.coeffs());
    EXPECT_EQ(a.zeta_flex_rad, s.truth[k].zeta_flex_rad);
  }
  const std::vector<SimuTruthSample> at20 = r.simu_truth(1, 20.0);
  EXPECT_EQ(at20.size(), 1920u);
  EXPECT_EQ(r.aircraft_truth(1.0).size(), 97u);
  EXPECT_EQ(r.aircraft_truth_at(12.5).stamp_ns, 12'500'000'000);
  EXPECT_THROW(r.simu_truth_at(2, 1.0), Error);
  EXPECT_THROW(r.simu_truth_at(0, 200.0), Error);
}

namespace {
bool same_bytes(const SimResult& a, const SimResult& b) {
  if (a.simu.size() != b.simu.size() || a.mins.size() != b.mins.size()) return false;
  for (std::size_t i = 0; i < a.simu.size(); ++i) {
    const auto& x = a.simu[i].imu;
    const auto& y = b.simu[i].imu;
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (std::memcmp(x[k].dtheta_b_rad.data(), y[k].dtheta_b_rad.data(), 24) != 0 ||
          std::memcmp(x[k].dv_b_mps.data(), y[k].dv_b_mps.data(), 24) != 0 || x[k].stamp_ns != y[k].stamp_ns)
        return false;
    for (std::size_t k = 0; k < a.simu[i].truth.size(); ++k)
      if (std::memcmp(a.simu[i].truth[k].q_bn.coeffs().data(), b.simu[i].truth[k].q_bn.coeffs().data(), 32) != 0)
        return false;
  }
  for (std::size_t k = 0; k < a.mins.size(); ++k)
    if (std::memcmp(a.mins[k].q_an.coeffs().data(), b.mins[k].q_an.coeffs().data(), 32) != 0) return false;
  return true;
}
}  // namespace

TEST(Simulate, DeterministicOnAnyThreadCount) {
  Scenario sc = two_station_scenario();
  sc.mins.errors.velocity_noise_mps = 0.01;
  const SimResult ref = simulate(sc, 42);
  SimResult t1, t2;
  std::thread a([&] { t1 = simulate(sc, 42); });
  std::thread b([&] { t2 = simulate(sc, 42); });
  a.join();
  b.join();
  EXPECT_TRUE(same_bytes(ref, t1));
  EXPECT_TRUE(same_bytes(ref, t2));
  // Reusing a result's memory gives the same bytes.
  SimResult reused = simulate(sc, 7);
  simulate(sc, 42, reused);
  EXPECT_TRUE(same_bytes(ref, reused));
  // Another seed gives other numbers.
  EXPECT_FALSE(same_bytes(ref, simulate(sc, 43)));
  // Storing less does not change what is stored.
  SimOptions lean;
  lean.simu_truth = false;
  lean.imu_ideal = false;
  const SimResult l = simulate(sc, 42, lean);
  EXPECT_TRUE(l.simu[0].truth.empty());
  EXPECT_TRUE(l.simu[0].imu_ideal.empty());
  for (std::size_t i = 0; i < l.simu.size(); ++i)
    for (std::size_t k = 0; k < l.simu[i].imu.size(); k += 7) {
      ASSERT_EQ(l.simu[i].imu[k].dtheta_b_rad, ref.simu[i].imu[k].dtheta_b_rad);
      ASSERT_EQ(l.simu[i].imu[k].dv_b_mps, ref.simu[i].imu[k].dv_b_mps);
    }
  EXPECT_EQ(l.simu_truth_at(1, 50.0).q_bn.coeffs(), ref.simu_truth_at(1, 50.0).q_bn.coeffs());
}

TEST(Simulate, IndependentStreams) {
  // Adding a station, or MINS errors, does not change another station's data.
  Scenario one = default_scenario();
  Scenario two = two_station_scenario();
  two.mins.errors.attitude_noise_rad = 1e-4;
  const SimResult a = simulate(one, 9), b = simulate(two, 9);
  ASSERT_EQ(a.simu[0].imu.size(), b.simu[0].imu.size());
  for (std::size_t k = 0; k < a.simu[0].imu.size(); k += 101) {
    EXPECT_EQ(a.simu[0].imu[k].dtheta_b_rad, b.simu[0].imu[k].dtheta_b_rad);
    EXPECT_EQ(a.simu[0].imu[k].dv_b_mps, b.simu[0].imu[k].dv_b_mps);
  }
  // Two stations of the same run have different noise.
  EXPECT_NE(b.simu[0].accel_bias_mps2, b.simu[1].accel_bias_mps2);
}

TEST(Simulate, BadScenariosAreErrors) {
  Scenario sc = default_scenario();
  add_station(sc, config::default_station(), {});  // duplicate sensor_id 1
  try {
    simulate(sc, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_id is not unique"), std::string::npos) << e.what();
  }
  sc = default_scenario();
  sc.simu[0].vibration.angular[0].frequency_hz = 80.0;  // above rate/4
  EXPECT_THROW(simulate(sc, 1), Error);
  sc = default_scenario();
  sc.simu[0].rate_hz = -1;
  EXPECT_THROW(simulate(sc, 1), Error);
}

TEST(Simulate, SimuIncrementsAreExactIntegralsOfTheTruth) {
  // imu_ideal[k] against a 32-fold composite 3-point Gauss-Legendre of the truth's own rate and
  // specific force (simu_truth_at), on samples in turns, at a segment boundary and in the climb.
  const SimResult r = simulate(two_station_scenario(), 8);
  for (std::size_t st = 0; st < r.simu.size(); ++st) {
    const SimuStream& s = r.simu[st];
    const double T = 1.0 / s.spec.rate_hz;
    double worst_th = 0, worst_dv = 0;
    for (double t_end : {3.0, 10.0 + 0.5 * T, 20.0, 47.77, 70.0}) {
      const auto k = static_cast<std::size_t>(std::llround((t_end - s.spec.time_offset_s) / T)) - 1;
      const double tb = s.spec.time_offset_s + static_cast<double>(k + 1) * T, ta = tb - T;
      Vec3 th = Vec3::Zero(), dv = Vec3::Zero();
      const double x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834}, w[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
      for (int j = 0; j < 32; ++j) {
        const double a = ta + T * j / 32.0, b = ta + T * (j + 1) / 32.0;
        for (int i = 0; i < 3; ++i) {
          const SimuTruthSample p = r.simu_truth_at(st, 0.5 * (a + b) + 0.5 * (b - a) * x[i]);
          th += 0.5 * (b - a) * w[i] * p.omega_ib_b_radps;
          dv += 0.5 * (b - a) * w[i] * p.f_b_mps2;
        }
      }
      worst_th = std::max(worst_th, (th - s.imu_ideal[k].dtheta_b_rad).norm());
      worst_dv = std::max(worst_dv, (dv - s.imu_ideal[k].dv_b_mps).norm());
    }
    std::printf("SIMU %u increments vs composite quadrature: dtheta %.3g rad, dv %.3g m/s\n", s.sensor_id, worst_th,
                worst_dv);
    // 4-point Lobatto is exact to degree 5; what is left is the degree-6 product of the Hermite
    // pieces (angular vibration × lever-arm acceleration) at 100 Hz: ~6e-10 m/s per sample, five
    // orders below the accelerometer noise per sample (50 µg/√Hz · √T = 4.9e-5 m/s).
    EXPECT_LT(worst_th, 1e-13);
    EXPECT_LT(worst_dv, 1e-9);
  }
}

TEST(Simulate, ScaleFactorAndQuantisation) {
  Scenario sc = default_scenario();
  SensorSpec& e = sc.simu[0].sensors;
  e.accel_bias_mps2 = Vec3::Zero();
  e.gyro_bias_radps = Vec3::Zero();
  e.accel_noise_mps2_rthz = 0.0;
  e.gyro_noise_radps_rthz = 0.0;
  e.gyro_scale_sigma = 500e-6;
  e.accel_scale_sigma = 500e-6;
  const SimResult a = simulate(sc, 12);
  const SimuStream& s = a.simu[0];
  // Without bias and noise the output is (1 + s) times the exact increment, per axis.
  for (std::size_t k = 0; k < s.imu.size(); k += 1001)
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.imu[k].dtheta_b_rad[i], (1.0 + s.gyro_scale[i]) * s.imu_ideal[k].dtheta_b_rad[i], 1e-18);
      EXPECT_NEAR(s.imu[k].dv_b_mps[i], (1.0 + s.accel_scale[i]) * s.imu_ideal[k].dv_b_mps[i], 1e-15);
    }
  EXPECT_GT(s.gyro_scale.norm(), 1e-5);
  // Quantisation: outputs are whole LSBs, and the residual is carried, so the running sums stay
  // within half an LSB of the unquantised ones (the same run without quantisation).
  Scenario q = sc;
  q.simu[0].sensors.gyro_quantum_rad = 1e-6;
  q.simu[0].sensors.accel_quantum_mps = 1e-4;
  const SimResult b = simulate(q, 12);
  Vec3 sum_q = Vec3::Zero(), sum_r = Vec3::Zero(), vq = Vec3::Zero(), vr = Vec3::Zero();
  double worst_th = 0, worst_v = 0;
  for (std::size_t k = 0; k < s.imu.size(); ++k) {
    const Vec3 th = b.simu[0].imu[k].dtheta_b_rad, dv = b.simu[0].imu[k].dv_b_mps;
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(th[i] / 1e-6, std::round(th[i] / 1e-6), 1e-6) << k;
      ASSERT_NEAR(dv[i] / 1e-4, std::round(dv[i] / 1e-4), 1e-6) << k;
    }
    sum_q += th;
    sum_r += s.imu[k].dtheta_b_rad;
    vq += dv;
    vr += s.imu[k].dv_b_mps;
    worst_th = std::max(worst_th, (sum_q - sum_r).cwiseAbs().maxCoeff());
    worst_v = std::max(worst_v, (vq - vr).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst_th, 0.5e-6 * (1 + 1e-6));
  EXPECT_LE(worst_v, 0.5e-4 * (1 + 1e-6));
  EXPECT_GT(worst_th, 0.3e-6);  // it does quantise
}
