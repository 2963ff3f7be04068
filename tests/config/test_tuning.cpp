// Filter tuning from the installation alone: the grade into P0/Q, the tolerances into P0, the
// structure into Q_F and R, the MINS accuracy into R; the model names; starts from a prior.
#include <gtest/gtest.h>

#include <cmath>

#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/scenario.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::config;
using pipeline::StateModel;

namespace {

filter::FilterConfig tune(StateModel m, FlexModel flex = FlexModel::kGaussMarkov,
                          const StationSpec& st = default_station(), const MinsSpec& mins = {}) {
  return filter_config(st, mins, m, flex, 20.0);
}

}  // namespace

TEST(Tuning, GradeAndTolerancesGoIntoP0AndQ) {
  const filter::FilterConfig c = tune(StateModel::kVAtt21);
  EXPECT_NEAR(c.init_accel_bias_sigma_b_mps2.x(), 200e-6 * 9.80665, 1e-12);
  EXPECT_NEAR(c.init_gyro_bias_sigma_b_radps.y(), units::kDegPerHour_radps, 1e-15);
  EXPECT_NEAR(c.process.accel_mps2_rthz.z(), 50e-6 * 9.80665, 1e-12);
  EXPECT_NEAR(c.process.gyro_radps_rthz.x(), 1.8 * units::kDegPerHour_radps, 1e-15);
  // the mounting and lever-arm tolerances as the 1σ of ζ_stat and δr: nothing from any truth
  EXPECT_NEAR(c.init_mount_sigma_b_rad.x(), units::deg(1.0), 1e-15);
  EXPECT_NEAR(c.init_mount_sigma_b_rad.z(), units::deg(1.0), 1e-15);
  EXPECT_NEAR(c.init_lever_arm_sigma_a_m.y(), 0.02, 1e-15);
  EXPECT_NEAR(c.init_flex_sigma_b_rad.y(), units::arcmin(3.0), 1e-12);
  EXPECT_EQ(c.process.gyro_bias_rw_radps_rts, core::Vec3::Zero());  // random constants, as in the paper

  StationSpec st = default_station();
  st.mounting_sigma_rad = core::Vec3(units::arcmin(10), units::arcmin(20), units::arcmin(30));
  st.lever_arm_sigma_a_m = core::Vec3(0.1, 0.2, 0.0);  // 0: the 1 mm floor keeps P0 positive definite
  const filter::FilterConfig t = tune(StateModel::kVAtt21, FlexModel::kGaussMarkov, st);
  EXPECT_NEAR(t.init_mount_sigma_b_rad.y(), units::arcmin(20), 1e-15);
  EXPECT_EQ(t.init_lever_arm_sigma_a_m, core::Vec3(0.1, 0.2, 0.001));
}

TEST(Tuning, TheScenariosTruthNeverReachesTheFilter) {
  // Two scenarios with the same installation and different truths tune the same filter.
  sim::Scenario a = sim::default_scenario(), b = sim::default_scenario();
  b.simu[0].misalignment_rad = core::Vec3(3, -2, 4) * units::kDegToRad;
  b.simu[0].lever_arm_error_m = core::Vec3(0.5, 0.5, 0.5);
  b.simu[0].sensors.gyro_bias_radps = core::Vec3::Constant(10 * units::kDegPerHour_radps);
  b.simu[0].flexure = FlexureSpec::none();
  b.mins.errors.velocity_noise_mps = 1.0;
  const pipeline::AlignerConfig ca = aligner_config(a.installation, 1), cb = aligner_config(b.installation, 1);
  EXPECT_EQ(ca.filter.init_mount_sigma_b_rad, cb.filter.init_mount_sigma_b_rad);
  EXPECT_EQ(ca.filter.init_lever_arm_sigma_a_m, cb.filter.init_lever_arm_sigma_a_m);
  EXPECT_EQ(ca.filter.init_gyro_bias_sigma_b_radps, cb.filter.init_gyro_bias_sigma_b_radps);
  EXPECT_EQ(ca.filter.vel_meas_sigma_a_mps, cb.filter.vel_meas_sigma_a_mps);
  EXPECT_EQ(ca.filter.process.flex2_noise_radps2_rthz, cb.filter.process.flex2_noise_radps2_rthz);
}

TEST(Tuning, FlexureModels) {
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  // Gauss-Markov: τ₁ = 2/β, stationary σ² = Q τ₁ / 2 = the flexure's
  const filter::FilterConfig gm = tune(StateModel::kVAtt21);
  EXPECT_NEAR(gm.process.flex_tau_s.x(), 2.0 / beta, 1e-4);
  EXPECT_NEAR(gm.process.flex_rw_rad_rts.x() * gm.process.flex_rw_rad_rts.x() * gm.process.flex_tau_s.x() / 2.0,
              sig * sig, 1e-12);
  // random walk (paper eq. 18): the flexure's change over one attitude-update period
  const filter::FilterConfig r = tune(StateModel::kVAtt21, FlexModel::kRandomWalk);
  EXPECT_EQ(r.process.flex_tau_s, core::Vec3::Zero());
  const double T = 0.05, rho = std::exp(-beta * T) * (1 + beta * T);
  EXPECT_NEAR(r.process.flex_rw_rad_rts.y(), std::sqrt(2 * sig * sig * (1 - rho) / T),
              1e-5 * r.process.flex_rw_rad_rts.y());
}

TEST(Tuning, WingModelCarriesBothFlexuresAsSecondOrderStates) {
  const StationSpec s = default_station();
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  for (StateModel m : {StateModel::kVAtt24, StateModel::kVAtt30}) {
    const filter::FilterConfig c = tune(m);
    EXPECT_NEAR(c.process.flex2_beta_per_s.x(), beta, 1e-4);
    // q = 4β³σ²: the stationary σ of the process is the flexure's
    EXPECT_NEAR(std::pow(c.process.flex2_noise_radps2_rthz.y(), 2) / (4 * std::pow(c.process.flex2_beta_per_s.y(), 3)),
                sig * sig, 1e-12 * sig * sig);
    EXPECT_NEAR(c.init_flex_rate_sigma_b_radps.z(), c.process.flex2_beta_per_s.z() * sig, 1e-15);
    EXPECT_EQ(c.process.flex_tau_s, core::Vec3::Zero());  // the first-order parameters are unused
  }
  // 30 states: r_f with the linear flexure's σ_r and σ_ṙ (3rd order: σ_ṙ = σ_r β₃/√3), and R_v
  // without the flexure's rate (what remains: the vibration modes and the 1 mm/s floor)
  const filter::FilterConfig c21 = tune(StateModel::kVAtt21);
  const filter::FilterConfig c30 = tune(StateModel::kVAtt30);
  const double b3 = 2.9046 / s.flexure.linear_tau_s.z();
  const double sr = s.flexure.linear_sigma_m.z(), srd = sr * b3 / std::sqrt(3.0);
  EXPECT_NEAR(c30.init_lever_flex_sigma_a_m.z(), sr, 1e-15);
  EXPECT_NEAR(c30.init_lever_flex_rate_sigma_a_mps.z(), srd, 1e-4 * srd);
  EXPECT_NEAR(c30.process.lever_flex_beta_per_s.z(), srd / sr, 1e-4 * srd / sr);
  const double var21 = std::pow(c21.vel_meas_sigma_a_mps.z(), 2), var30 = std::pow(c30.vel_meas_sigma_a_mps.z(), 2);
  EXPECT_NEAR(var21 - var30, srd * srd, 1e-4 * srd * srd);
  // the other models carry no lever-arm flexure
  EXPECT_EQ(c21.init_lever_flex_sigma_a_m, core::Vec3::Zero());
  EXPECT_EQ(tune(StateModel::kVAtt24).process.lever_flex_beta_per_s, core::Vec3::Zero());
}

TEST(Tuning, RigidStructureRunsEveryModel) {
  StationSpec st = default_station();
  st.flexure = FlexureSpec::none();
  st.vibration = {};
  for (const ModelChoice& m : model_choices()) {
    st.filter.model = m.name;
    const pipeline::AlignerConfig a = aligner_config(st, MinsSpec{});  // validates: P0 positive definite
    EXPECT_EQ(a.variant, m.variant) << m.name;
  }
}

TEST(Tuning, MeasurementNoiseFromFlexureVibrationAndMins) {
  const StationSpec s = default_station();
  const filter::FilterConfig c = tune(StateModel::kVAtt21);
  // R_v: linear flexure rate (3rd order: var(ẋ) = σ²β²/3) + the vibration modes' + 1 mm/s
  double var = 0;
  const double b3 = 2.9046 / s.flexure.linear_tau_s.z();
  var += std::pow(s.flexure.linear_sigma_m.z() * b3, 2) / 3.0;
  for (const auto& m : s.vibration.linear)
    var += core::GaussMarkov::resonant3_accel(m.frequency_hz, m.damping, m.sigma.z()).p_inf()(1, 1);
  EXPECT_NEAR(c.vel_meas_sigma_a_mps.z(), std::sqrt(var + 1e-6), 1e-4 * std::sqrt(var));
  // R_att (21 states): the angular vibration; (18 states) plus the flexure as equivalent white noise
  const double vib2 = std::pow(units::arcmin(0.2), 2) + std::pow(units::arcmin(0.1), 2);
  const double floor2 = std::pow(2.0 * units::kArcsecToRad, 2);
  EXPECT_NEAR(c.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + floor2), 1e-12);
  const filter::FilterConfig c18 = tune(StateModel::kVAtt18);
  const double sig = units::arcmin(3.0), beta = 2.1462 / 0.5;
  EXPECT_NEAR(c18.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + 4 * sig * sig * 20.0 / beta + floor2), 1e-3 * sig);
  // the MINS's stated accuracy adds to both, and to φ(0)
  MinsSpec mins;
  mins.velocity_noise_mps = 0.05;
  mins.attitude_noise_rad = units::arcmin(1.0);
  mins.attitude_sigma_rad = units::arcmin(2.0);
  const filter::FilterConfig cm = tune(StateModel::kVAtt21, FlexModel::kGaussMarkov, s, mins);
  EXPECT_NEAR(cm.vel_meas_sigma_a_mps.z(), std::sqrt(var + 1e-6 + 0.0025), 1e-4);
  EXPECT_NEAR(cm.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + floor2 + std::pow(units::arcmin(1.0), 2)), 1e-12);
  EXPECT_NEAR(cm.init_att_extra_sigma_n_rad.x(), units::arcmin(std::sqrt(1.0 + 4.0 + 0.01)), 1e-12);
}

TEST(Tuning, TheIntervalMeanMatchGetsTheVarianceOfTheMeanOfEachMode) {
  // R_att's vibration part: per mode σ²/N² (N + 2 Σ_{j<N} (N − j) ρ(j/f_s)), N = f_s / f_att; the
  // meter's declared share is the mean's above its corner. φ(0) keeps the point variance.
  StationSpec s = default_station();
  s.filter.att_match = AttMatch::kMean;
  const filter::FilterConfig point = tune(StateModel::kVAtt21);
  const filter::FilterConfig mean = tune(StateModel::kVAtt21, FlexModel::kGaussMarkov, s);
  const int n = static_cast<int>(std::lround(s.rate_hz / s.filter.att_rate_hz));
  double vib2 = 0.0;
  for (const auto& m : s.vibration.angular) {
    const core::GaussMarkov gm = core::GaussMarkov::resonant2(m.frequency_hz, m.damping, 1.0);
    double f = n;
    for (int j = 1; j < n; ++j) f += 2.0 * (n - j) * gm.autocorrelation(j / s.rate_hz);
    vib2 += m.sigma.x() * m.sigma.x() * f / (n * n);
  }
  const double floor2 = std::pow(2.0 * units::kArcsecToRad, 2);
  EXPECT_NEAR(mean.att_meas_sigma_b_rad.x(), std::sqrt(vib2 + floor2), 1e-12);
  EXPECT_LT(mean.att_meas_sigma_b_rad.x(), point.att_meas_sigma_b_rad.x());
  EXPECT_EQ(mean.init_att_vib_sigma_b_rad, point.init_att_vib_sigma_b_rad);
  const pipeline::AlignerConfig a = aligner_config(s, MinsSpec{});
  EXPECT_TRUE(a.att_match_mean);
  EXPECT_LT(a.declared_att_mean_vibration_var_b_rad2.x(), a.declared_att_vibration_var_b_rad2.x());
  s.filter.att_rate_hz = 0.5;  // 400 samples per match: more than the mean holds, and said so
  EXPECT_NE(tadds::test::error_of([&] { aligner_config(s, MinsSpec{}); }).find("att_rate_hz 0.5 = 400"),
            std::string::npos);
  s.filter.att_rate_hz = 20.0;
  s.filter.att_match = AttMatch::kPoint;
  const pipeline::AlignerConfig p = aligner_config(s, MinsSpec{});
  EXPECT_EQ(p.declared_att_mean_vibration_var_b_rad2, p.declared_att_vibration_var_b_rad2);
}

TEST(Tuning, AlignerConfigCarriesTheStationAndItsFilterSettings) {
  Installation inst = default_installation();
  StationSpec& st = inst.stations[0];
  st.mounting_rpy_rad = core::Vec3(0.0, 0.0, units::deg(90.0));
  st.sensor_id = 7;
  st.filter.model = "vatt-wavelet";
  st.filter.vel_rate_hz = 2.0;
  st.filter.mins_wait_s = 3.0;
  const pipeline::AlignerConfig a = aligner_config(inst, 7);
  EXPECT_EQ(a.sensor_id, 7u);
  EXPECT_EQ(a.imu_rate_hz, 200.0);
  EXPECT_EQ(a.variant, filter::Variant::kVAttWavelet);
  EXPECT_EQ(a.denoise, pipeline::DenoiseMode::kOn);  // the model's own choice
  for (auto [setting, mode] : {std::pair{DenoiseSetting::kOff, pipeline::DenoiseMode::kOff},
                               std::pair{DenoiseSetting::kOn, pipeline::DenoiseMode::kOn},
                               std::pair{DenoiseSetting::kAuto, pipeline::DenoiseMode::kAuto}}) {
    Installation i2 = inst;
    i2.stations[0].filter.denoise = setting;
    EXPECT_EQ(aligner_config(i2, 7).denoise, mode) << to_string(setting);
  }
  EXPECT_EQ(a.vel_update_hz, 2.0);
  EXPECT_EQ(a.mins_wait_s, 3.0);
  EXPECT_EQ(a.lever_arm_a_m, st.lever_arm_a_m);
  EXPECT_LT((a.q_ab_nominal.toRotationMatrix() - st.c_ab_nominal()).norm(), 1e-15);
  EXPECT_EQ(a.filter.process.flex_tau_s, core::Vec3::Zero());  // 18 states: no flexure state
  EXPECT_FALSE(a.q_ab_initial);
  try {
    aligner_config(inst, 3);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no station with sensor_id 3 (it has sensor_id 7)"), std::string::npos)
        << e.what();
  }
  inst.stations[0].filter.model = "vatt99";
  try {
    aligner_config(inst, 7);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown filter model 'vatt99' (one of v, vatt, vatt-rw, vatt18, vatt24, "
                                         "vatt30, vatt-wavelet)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Tuning, ModelNamesAreOneTable) {
  EXPECT_EQ(model_names(), "v, vatt, vatt-rw, vatt18, vatt24, vatt30, vatt-wavelet");
  EXPECT_EQ(model_choice("vatt30").model, StateModel::kVAtt30);
  EXPECT_EQ(model_choice("vatt-rw").flex, FlexModel::kRandomWalk);
  EXPECT_TRUE(model_choice("vatt-wavelet").denoise);
  EXPECT_FALSE(model_choice("vatt18").denoise);
  EXPECT_EQ(default_installation().filter.model, "vatt30");  // the most accurate consistent model
}

TEST(Tuning, APriorReplacesTheTolerancesAndIsReportedAgainstTheNominal) {
  const StationSpec st = default_station();
  StationPrior p;
  p.q_ab = core::Quat(core::rotvec_to_dcm(core::Vec3(1e-3, -2e-3, 3e-3)) * st.c_ab_nominal());
  p.mount_sigma_b_rad = core::Vec3::Constant(units::arcmin(0.5));
  p.lever_arm_a_m = st.lever_arm_a_m + core::Vec3(0.01, 0.0, -0.02);
  p.lever_arm_sigma_a_m = core::Vec3::Constant(0.004);
  p.gyro_bias_b_radps = core::Vec3::Constant(0.5 * units::kDegPerHour_radps);
  p.gyro_bias_sigma_b_radps = core::Vec3::Constant(0.1 * units::kDegPerHour_radps);
  p.origin = "test";
  const pipeline::AlignerConfig a = aligner_config(st, MinsSpec{}, &p);
  ASSERT_TRUE(a.q_ab_initial);
  EXPECT_LT((a.q_ab_initial->toRotationMatrix() - p.q_ab.toRotationMatrix()).norm(), 1e-15);
  EXPECT_EQ(*a.lever_arm_initial_a_m, p.lever_arm_a_m);
  EXPECT_EQ(a.filter.init_mount_sigma_b_rad, p.mount_sigma_b_rad);
  EXPECT_EQ(a.filter.init_lever_arm_sigma_a_m, p.lever_arm_sigma_a_m);
  EXPECT_EQ(a.init_gyro_bias_b_radps, *p.gyro_bias_b_radps);
  EXPECT_EQ(a.filter.init_gyro_bias_sigma_b_radps, *p.gyro_bias_sigma_b_radps);
  EXPECT_EQ(a.init_accel_bias_b_mps2, core::Vec3::Zero());  // not in the prior: the grade's
  EXPECT_NEAR(a.filter.init_accel_bias_sigma_b_mps2.x(), 200 * units::kMicroG_mps2, 1e-15);
  EXPECT_EQ(a.q_ab_nominal.toRotationMatrix(), core::Quat(st.c_ab_nominal()).normalized().toRotationMatrix());

  p.mount_sigma_b_rad.y() = 0.0;
  EXPECT_THROW(aligner_config(st, MinsSpec{}, &p), Error);
}
