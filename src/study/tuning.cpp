#include "tadds/study/tuning.hpp"

#include <algorithm>
#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/markov.hpp"

namespace tadds::study {

namespace {

using core::Vec3;

double sq(double x) {
  return x * x;
}

/// Variance of ṙ of the linear flexure (3rd order) per axis.
Vec3 linear_flexure_rate_variance(const sim::SimuSpec& s) {
  Vec3 v = Vec3::Zero();
  for (int ax = 0; ax < 3; ++ax) {
    if (s.flexure.linear_sigma_m[ax] > 0.0) {
      const auto gm = sim::GaussMarkov::critically_damped(3, s.flexure.linear_sigma_m[ax], s.flexure.linear_tau_s[ax]);
      v[ax] = gm.p_inf()(1, 1);
    }
  }
  return v;
}

/// Variance of ṙ of the linear flexure (unless the model carries it as states) plus the linear
/// vibration modes, per axis.
Vec3 lever_rate_variance(const sim::SimuSpec& s, bool flexure_in_states) {
  Vec3 v = flexure_in_states ? Vec3::Zero() : linear_flexure_rate_variance(s);
  for (int ax = 0; ax < 3; ++ax) {
    for (const auto& m : s.vibration.linear) {
      if (m.sigma[ax] > 0.0)
        v[ax] += sim::GaussMarkov::resonant3_accel(m.frequency_hz, m.damping, m.sigma[ax]).p_inf()(1, 1);
    }
  }
  return v;
}

Vec3 angular_vibration_variance(const sim::SimuSpec& s) {
  Vec3 v = Vec3::Zero();
  for (const auto& m : s.vibration.angular) v += m.sigma.cwiseAbs2();
  return v;
}

}  // namespace

filter::FilterConfig filter_config_for(const sim::Scenario& scenario, std::size_t station, pipeline::StateModel model,
                                       const TuningOptions& opt) {
  const double att_update_hz = opt.att_update_hz;
  if (station >= scenario.simu.size()) {
    throw Error("scenario " + scenario.source + ": no SIMU station " + std::to_string(station));
  }
  if (!(att_update_hz > 0.0)) throw Error("filter tuning: att_update_hz must be > 0");
  const sim::SimuSpec& s = scenario.simu[station];
  const sim::SensorSpec& ss = s.sensors;
  const sim::MinsErrors& me = scenario.mins.errors;
  filter::FilterConfig c;

  // ---- process noise ----
  c.process.accel_mps2_rthz = Vec3::Constant(ss.accel_noise_mps2_rthz);
  c.process.gyro_radps_rthz = Vec3::Constant(ss.gyro_noise_radps_rthz);
  const double T = 1.0 / att_update_hz;
  for (int ax = 0; ax < 3 && model == pipeline::StateModel::kVAtt21; ++ax) {
    const double sig = s.flexure.angular_sigma_rad[ax];
    if (sig <= 0.0) continue;
    if (opt.flex == FlexModel::kRandomWalk) {
      const auto gm = sim::GaussMarkov::critically_damped(2, sig, s.flexure.angular_tau_s[ax]);
      c.process.flex_rw_rad_rts[ax] = std::sqrt(2.0 * sq(sig) * (1.0 - gm.autocorrelation(T)) / T);
    } else {
      const double beta = sim::GaussMarkov::critically_damped_beta_tau(2) / s.flexure.angular_tau_s[ax];
      const double tau1 = 2.0 / beta;
      c.process.flex_tau_s[ax] = tau1;
      c.process.flex_rw_rad_rts[ax] = std::sqrt(2.0 * sq(sig) / tau1);
    }
  }

  // 24 states: the flexure's own model, a critically damped second-order Gauss-Markov process of
  // the flexure's σ and β (q = 4β³σ², stationary ζ̇ 1σ = βσ). An axis without flexure keeps a
  // token 0.01′ (P0 stays positive definite) with β of a 1 s correlation time.
  const bool flex2 = model == pipeline::StateModel::kVAtt24 || model == pipeline::StateModel::kVAtt30;
  for (int ax = 0; ax < 3 && flex2; ++ax) {
    const double sig = std::max(s.flexure.angular_sigma_rad[ax], units::arcmin(0.01));
    const double tau = s.flexure.angular_tau_s[ax] > 0.0 ? s.flexure.angular_tau_s[ax] : 1.0;
    const double beta = sim::GaussMarkov::critically_damped_beta_tau(2) / tau;
    c.process.flex2_beta_per_s[ax] = beta;
    c.process.flex2_noise_radps2_rthz[ax] = std::sqrt(4.0 * beta * beta * beta * sq(sig));
    c.init_flex_rate_sigma_b_radps[ax] = beta * sig;
  }

  // 30 states: the linear flexure r_f as a critically damped second-order process with the
  // simulator's (3rd-order) σ_r and σ_ṙ: β_r = σ_ṙ/σ_r, q_r = 4β_r³σ_r². What matters to the
  // velocity match is kept: ṙ_f is bounded in its integral (r_f), unlike the white noise of R_v
  // that the other models assume. An axis without linear flexure keeps a token 0.1 mm, τ 1 s.
  const Vec3 rf_rate_var = linear_flexure_rate_variance(s);
  for (int ax = 0; ax < 3 && model == pipeline::StateModel::kVAtt30; ++ax) {
    const bool has = s.flexure.linear_sigma_m[ax] > 0.0 && rf_rate_var[ax] > 0.0;
    const double sig = has ? s.flexure.linear_sigma_m[ax] : 1e-4;
    const double beta = has ? std::sqrt(rf_rate_var[ax]) / sig : sim::GaussMarkov::critically_damped_beta_tau(2) / 1.0;
    c.process.lever_flex_beta_per_s[ax] = beta;
    c.process.lever_flex_noise_mps2_rthz[ax] = std::sqrt(4.0 * beta * beta * beta * sq(sig));
    c.init_lever_flex_sigma_a_m[ax] = sig;
    c.init_lever_flex_rate_sigma_a_mps[ax] = beta * sig;
  }

  // ---- initial covariance ----
  const auto bias_sigma = [](const std::optional<Vec3>& fixed, double sigma, double floor) {
    const Vec3 f = fixed.value_or(Vec3::Zero());
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = std::max({sigma, std::fabs(f[i]), floor});
    return v;
  };
  c.init_accel_bias_sigma_b_mps2 = bias_sigma(ss.accel_bias_mps2, ss.accel_bias_sigma_mps2, units::kMicroG_mps2);
  c.init_gyro_bias_sigma_b_radps =
      bias_sigma(ss.gyro_bias_radps, ss.gyro_bias_sigma_radps, 0.01 * units::kDegPerHour_radps);
  for (int ax = 0; ax < 3; ++ax) {
    c.init_mount_sigma_b_rad[ax] =
        std::max(std::hypot(s.misalignment_rad[ax], s.misalignment_sigma_rad), units::arcmin(1.0));
    c.init_lever_arm_sigma_a_m[ax] = std::max(std::hypot(s.lever_arm_error_m[ax], s.lever_arm_error_sigma_m), 0.01);
  }
  // ζ_flex(0): the flexure's σ (part of φ(0) in every model); a 21-state model without flexure
  // keeps a token 0.01′ so that P0 stays positive definite.
  c.init_flex_sigma_b_rad = s.flexure.angular_sigma_rad;
  if (model == pipeline::StateModel::kVAtt21 || flex2)
    c.init_flex_sigma_b_rad = c.init_flex_sigma_b_rad.cwiseMax(units::arcmin(0.01));
  c.init_att_extra_sigma_n_rad = Vec3::Constant(
      std::sqrt(me.attitude_bias_rad.squaredNorm() / 3.0 + sq(me.attitude_noise_rad) + sq(units::arcmin(0.1))));

  // ---- measurement noise ----
  const Vec3 rv = lever_rate_variance(s, model == pipeline::StateModel::kVAtt30);
  for (int ax = 0; ax < 3; ++ax) {
    c.vel_meas_sigma_a_mps[ax] = std::sqrt(rv[ax] + sq(me.velocity_noise_mps) + sq(0.001));
  }
  c.init_vel_sigma_n_mps = Vec3::Constant(std::sqrt(c.vel_meas_sigma_a_mps.squaredNorm() / 3.0 + sq(0.01)));
  Vec3 ra = angular_vibration_variance(s);
  if (model == pipeline::StateModel::kVAtt18) {
    for (int ax = 0; ax < 3; ++ax) {
      const double sig = s.flexure.angular_sigma_rad[ax];
      if (sig <= 0.0) continue;
      const double beta = sim::GaussMarkov::critically_damped_beta_tau(2) / s.flexure.angular_tau_s[ax];
      ra[ax] += std::max(sq(sig), 4.0 * sq(sig) * att_update_hz / beta);
    }
  }
  for (int ax = 0; ax < 3; ++ax) {
    c.att_meas_sigma_b_rad[ax] = std::sqrt(ra[ax] + sq(me.attitude_noise_rad) + sq(2.0 * units::kArcsecToRad));
  }
  c.validate();
  return c;
}

pipeline::AlignerConfig aligner_config_for(const sim::Scenario& scenario, std::size_t station, filter::Variant variant,
                                           pipeline::StateModel model, pipeline::DenoiseMode denoise,
                                           const TuningOptions& opt) {
  if (station >= scenario.simu.size()) {
    throw Error("scenario " + scenario.source + ": no SIMU station " + std::to_string(station));
  }
  pipeline::AlignerConfig a;
  const sim::SimuSpec& s = scenario.simu[station];
  a.sensor_id = s.sensor_id;
  a.variant = variant;
  a.model = model;
  a.denoise = denoise;
  a.q_ab_nominal = core::Quat(s.c_ab_nominal()).normalized();
  a.lever_arm_a_m = s.lever_arm_m;
  a.imu_rate_hz = s.rate_hz;
  a.att_update_hz = opt.att_update_hz;
  a.filter = filter_config_for(scenario, station, pipeline::resolve_state_model(variant, model), opt);
  return a;
}

}  // namespace tadds::study
