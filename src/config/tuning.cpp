#include "tadds/config/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/filter/measurements.hpp"
#include "tadds/pipeline/vibration_meter.hpp"

namespace tadds::config {

namespace {

using core::GaussMarkov;

double sq(double x) {
  return x * x;
}

/// Variance of ṙ of the linear flexure (3rd order) per axis.
Vec3 linear_flexure_rate_variance(const FlexureSpec& f) {
  Vec3 v = Vec3::Zero();
  for (int ax = 0; ax < 3; ++ax) {
    if (f.linear_sigma_m[ax] > 0.0)
      v[ax] = GaussMarkov::critically_damped(3, f.linear_sigma_m[ax], f.linear_tau_s[ax]).p_inf()(1, 1);
  }
  return v;
}

/// Variance of ṙ of the linear vibration modes alone, per axis.
Vec3 linear_vibration_rate_variance(const StationSpec& s) {
  Vec3 v = Vec3::Zero();
  for (int ax = 0; ax < 3; ++ax) {
    for (const auto& m : s.vibration.linear) {
      if (m.sigma[ax] > 0.0)
        v[ax] += GaussMarkov::resonant3_accel(m.frequency_hz, m.damping, m.sigma[ax]).p_inf()(1, 1);
    }
  }
  return v;
}

/// Variance of ṙ of the linear flexure (unless the model carries it as states) plus the linear
/// vibration modes, per axis.
Vec3 lever_rate_variance(const StationSpec& s, bool flexure_in_states) {
  const Vec3 v = flexure_in_states ? Vec3::Zero() : linear_flexure_rate_variance(s.flexure);
  return v + linear_vibration_rate_variance(s);
}

/// What the installation's model holds of the angle and of the velocity as the VibrationMeter
/// sees them (above its corner): the vibration modes (in R) and the flexure (in states, or in R),
/// per axis — what the meter measures beyond this is what the model lacks.
/// Samples per attitude-match interval that the match averages (1: a point match).
int att_mean_samples(const StationSpec& s) {
  if (s.filter.att_match != AttMatch::kMean || !(s.filter.att_rate_hz > 0.0)) return 1;
  const int n = std::max(1, static_cast<int>(std::lround(s.rate_hz / s.filter.att_rate_hz)));
  if (n > filter::AttitudeMatchMean::kMaxSamples)
    throw Error(
        fmt::format("sensor {}: filter.att_match: mean averages at most {} SIMU samples per attitude match; "
                    "rate_hz {:g} / att_rate_hz {:g} = {} (raise att_rate_hz or use point)",
                    s.sensor_id, filter::AttitudeMatchMean::kMaxSamples, s.rate_hz, s.filter.att_rate_hz, n));
  return n;
}

Vec3 model_angle_variance_above_meter(const StationSpec& s, int n) {
  const double fc = pipeline::VibrationMeter::Config{}.corner_hz;
  Vec3 v = Vec3::Zero();
  for (int ax = 0; ax < 3; ++ax) {
    for (const auto& m : s.vibration.angular) {
      if (m.sigma[ax] > 0.0)
        v[ax] += GaussMarkov::resonant2(m.frequency_hz, m.damping, m.sigma[ax]).variance_above_mean(fc, n, s.rate_hz);
    }
    const FlexureSpec& f = s.flexure;
    if (f.angular_sigma_rad[ax] > 0.0 && f.angular_tau_s[ax] > 0.0)
      v[ax] += GaussMarkov::critically_damped(2, f.angular_sigma_rad[ax], f.angular_tau_s[ax])
                   .variance_above_mean(fc, n, s.rate_hz);
  }
  return v;
}
Vec3 model_velocity_variance_above_meter(const StationSpec& s) {
  const double fc = pipeline::VibrationMeter::Config{}.corner_hz;
  Vec3 v = Vec3::Zero();
  for (int ax = 0; ax < 3; ++ax) {
    for (const auto& m : s.vibration.linear) {
      if (m.sigma[ax] > 0.0)
        v[ax] += GaussMarkov::resonant3_accel(m.frequency_hz, m.damping, m.sigma[ax]).variance_above(fc, 1);
    }
    const FlexureSpec& f = s.flexure;
    if (f.linear_sigma_m[ax] > 0.0 && f.linear_tau_s[ax] > 0.0)
      v[ax] += GaussMarkov::critically_damped(3, f.linear_sigma_m[ax], f.linear_tau_s[ax]).variance_above(fc, 1);
  }
  return v;
}

Vec3 angular_vibration_variance(const StationSpec& s) {
  Vec3 v = Vec3::Zero();
  for (const auto& m : s.vibration.angular) v += m.sigma.cwiseAbs2();
  return v;
}

/// The same for the mean of n consecutive samples at the SIMU rate (the interval-mean attitude
/// match): σ²/n² (n + 2 Σ_{j<n} (n − j) ρ(j/f_s)), ρ the mode's autocorrelation.
Vec3 angular_vibration_mean_variance(const StationSpec& s, int n) {
  if (n <= 1) return angular_vibration_variance(s);
  Vec3 v = Vec3::Zero();
  for (const auto& m : s.vibration.angular) {
    const GaussMarkov gm = GaussMarkov::resonant2(m.frequency_hz, m.damping, 1.0);
    double f = n;
    for (int j = 1; j < n; ++j) f += 2.0 * (n - j) * gm.autocorrelation(j / s.rate_hz);
    v += m.sigma.cwiseAbs2() * (f / (static_cast<double>(n) * n));
  }
  return v;
}

const std::vector<ModelChoice> kModels = {
    {"v", filter::Variant::kV, pipeline::StateModel::kV15, FlexModel::kGaussMarkov, false,
     "velocity matching, 15 states (the paper's V)"},
    {"vatt", filter::Variant::kVAtt, pipeline::StateModel::kVAtt21, FlexModel::kGaussMarkov, false,
     "velocity + attitude matching, 21 states, Gauss-Markov flexure (the paper's V&ATT)"},
    {"vatt-rw", filter::Variant::kVAtt, pipeline::StateModel::kVAtt21, FlexModel::kRandomWalk, false,
     "V&ATT, 21 states, the paper's random-walk flexure (eq. 18)"},
    {"vatt18", filter::Variant::kVAttWavelet, pipeline::StateModel::kVAtt18, FlexModel::kGaussMarkov, false,
     "V&ATT, 18 states (one constant zeta, eq. 20), raw data"},
    {"vatt24", filter::Variant::kVAtt, pipeline::StateModel::kVAtt24, FlexModel::kGaussMarkov, false,
     "V&ATT, 24 states: second-order angular flexure"},
    {"vatt30", filter::Variant::kVAtt, pipeline::StateModel::kVAtt30, FlexModel::kGaussMarkov, false,
     "V&ATT, 30 states, the wing model: angular and linear flexure as states (default)"},
    {"vatt-wavelet", filter::Variant::kVAttWavelet, pipeline::StateModel::kVAtt18, FlexModel::kGaussMarkov, true,
     "V&ATT, 18 states on wavelet-denoised data (the paper's V&ATT+wavelet)"},
};

}  // namespace

const std::vector<ModelChoice>& model_choices() {
  return kModels;
}

std::string model_names() {
  std::string s;
  for (const ModelChoice& m : kModels) s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

const ModelChoice& model_choice(const std::string& name) {
  for (const ModelChoice& m : kModels)
    if (m.name == name) return m;
  throw Error(fmt::format("unknown filter model '{}' (one of {})", name, model_names()));
}

filter::FilterConfig filter_config(const StationSpec& s, const MinsSpec& mins, pipeline::StateModel model,
                                   FlexModel flex, double att_update_hz) {
  if (!(att_update_hz > 0.0)) throw Error("filter tuning: att_update_hz must be > 0");
  const SensorGrade& g = s.grade;
  const FlexureSpec& fx = s.flexure;
  filter::FilterConfig c;

  // ---- process noise ----
  c.process.accel_mps2_rthz = Vec3::Constant(g.accel_noise_mps2_rthz);
  c.process.gyro_radps_rthz = Vec3::Constant(g.gyro_noise_radps_rthz);
  const double T = 1.0 / att_update_hz;
  for (int ax = 0; ax < 3 && model == pipeline::StateModel::kVAtt21; ++ax) {
    const double sig = fx.angular_sigma_rad[ax];
    if (sig <= 0.0) continue;
    if (flex == FlexModel::kRandomWalk) {
      const auto gm = GaussMarkov::critically_damped(2, sig, fx.angular_tau_s[ax]);
      c.process.flex_rw_rad_rts[ax] = std::sqrt(2.0 * sq(sig) * (1.0 - gm.autocorrelation(T)) / T);
    } else {
      const double beta = GaussMarkov::critically_damped_beta_tau(2) / fx.angular_tau_s[ax];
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
    const double sig = std::max(fx.angular_sigma_rad[ax], units::arcmin(0.01));
    const double tau = fx.angular_sigma_rad[ax] > 0.0 && fx.angular_tau_s[ax] > 0.0 ? fx.angular_tau_s[ax] : 1.0;
    const double beta = GaussMarkov::critically_damped_beta_tau(2) / tau;
    c.process.flex2_beta_per_s[ax] = beta;
    c.process.flex2_noise_radps2_rthz[ax] = std::sqrt(4.0 * beta * beta * beta * sq(sig));
    c.init_flex_rate_sigma_b_radps[ax] = beta * sig;
  }

  // filter.vibration_states (a rigid structure): the ζ_flex block carries the first angular
  // vibration mode instead, ζ̈ = −ω² ζ − 2ξω ζ̇ + η with ω = 2πf, the mode's ξ and q = 4ξω³σ²
  // (stationary ζ 1σ = σ, ζ̇ 1σ = ωσ); the mode then leaves R and the φ(0) vibration term (it is
  // in ζ_flex(0), part of φ(0)). Why: the attitude match's samples of a resonance are correlated
  // (for 8 Hz, ξ = 0.1 at 20 Hz their spectrum at zero frequency is 0.16 of white samples of the
  // same variance), so as white R the slow states' σ comes out too large (docs/results.md).
  check_vibration_states(s);
  check_att_match(s);
  StationSpec s_r = s;  // the station as R sees it
  if (s.filter.vibration_states == VibrationStates::kOn) {
    const VibrationMode& m = s.vibration.angular.front();
    const double w = 2.0 * M_PI * m.frequency_hz;
    for (int ax = 0; ax < 3; ++ax) {
      const double sig = std::max(m.sigma[ax], units::arcmin(0.01));
      c.process.flex2_beta_per_s[ax] = w;
      c.process.flex2_damping[ax] = m.damping;
      c.process.flex2_noise_radps2_rthz[ax] = std::sqrt(4.0 * m.damping * w * w * w * sq(sig));
      c.init_flex_rate_sigma_b_radps[ax] = w * sig;
    }
    s_r.vibration.angular.erase(s_r.vibration.angular.begin());
  }

  // 30 states: the linear flexure r_f as a critically damped second-order process with the
  // structure's (3rd-order) σ_r and σ_ṙ: β_r = σ_ṙ/σ_r, q_r = 4β_r³σ_r². What matters to the
  // velocity match is kept: ṙ_f is bounded in its integral (r_f), unlike the white noise of R_v
  // that the other models assume. An axis without linear flexure keeps a token 0.1 mm, τ 1 s.
  const Vec3 rf_rate_var = linear_flexure_rate_variance(fx);
  for (int ax = 0; ax < 3 && model == pipeline::StateModel::kVAtt30; ++ax) {
    const bool has = fx.linear_sigma_m[ax] > 0.0 && rf_rate_var[ax] > 0.0;
    const double sig = has ? fx.linear_sigma_m[ax] : 1e-4;
    const double beta = has ? std::sqrt(rf_rate_var[ax]) / sig : GaussMarkov::critically_damped_beta_tau(2) / 1.0;
    c.process.lever_flex_beta_per_s[ax] = beta;
    c.process.lever_flex_noise_mps2_rthz[ax] = std::sqrt(4.0 * beta * beta * beta * sq(sig));
    c.init_lever_flex_sigma_a_m[ax] = sig;
    c.init_lever_flex_rate_sigma_a_mps[ax] = beta * sig;
  }

  // ---- initial covariance: the installation's tolerances and the grade ----
  c.init_accel_bias_sigma_b_mps2 = Vec3::Constant(std::max(g.accel_bias_sigma_mps2, units::kMicroG_mps2));
  c.init_gyro_bias_sigma_b_radps = Vec3::Constant(std::max(g.gyro_bias_sigma_radps, 0.01 * units::kDegPerHour_radps));
  c.init_mount_sigma_b_rad = s.mounting_sigma_rad.cwiseMax(units::arcmin(0.01));
  c.init_lever_arm_sigma_a_m = s.lever_arm_sigma_a_m.cwiseMax(0.001);
  // ζ_flex(0): the flexure's σ (part of φ(0) in every model); a model with a flexure state but an
  // axis without flexure keeps a token 0.01′ so that P0 stays positive definite.
  c.init_flex_sigma_b_rad = fx.angular_sigma_rad;
  if (s.filter.vibration_states == VibrationStates::kOn) c.init_flex_sigma_b_rad = s.vibration.angular.front().sigma;
  if (model == pipeline::StateModel::kVAtt21 || flex2)
    c.init_flex_sigma_b_rad = c.init_flex_sigma_b_rad.cwiseMax(units::arcmin(0.01));
  c.init_att_extra_sigma_n_rad =
      Vec3::Constant(std::sqrt(sq(mins.attitude_sigma_rad) + sq(mins.attitude_noise_rad) + sq(units::arcmin(0.1))));

  // ---- measurement noise ----
  const Vec3 rv = lever_rate_variance(s, model == pipeline::StateModel::kVAtt30);
  for (int ax = 0; ax < 3; ++ax) {
    c.vel_meas_sigma_a_mps[ax] = std::sqrt(rv[ax] + sq(mins.velocity_noise_mps) + sq(0.001));
  }
  c.init_vel_sigma_n_mps = Vec3::Constant(std::sqrt(c.vel_meas_sigma_a_mps.squaredNorm() / 3.0 + sq(0.01)));
  c.init_att_vib_sigma_b_rad = angular_vibration_variance(s_r).cwiseSqrt();  // ζ_vib(0), part of φ(0)
  Vec3 ra = angular_vibration_mean_variance(s_r, att_mean_samples(s));
  if (model == pipeline::StateModel::kVAtt18) {
    for (int ax = 0; ax < 3; ++ax) {
      const double sig = fx.angular_sigma_rad[ax];
      if (sig <= 0.0) continue;
      const double beta = GaussMarkov::critically_damped_beta_tau(2) / fx.angular_tau_s[ax];
      ra[ax] += std::max(sq(sig), 4.0 * sq(sig) * att_update_hz / beta);
    }
  }
  for (int ax = 0; ax < 3; ++ax) {
    c.att_meas_sigma_b_rad[ax] = std::sqrt(ra[ax] + sq(mins.attitude_noise_rad) + sq(2.0 * units::kArcsecToRad));
  }
  c.validate();
  return c;
}

pipeline::AlignerConfig aligner_config(const StationSpec& s, const MinsSpec& mins, const StationPrior* prior) {
  const FilterSettings& f = s.filter;
  const ModelChoice& m = model_choice(f.model);
  pipeline::AlignerConfig a;
  a.sensor_id = s.sensor_id;
  a.variant = m.variant;
  a.model = m.model;
  switch (f.denoise.value_or(m.denoise ? DenoiseSetting::kOn : DenoiseSetting::kOff)) {
    case DenoiseSetting::kOff:
      a.denoise = pipeline::DenoiseMode::kOff;
      break;
    case DenoiseSetting::kOn:
      a.denoise = pipeline::DenoiseMode::kOn;
      break;
    case DenoiseSetting::kAuto:
      a.denoise = pipeline::DenoiseMode::kAuto;
      break;
  }
  a.q_ab_nominal = core::Quat(s.c_ab_nominal()).normalized();
  a.lever_arm_a_m = s.lever_arm_a_m;
  a.imu_rate_hz = s.rate_hz;
  a.vel_update_hz = f.vel_rate_hz;
  a.att_update_hz = f.att_rate_hz;
  a.propagation_step_s = f.propagation_step_s;
  a.output_rate_hz = f.output_rate_hz;
  a.imu_max_fill_s = f.imu_max_fill_s;
  a.mins_max_gap_s = f.mins_max_gap_s;
  a.mins_wait_s = f.mins_wait_s;
  a.convergence_sigma_rad = f.convergence_sigma_rad;
  a.health_hold_s = f.health_hold_s;
  a.filter = filter_config(s, mins, m.model, m.flex, f.att_rate_hz > 0.0 ? f.att_rate_hz : 20.0);
  a.match_noise_from_data = f.match_noise_measured;
  a.att_match_mean = f.att_match == AttMatch::kMean;
  // auto: a vibration folded about att_rate_hz is matched at every MINS solution instead
  if (f.att_match == AttMatch::kAuto) a.att_rate_folded_hz = std::min(mins.rate_hz, s.rate_hz);
  // `measured`: the block starts as the rigid structure's token above (σ 0.01′, 1 s) and becomes
  // the data's mode once the meter has seen it (Aligner)
  a.vibration_mode_from_data = f.vibration_states == VibrationStates::kMeasured;
  a.flex_block_is_vibration = f.vibration_states != VibrationStates::kOff;
  a.vibration_is_sensor_output = f.vibration_source == VibrationSource::kSensor;
  a.denoised_motion_restored = f.vibration_source == VibrationSource::kMotion;
  a.declared_att_vibration_var_b_rad2 = model_angle_variance_above_meter(s, 1);
  a.declared_att_mean_vibration_var_b_rad2 = model_angle_variance_above_meter(s, att_mean_samples(s));
  a.declared_vel_vibration_var_a_mps2 = model_velocity_variance_above_meter(s);
  a.filter.vel_gate_nis = f.vel_gate_nis;
  a.filter.att_gate_nis = f.att_gate_nis;
  a.filter.max_consecutive_rejects = f.max_consecutive_rejects;
  if (prior) {
    const auto positive = [](const Vec3& v) { return v.allFinite() && v.minCoeff() > 0.0; };
    if (!prior->q_ab.coeffs().allFinite() || !positive(prior->mount_sigma_b_rad) || !prior->lever_arm_a_m.allFinite() ||
        !positive(prior->lever_arm_sigma_a_m))
      throw Error(
          fmt::format("sensor {}: prior from {}: mounting, lever arm and their sigma must be finite (sigma > 0)",
                      s.sensor_id, prior->origin));
    a.q_ab_initial = prior->q_ab.normalized();
    a.lever_arm_initial_a_m = prior->lever_arm_a_m;
    a.filter.init_mount_sigma_b_rad = prior->mount_sigma_b_rad;
    a.filter.init_lever_arm_sigma_a_m = prior->lever_arm_sigma_a_m;
    if (prior->accel_bias_b_mps2) a.init_accel_bias_b_mps2 = *prior->accel_bias_b_mps2;
    if (prior->gyro_bias_b_radps) a.init_gyro_bias_b_radps = *prior->gyro_bias_b_radps;
    if (prior->accel_bias_sigma_b_mps2 && positive(*prior->accel_bias_sigma_b_mps2))
      a.filter.init_accel_bias_sigma_b_mps2 = *prior->accel_bias_sigma_b_mps2;
    if (prior->gyro_bias_sigma_b_radps && positive(*prior->gyro_bias_sigma_b_radps))
      a.filter.init_gyro_bias_sigma_b_radps = *prior->gyro_bias_sigma_b_radps;
  }
  a.validate();
  return a;
}

pipeline::AlignerConfig aligner_config(const Installation& inst, std::uint32_t sensor_id, const StationPrior* prior) {
  const StationSpec& s = inst.station(sensor_id);
  try {
    return aligner_config(s, inst.mins, prior);
  } catch (const Error& e) {
    throw Error(
        fmt::format("installation {}: station sensor_id {} ({}): {}", inst.source, sensor_id, s.name, e.what()));
  }
}

StationPrior resume_prior(const pipeline::AlignmentEstimate& e, const StationSpec& s) {
  // The static mounting (the flexure of the moment restarts at its stationary prior) and its 1σ.
  StationPrior p;
  p.q_ab = core::Quat(core::rotvec_to_dcm(e.zeta_stat_rad) * s.c_ab_nominal()).normalized();
  p.mount_sigma_b_rad = e.zeta_stat_sigma_rad;
  p.lever_arm_a_m = s.lever_arm_a_m + e.lever_arm_err_a_m;
  p.lever_arm_sigma_a_m = e.lever_arm_err_sigma_a_m;
  p.accel_bias_b_mps2 = e.accel_bias_b_mps2;
  p.accel_bias_sigma_b_mps2 = e.accel_bias_sigma_b_mps2;
  p.gyro_bias_b_radps = e.gyro_bias_b_radps;
  p.gyro_bias_sigma_b_radps = e.gyro_bias_sigma_b_radps;
  p.origin = fmt::format("the state seq {} at t = {:.3f} s", e.seq, core::ns_to_s(e.stamp_ns));
  return p;
}

}  // namespace tadds::config
