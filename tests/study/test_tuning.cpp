// Filter tuning from the scenario: Table 4 into P0/Q, flexure and vibration into Q_F and R.
#include <gtest/gtest.h>

#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/markov.hpp"
#include "tadds/study/tuning.hpp"

using namespace tadds;
using namespace tadds::study;
using pipeline::StateModel;

TEST(Tuning, Table4GoesIntoP0AndQ) {
  const sim::Scenario sc = sim::default_scenario();
  const filter::FilterConfig c = filter_config_for(sc, 0, StateModel::kVAtt21);
  EXPECT_NEAR(c.init_accel_bias_sigma_b_mps2.x(), 200e-6 * 9.80665, 1e-12);
  EXPECT_NEAR(c.init_gyro_bias_sigma_b_radps.y(), units::kDegPerHour_radps, 1e-15);
  EXPECT_NEAR(c.process.accel_mps2_rthz.z(), 50e-6 * 9.80665, 1e-12);
  EXPECT_NEAR(c.process.gyro_radps_rthz.x(), 1.8 * units::kDegPerHour_radps, 1e-15);
  // the paper's initial misalignment (0.5°, 1°, 1°) as the 1σ of ζ_stat
  EXPECT_NEAR(c.init_mount_sigma_b_rad.x(), units::deg(0.5), 1e-12);
  EXPECT_NEAR(c.init_mount_sigma_b_rad.z(), units::deg(1.0), 1e-12);
  EXPECT_NEAR(c.init_flex_sigma_b_rad.y(), units::arcmin(3.0), 1e-12);
  EXPECT_EQ(c.process.gyro_bias_rw_radps_rts, core::Vec3::Zero());  // random constants, as in the paper
}

TEST(Tuning, FlexureModels) {
  const sim::Scenario sc = sim::default_scenario();
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  // Gauss-Markov: τ₁ = 2/β, stationary σ² = Q τ₁ / 2 = the flexure's
  const filter::FilterConfig gm = filter_config_for(sc, 0, StateModel::kVAtt21);
  EXPECT_NEAR(gm.process.flex_tau_s.x(), 2.0 / beta, 1e-4);
  EXPECT_NEAR(gm.process.flex_rw_rad_rts.x() * gm.process.flex_rw_rad_rts.x() * gm.process.flex_tau_s.x() / 2.0,
              sig * sig, 1e-12);
  // random walk (paper eq. 18): the flexure's change over one attitude-update period
  TuningOptions rw;
  rw.flex = FlexModel::kRandomWalk;
  const filter::FilterConfig r = filter_config_for(sc, 0, StateModel::kVAtt21, rw);
  EXPECT_EQ(r.process.flex_tau_s, core::Vec3::Zero());
  const double T = 0.05, rho = std::exp(-beta * T) * (1 + beta * T);
  EXPECT_NEAR(r.process.flex_rw_rad_rts.y(), std::sqrt(2 * sig * sig * (1 - rho) / T),
              1e-5 * r.process.flex_rw_rad_rts.y());
}

TEST(Tuning, WingModelCarriesBothFlexuresAsSecondOrderStates) {
  const sim::Scenario sc = sim::default_scenario();
  const sim::SimuSpec& s = sc.simu[0];
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  for (StateModel m : {StateModel::kVAtt24, StateModel::kVAtt30}) {
    const filter::FilterConfig c = filter_config_for(sc, 0, m);
    EXPECT_NEAR(c.process.flex2_beta_per_s.x(), beta, 1e-4);
    // q = 4β³σ²: the stationary σ of the process is the flexure's
    EXPECT_NEAR(std::pow(c.process.flex2_noise_radps2_rthz.y(), 2) / (4 * std::pow(c.process.flex2_beta_per_s.y(), 3)),
                sig * sig, 1e-12 * sig * sig);
    EXPECT_NEAR(c.init_flex_rate_sigma_b_radps.z(), c.process.flex2_beta_per_s.z() * sig, 1e-15);
    EXPECT_EQ(c.process.flex_tau_s, core::Vec3::Zero());  // the first-order parameters are unused
  }
  // 30 states: r_f with the linear flexure's σ_r and σ_ṙ (3rd order: σ_ṙ = σ_r β₃/√3), and R_v
  // without the flexure's rate (what remains: the vibration modes and the 1 mm/s floor)
  const filter::FilterConfig c21 = filter_config_for(sc, 0, StateModel::kVAtt21);
  const filter::FilterConfig c30 = filter_config_for(sc, 0, StateModel::kVAtt30);
  const double b3 = 2.9046 / s.flexure.linear_tau_s.z();
  const double sr = s.flexure.linear_sigma_m.z(), srd = sr * b3 / std::sqrt(3.0);
  EXPECT_NEAR(c30.init_lever_flex_sigma_a_m.z(), sr, 1e-15);
  EXPECT_NEAR(c30.init_lever_flex_rate_sigma_a_mps.z(), srd, 1e-4 * srd);
  EXPECT_NEAR(c30.process.lever_flex_beta_per_s.z(), srd / sr, 1e-4 * srd / sr);
  const double var21 = std::pow(c21.vel_meas_sigma_a_mps.z(), 2), var30 = std::pow(c30.vel_meas_sigma_a_mps.z(), 2);
  EXPECT_NEAR(var21 - var30, srd * srd, 1e-4 * srd * srd);
  // the other models carry no lever-arm flexure
  EXPECT_EQ(c21.init_lever_flex_sigma_a_m, core::Vec3::Zero());
  EXPECT_EQ(filter_config_for(sc, 0, StateModel::kVAtt24).process.lever_flex_beta_per_s, core::Vec3::Zero());
}

TEST(Tuning, MeasurementNoiseFromFlexureVibrationAndMins) {
  sim::Scenario sc = sim::default_scenario();
  const sim::SimuSpec& s = sc.simu[0];
  const filter::FilterConfig c = filter_config_for(sc, 0, StateModel::kVAtt21);
  // R_v: linear flexure rate (3rd order: var(ẋ) = σ²β²/3) + the vibration modes' + 1 mm/s
  double var = 0;
  const double b3 = 2.9046 / s.flexure.linear_tau_s.z();
  var += std::pow(s.flexure.linear_sigma_m.z() * b3, 2) / 3.0;
  for (const auto& m : s.vibration.linear)
    var += sim::GaussMarkov::resonant3_accel(m.frequency_hz, m.damping, m.sigma.z()).p_inf()(1, 1);
  EXPECT_NEAR(c.vel_meas_sigma_a_mps.z(), std::sqrt(var + 1e-6), 1e-4 * std::sqrt(var));
  // R_att (21 states): the angular vibration; (18 states) plus the flexure as equivalent white noise
  const double vib2 = std::pow(units::arcmin(0.2), 2) + std::pow(units::arcmin(0.1), 2);
  const double floor2 = std::pow(2.0 * units::kArcsecToRad, 2);
  EXPECT_NEAR(c.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + floor2), 1e-12);
  const filter::FilterConfig c18 = filter_config_for(sc, 0, StateModel::kVAtt18);
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  EXPECT_NEAR(c18.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + 4 * sig * sig * 20.0 / beta + floor2), 1e-3 * sig);
  // MINS noise adds to both
  sc.mins.errors.velocity_noise_mps = 0.05;
  sc.mins.errors.attitude_noise_rad = units::arcmin(1.0);
  const filter::FilterConfig cm = filter_config_for(sc, 0, StateModel::kVAtt21);
  EXPECT_NEAR(cm.vel_meas_sigma_a_mps.z(), std::sqrt(var + 1e-6 + 0.0025), 1e-4);
  EXPECT_NEAR(cm.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + floor2 + std::pow(units::arcmin(1.0), 2)), 1e-12);
}

TEST(Tuning, AlignerConfigCarriesTheStation) {
  sim::Scenario sc = sim::default_scenario();
  sc.simu[0].mounting_rpy_rad = core::Vec3(0.0, 0.0, units::deg(90.0));
  sc.simu[0].sensor_id = 7;
  const pipeline::AlignerConfig a = aligner_config_for(sc, 0, filter::Variant::kVAttWavelet);
  EXPECT_EQ(a.sensor_id, 7u);
  EXPECT_EQ(a.imu_rate_hz, 200.0);
  EXPECT_EQ(a.lever_arm_a_m, sc.simu[0].lever_arm_m);
  EXPECT_LT((a.q_ab_nominal.toRotationMatrix() - sc.simu[0].c_ab_nominal()).norm(), 1e-15);
  EXPECT_EQ(a.filter.process.flex_tau_s, core::Vec3::Zero());  // 18 states: no flexure state
  EXPECT_THROW(aligner_config_for(sc, 3, filter::Variant::kV), Error);
}
