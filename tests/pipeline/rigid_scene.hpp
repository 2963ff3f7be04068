#pragma once
// Test helper: MINS solutions and SIMU increments of a RIGIDLY mounted SIMU on the C-manoeuvre
// trajectory (sim::Trajectory), with the SIMU's truth. Independent of the project's simulator so
// the pipeline tests control every error source:
//   true mounting C_ab, nominal C̃_ab = exp(−[ζ×]) C_ab, lever arm r (nominal r − δr),
//   SIMU:  ω_ib^b = C_ab ω_ia^a,  f^b = C_ab (f^a + ω̇_ia^a × r + ω_ia^a × (ω_ia^a × r)),
//   increments by 3-point Gauss-Legendre per interval, plus constant biases and white noise.
#include <random>
#include <vector>

#include "tadds/core/earth.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/trajectory.hpp"

namespace tadds::test {

using core::Mat3;
using core::Quat;
using core::Vec3;

struct RigidSceneConfig {
  double imu_hz = 200.0;
  double nav_hz = 100.0;
  double duration_s = 0.0;                                ///< 0: the whole C-manoeuvre (96 s)
  Vec3 mount_rpy_rad = Vec3(0.0, 0.0, units::deg(90.0));  ///< true mounting: euler_to_dcm(rpy) = C_ab
  Vec3 zeta_rad = Vec3(units::deg(0.5), units::deg(1.0), units::deg(1.0));
  Vec3 lever_arm_a_m = Vec3(-2.0, 6.0, 0.5);  ///< true
  Vec3 lever_arm_err_a_m = Vec3(0.05, -0.05, 0.02);
  Vec3 accel_bias_b_mps2 = Vec3::Constant(200.0 * units::kMicroG_mps2);
  Vec3 gyro_bias_b_radps = Vec3::Constant(1.0 * units::kDegPerHour_radps);
  double accel_noise_mps2_rthz = 50.0 * units::kMicroGPerRtHz_mps2rtHz;
  double gyro_noise_radps_rthz = 1.8 * units::kDegPerHourRtHz_radpsrtHz;
  std::uint64_t seed = 1;
};

struct SimuTruth {
  core::TimeNs stamp_ns;
  Quat q_bn;
  Vec3 vel_n_mps;
};

struct RigidScene {
  std::vector<core::NavSample> nav;
  std::vector<core::ImuIncrement> imu;
  std::vector<SimuTruth> truth;  ///< per imu sample, plus one at the first sample's start
  Mat3 C_ab_true;
  Quat q_ab_nominal;
  Vec3 lever_arm_nominal_a_m;
};

inline RigidScene make_rigid_scene(const RigidSceneConfig& c) {
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  const double dur = c.duration_s > 0 ? c.duration_s : traj.duration_s();
  RigidScene s;
  s.C_ab_true = core::euler_to_dcm(c.mount_rpy_rad);
  s.q_ab_nominal = Quat(core::rotvec_to_dcm(-c.zeta_rad) * s.C_ab_true).normalized();
  s.lever_arm_nominal_a_m = c.lever_arm_a_m - c.lever_arm_err_a_m;
  const Vec3 r = c.lever_arm_a_m;
  const auto simu_rates = [&](double t, Vec3& w_b, Vec3& f_b) {
    const sim::TruthSample a = traj.at(t);
    const Vec3 w = a.omega_ib_b_radps;
    w_b = s.C_ab_true * w;
    f_b = s.C_ab_true * (a.f_b_mps2 + a.omega_dot_ib_b_radps2.cross(r) + w.cross(w.cross(r)));
  };
  const auto simu_truth = [&](double t) {
    const sim::TruthSample a = traj.at(t);
    const Mat3 C_an = a.q_bn.toRotationMatrix();
    const Vec3 w_ea = a.omega_ib_b_radps - C_an.transpose() * core::omega_ie_n(a.lat_rad);
    return SimuTruth{a.stamp_ns, Quat(C_an * s.C_ab_true.transpose()).normalized(), a.vel_n_mps + C_an * w_ea.cross(r)};
  };
  const int n_nav = static_cast<int>(dur * c.nav_hz + 1e-9);
  for (int k = 0; k <= n_nav; ++k) {
    const double t = k / c.nav_hz;
    s.nav.push_back(sim::nav_of(traj.at(t), static_cast<std::uint64_t>(k)));
  }
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double T = 1.0 / c.imu_hz;
  const double gl_x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  const double gl_w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const int n_imu = static_cast<int>(dur * c.imu_hz + 1e-9);
  s.truth.push_back(simu_truth(0.0));
  for (int k = 1; k <= n_imu; ++k) {
    const double t0 = (k - 1) * T, t1 = k * T;
    Vec3 dth = Vec3::Zero(), dv = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      Vec3 w, f;
      simu_rates(0.5 * (t0 + t1) + 0.5 * T * gl_x[i], w, f);
      dth += 0.5 * T * gl_w[i] * w;
      dv += 0.5 * T * gl_w[i] * f;
    }
    core::ImuIncrement m;
    m.stamp_ns = traj.stamp_of(t1);
    m.dt_s = T;
    m.seq = static_cast<std::uint64_t>(k);
    m.dtheta_b_rad = dth + c.gyro_bias_b_radps * T;
    m.dv_b_mps = dv + c.accel_bias_b_mps2 * T;
    for (int i = 0; i < 3; ++i) {
      m.dtheta_b_rad(i) += c.gyro_noise_radps_rthz * std::sqrt(T) * g(rng);
      m.dv_b_mps(i) += c.accel_noise_mps2_rthz * std::sqrt(T) * g(rng);
    }
    s.imu.push_back(m);
    s.truth.push_back(simu_truth(t1));
  }
  return s;
}

}  // namespace tadds::test
