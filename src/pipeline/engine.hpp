#pragma once
// Private to the pipeline: the estimator behind Aligner, one instantiation per state layout
// (engine_<layout>.cpp, separate translation units so they compile in parallel).
// What it does per SIMU sample, and why, is described in include/tadds/pipeline/aligner.hpp.

#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "tadds/core/earth.hpp"
#include "tadds/core/mechanization.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/filter/config.hpp"
#include "tadds/filter/ekf.hpp"
#include "tadds/filter/measurements.hpp"
#include "tadds/filter/process_model.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/pipeline/vibration_meter.hpp"

namespace tadds::pipeline::detail {

using core::Mat3;
using core::Quat;
using core::TimeNs;
using core::Vec3;
using VibrationMode = VibrationMeter::Mode;

constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();
using core::kImuBridged;
using core::kImuBridgeGapMask;
using core::kImuErrorBits;
constexpr std::uint32_t kNavNeededForVelocity =
    core::kNavValidPosition | core::kNavValidVelocity | core::kNavValidAttitude | core::kNavValidRate;
constexpr std::uint32_t kNavNeededForInit = kNavNeededForVelocity;

inline TimeNs period_ns(double hz) {
  return hz > 0.0 ? static_cast<TimeNs>(std::llround(1e9 / hz)) : 0;
}
/// The first multiple of p strictly after t (p > 0).
inline TimeNs next_multiple_after(TimeNs t, TimeNs p) {
  TimeNs k = t / p;
  if (k * p > t) --k;
  return (k + 1) * p;
}
using core::s_to_ns;

/// Moves a position by a small NED offset.
inline void offset_position(double& lat, double& lon, double& h, const Vec3& d_ned) {
  const core::EarthRadii r = core::earth_radii(lat);
  const double lat0 = lat;
  lat += d_ned.x() / (r.rm_m + h);
  lon += d_ned.y() / ((r.rn_m + h) * std::cos(lat0));
  h -= d_ned.z();
}

// ---- the layout-independent face of the estimator ----

struct StepEvents {
  bool gated = false;
  bool covariance_fault = false;
  bool vel_skipped_invalid = false;  // a velocity update was due but the MINS data lacks a needed group
};

/// Gap lengths whose bridging error is measured (> 99.9 % of the gaps at 20 % random loss); longer
/// gaps scale the longest one's by (k/K)³, the growth measured up to 8 samples (the interpolation
/// error of a gap of k samples sums k errors that grow with the distance from the ends).
constexpr std::size_t kBridgeSpans = 8;
using BridgeNoise = std::array<Vec3, kBridgeSpans>;

class EngineBase {
 public:
  virtual ~EngineBase() = default;
  virtual void init(const core::ImuIncrement& s, const core::NavSample& m) = 0;
  virtual StepEvents step(const core::ImuIncrement& s, const core::NavSample* m) = 0;
  virtual void fill(AlignmentEstimate& e) const = 0;
  virtual FilterSnapshot snapshot() const = 0;
  virtual double mount_sigma_max() const = 0;
  /// Per gap length k = 1..kBridgeSpans, the variance per axis of the rate [rad²/s²] and
  /// specific force [m²/s⁴] errors of a bridged gap, summed over its k increments (pipeline:
  /// track_interpolation_error).
  /// Extra variance of the attitude match (SIMU axes, rad²) and of the velocity match (SIMU axes,
  /// m²/s²) on top of the configured R (Aligner: VibrationMeter).
  virtual void set_extra_match_noise(const Vec3& att_var_b_rad2, const Vec3& vel_var_b_mps2) = 0;
  /// Rate noise densities on top of the configured gyro and accelerometer white noise, SIMU axes
  /// [rad²/s, m²/s³] (Aligner: the random walk the integration makes of a disturbance of the
  /// outputs, VibrationMeter::coning_psd_rad2ps).
  virtual void set_extra_process_noise(const Vec3& gyro_b_rad2ps, const Vec3& accel_b_m2ps3) = 0;
  /// An independent part of φ(0) and δV(0) found after the start (SIMU axes at t0, rad² and m²/s²:
  /// the vibration at t0 beyond the installation's, once measured), added as if it had been in
  /// P0: Φ(t, t0) ΔP0 Φ(t, t0)ᵀ. Exact only before the first measurement update; false (nothing
  /// added) after one.
  virtual bool add_initial_noise(const Vec3& att_var_b_rad2, const Vec3& vel_var_b_mps2) = 0;
  /// The ζ_flex block (24, 30 states) as the angular resonance of each axis with a valid mode (the
  /// others keep theirs): its ω, ξ and q = 4ξω³σ² from now on; `restart` (per axis): the block's
  /// states of that axis start afresh, stationary (a mode much shorter-lived than the time since
  /// the start is independent of what the filter knows). No-op for the other layouts.
  virtual void set_vibration_modes(const std::array<VibrationMode, 3>& modes, const std::array<bool, 3>& restart) = 0;
  /// The attitude match's rate from now on (the next match on its grid after the last sample);
  /// no-op for the layouts without a mounting state.
  virtual void set_att_update_hz(double hz) = 0;
  void set_bridge_noise(const BridgeNoise& var_w, const BridgeNoise& var_a) {
    bridge_var_w_ = var_w;
    bridge_var_a_ = var_a;
  }
  bool initialized = false;
  /// No measurement update while set (the schedule runs on): the Aligner holds them until the
  /// measured match noise is known.
  bool hold_updates = false;
  /// The angle variance (SIMU axes, rad²) of a disturbance of the SIMU's outputs that no state
  /// tracks (AlignerConfig::vibration_is_sensor_output): part of the reported attitude's error.
  Vec3 output_disturbance_var_b_rad2 = Vec3::Zero();
  /// The SIMU's motion denoising took out of the sample being processed, as an angle in SIMU axes
  /// (AlignerConfig::denoised_motion_restored): given back to the reported attitude.
  Vec3 removed_motion_b_rad = Vec3::Zero();
  filter::UpdateCounters vel_c, att_c;
  Aligner::InnovationFn on_innovation;  // set by the Aligner (may be empty)

 protected:
  BridgeNoise bridge_var_w_{}, bridge_var_a_{};
};

template <class L>
class Engine final : public EngineBase {
 public:
  using Model = filter::ProcessModel<L>;
  using Top = typename Model::Top;
  using Cov = filter::StateCov<L>;
  using Vec = filter::StateVec<L>;

  explicit Engine(const AlignerConfig& cfg)
      : cfg_(cfg),
        C_ab_ref_(cfg.q_ab_nominal.normalized().toRotationMatrix()),
        C_ab_nom_(cfg.q_ab_initial ? cfg.q_ab_initial->normalized().toRotationMatrix() : C_ab_ref_),
        lever_arm_lin_a_m_(cfg.lever_arm_initial_a_m.value_or(cfg.lever_arm_a_m)),
        zeta_offset_b_rad_(core::dcm_to_rotvec(C_ab_nom_ * C_ab_ref_.transpose())),
        vel_period_(period_ns(cfg.vel_update_hz)),
        att_period_(filter::kHasZeta<L> ? period_ns(cfg.att_update_hz) : 0),
        process_(cfg.filter.process),
        qc_const_(Model::noise_cov_constant(process_)) {
    R_v_a_ = R_v_a_cfg_ = cfg.filter.vel_meas_sigma_a_mps.cwiseAbs2().asDiagonal();
    R_att_b_ = R_att_b_cfg_ = cfg.filter.att_meas_sigma_b_rad.cwiseAbs2().asDiagonal();
    vel_gate_ = {cfg.filter.vel_gate_nis, cfg.filter.max_consecutive_rejects};
    att_gate_ = {cfg.filter.att_gate_nis, cfg.filter.max_consecutive_rejects};
  }

  void set_extra_match_noise(const Vec3& att_var_b_rad2, const Vec3& vel_var_b_mps2) override {
    R_att_b_ = R_att_b_cfg_ + Mat3(att_var_b_rad2.asDiagonal());
    // v_a = C_ba v_b, C_ba = C_abᵀ
    R_v_a_ = R_v_a_cfg_ + C_ab_nom_.transpose() * vel_var_b_mps2.asDiagonal() * C_ab_nom_;
  }

  void set_extra_process_noise(const Vec3& gyro_b_rad2ps, const Vec3& accel_b_m2ps3) override {
    process_.gyro_radps_rthz = (cfg_.filter.process.gyro_radps_rthz.cwiseAbs2() + gyro_b_rad2ps).cwiseSqrt();
    process_.accel_mps2_rthz = (cfg_.filter.process.accel_mps2_rthz.cwiseAbs2() + accel_b_m2ps3).cwiseSqrt();
  }

  void set_vibration_modes(const std::array<VibrationMode, 3>& modes, const std::array<bool, 3>& restart) override {
    if constexpr (filter::kHasFlexRate<L>) {
      flush_propagation();  // the time since the last step with the model it was taken under
      for (int ax = 0; ax < 3; ++ax) {
        const VibrationMode& m = modes[static_cast<std::size_t>(ax)];
        if (!m.valid) continue;
        const double w = 2.0 * units::kPi * m.frequency_hz;
        process_.flex2_beta_per_s[ax] = w;
        process_.flex2_damping[ax] = m.damping;
        process_.flex2_bandpass[static_cast<std::size_t>(ax)] = m.bandpass;
        process_.flex2_noise_radps2_rthz[ax] =
            std::sqrt(4.0 * m.damping * w * (m.bandpass ? 1.0 : w * w)) * m.sigma_rad;
        // stationary in either form: ζ 1σ = σ, the second state's 1σ = ωσ, uncorrelated
        if (restart[static_cast<std::size_t>(ax)]) {
          ekf_.restart_state(L::kZetaFlex + ax, m.sigma_rad * m.sigma_rad);
          ekf_.restart_state(L::kZetaFlexRate + ax, w * w * m.sigma_rad * m.sigma_rad);
        }
      }
      qc_const_ = Model::noise_cov_constant(process_);
    }
  }

  void set_att_update_hz(double hz) override {
    if constexpr (filter::kHasZeta<L>) {
      att_period_ = period_ns(hz);
      if (initialized) next_att_ = att_period_ ? next_multiple_after(prev_.stamp_ns, att_period_) : kNever;
    }
  }

  bool add_initial_noise(const Vec3& att_var_b_rad2, const Vec3& vel_var_b_mps2) override {
    if (!since_init_valid_) return false;
    flush_propagation();
    Dyn dp0 = Dyn::Zero();
    dp0.template block<3, 3>(L::kDv, L::kDv) = C_bn0_ * vel_var_b_mps2.asDiagonal() * C_bn0_.transpose();
    dp0.template block<3, 3>(L::kPhi, L::kPhi) = C_bn0_ * att_var_b_rad2.asDiagonal() * C_bn0_.transpose();
    ekf_.add_noise_dyn(phi_since_init_ * dp0 * phi_since_init_.transpose());
    return true;
  }

  void init(const core::ImuIncrement& s, const core::NavSample& m) override {
    const Mat3 C_an = m.q_an.toRotationMatrix();
    const Mat3 C_bn = C_an * C_ab_nom_.transpose();  // C̃_bn(0) = C_an C̃_ba
    nav_ = core::NavState{};
    nav_.stamp_ns = s.stamp_ns;
    nav_.q_bn = Quat(C_bn).normalized();
    nav_.vel_n_mps = velocity_match(m).compensated_mins_velocity();
    reset_position(m);
    ba_ = cfg_.init_accel_bias_b_mps2;
    bg_ = cfg_.init_gyro_bias_b_radps;
    phi_removed_.setZero();
    dv_removed_.setZero();
    p0_ = filter::initial_covariance<L>(cfg_.filter, C_bn);
    ekf_.reset(Vec::Zero(), p0_);
    prev_ = s;
    clear_accumulator();
    next_vel_ = vel_period_ ? next_multiple_after(s.stamp_ns, vel_period_) : kNever;
    next_att_ = att_period_ ? next_multiple_after(s.stamp_ns, att_period_) : kNever;
    // counters continue over restarts; only the gate's memory starts afresh
    vel_c.consecutive_rejected = att_c.consecutive_rejected = 0;
    C_an_last_ = C_an;
    C_bn_last_ = C_bn;
    C_bn0_ = C_bn;
    att_window_.clear();
    phi_since_init_.setIdentity();
    since_init_valid_ = true;
    initialized = true;
  }

  StepEvents step(const core::ImuIncrement& s, const core::NavSample* m) override {
    StepEvents ev;
    core::ImuIncrement cur = s;
    cur.dtheta_b_rad -= bg_ * s.dt_s;
    cur.dv_b_mps -= ba_ * s.dt_s;
    nav_ = core::mechanize_step(nav_, prev_, cur);
    prev_ = cur;
    // A bridged gap's error e (its rate errors summed, × dt) goes into φ and δv as C_bn e: all of
    // it at the gap's first increment, from the variance measured for that gap length.
    if ((s.status & core::kImuBridged) && (s.status & core::kImuBridgeGapMask)) {
      const std::size_t k = (s.status & core::kImuBridgeGapMask) >> 24;
      const std::size_t j = std::min(k, kBridgeSpans) - 1;
      const double scale = k <= kBridgeSpans ? 1.0 : std::pow(static_cast<double>(k) / kBridgeSpans, 3);
      bridge_theta_ += scale * bridge_var_w_[j] * s.dt_s * s.dt_s;
      bridge_v_ += scale * bridge_var_a_[j] * s.dt_s * s.dt_s;
    }

    filter::ProcessInputs in;
    in.C_bn = nav_.q_bn.toRotationMatrix();
    in.f_b_mps2 = cur.dv_b_mps / s.dt_s;
    in.vel_n_mps = nav_.vel_n_mps;
    in.lat_rad = nav_.lat_rad;
    in.h_m = nav_.h_m;
    f_acc_ += Model::jacobian_top(in, cfg_.filter.transport_rate_terms) * s.dt_s;
    qc_top_acc_ += Model::noise_cov_top(in.C_bn, process_) * s.dt_s;
    t_acc_ += s.dt_s;
    if (cfg_.propagation_step_s <= 0.0 || t_acc_ >= cfg_.propagation_step_s * (1.0 - 1e-9)) flush_propagation();

    const bool due_vel = s.stamp_ns >= next_vel_;
    const bool due_att = s.stamp_ns >= next_att_;
    if (due_vel) next_vel_ = next_multiple_after(s.stamp_ns, vel_period_);
    if (due_att) next_att_ = next_multiple_after(s.stamp_ns, att_period_);
    if (m == nullptr || hold_updates) return ev;

    bool updated = false;
    if constexpr (filter::kHasZeta<L>) {
      // the interval-mean match: every sample of the interval, this one included
      if (cfg_.att_match_mean && (m->validity & core::kNavValidAttitude)) {
        att_window_.add(attitude_match(*m), core::ns_to_s(s.stamp_ns));
      }
    }
    if ((due_vel || due_att)) flush_propagation();
    // With the mean match, the attitude update goes first: its samples were taken about the
    // nominal trajectory before any update of this instant.
    if constexpr (filter::kHasZeta<L>) {
      if (cfg_.att_match_mean && due_att) {
        if (att_window_.count > 0) updated |= attitude_mean_update(s.stamp_ns, ev);
        att_window_.clear();
      }
    }
    if (due_vel && (m->validity & kNavNeededForVelocity) != kNavNeededForVelocity) ev.vel_skipped_invalid = true;
    if (due_vel && (m->validity & kNavNeededForVelocity) == kNavNeededForVelocity) {
      const filter::VelocityMatch vm = velocity_match(*m);
      const Vec3 nu = vm.z() - vm.template h<L>(ekf_.x());
      const auto H = vm.template H<L>();
      const Mat3 S = on_innovation ? Mat3(H * ekf_.P() * H.transpose() + vm.R) : Mat3::Zero();
      const filter::UpdateOutcome o = ekf_.template update<3>(nu, H, vm.R, vel_gate_, vel_c);
      report_s(InnovationRecord::Kind::kVelocity, s.stamp_ns, nu, S, vel_c.last_nis, o);
      updated |= apply(o, ev);
      reset_position(*m);
    }
    if constexpr (filter::kHasZeta<L>) {
      if (!cfg_.att_match_mean && due_att && (m->validity & core::kNavValidAttitude)) {
        filter::AttitudeMatch am = attitude_match(*m);
        am.R = am.C_bn_simu * R_att_b_ * am.C_bn_simu.transpose();
        const Vec3 nu = am.z() - am.template h<L>(ekf_.x());
        const auto H = am.template H<L>(ekf_.x());
        const Mat3 S = on_innovation ? Mat3(H * ekf_.P() * H.transpose() + am.R) : Mat3::Zero();
        const filter::UpdateOutcome o = ekf_.template update<3>(nu, H, am.R, att_gate_, att_c);
        report_s(InnovationRecord::Kind::kAttitude, s.stamp_ns, nu, S, att_c.last_nis, o);
        updated |= apply(o, ev);
      }
    }
    if (updated) {
      since_init_valid_ = false;
      att_window_.clear();  // its samples lie about the trajectory before the feedback
      feedback();
      if (ekf_.check_covariance(p0_) != filter::CovarianceStatus::kOk) ev.covariance_fault = true;
    }
    if (m->validity & core::kNavValidAttitude) {
      C_an_last_ = m->q_an.toRotationMatrix();
      C_bn_last_ = nav_.q_bn.toRotationMatrix();
    }
    return ev;
  }

  void fill(AlignmentEstimate& e) const override {
    const Cov& P = ekf_.P();
    const auto sig = [&](int off) -> Vec3 { return P.template block<3, 3>(off, off).diagonal().cwiseSqrt(); };
    Vec3 zeta;
    Mat3 pz;
    zeta_estimate(zeta, pz);
    e.q_bn = reported_attitude();
    const Mat3 C_ab = core::rotvec_to_dcm(zeta) * C_ab_nom_;  // C_ab = exp([ζ×]) C̃_ab
    e.q_ab = Quat(C_ab).normalized();
    e.mount_rpy_rad =
        core::dcm_to_euler(C_ab.transpose());  // euler_to_dcm(rpy) = C_ba, as the installation's mounting_rpy
    e.phi_rad = phi_removed_;
    e.phi_sigma_rad = reported_phi_cov().diagonal().cwiseSqrt();
    e.zeta_rad = against_nominal(zeta);
    e.zeta_sigma_rad = pz.diagonal().cwiseSqrt();
    if constexpr (filter::kHasFlex<L>) {
      e.zeta_stat_rad = against_nominal(ekf_.x().template segment<3>(L::kZetaStat));
      e.zeta_stat_sigma_rad = sig(L::kZetaStat);
      e.zeta_flex_rad = e.zeta_rad - e.zeta_stat_rad;  // the flexure state, as the reported total and static
      e.zeta_flex_sigma_rad = sensor_output() ? Vec3::Zero() : Vec3(sig(L::kZetaFlex));
    } else {
      e.zeta_stat_rad = e.zeta_rad;
      e.zeta_stat_sigma_rad = e.zeta_sigma_rad;
      e.zeta_flex_rad.setZero();
      e.zeta_flex_sigma_rad.setZero();
    }
    e.vel_err_n_mps = dv_removed_;
    e.vel_err_sigma_n_mps = sig(L::kDv);
    e.accel_bias_b_mps2 = ba_;
    e.accel_bias_sigma_b_mps2 = sig(L::kAccelBias);
    e.gyro_bias_b_radps = bg_;
    e.gyro_bias_sigma_b_radps = sig(L::kGyroBias);
    e.lever_arm_err_a_m = ekf_.x().template segment<3>(L::kLeverArm) + lever_arm_lin_a_m_ - cfg_.lever_arm_a_m;
    e.lever_arm_err_sigma_a_m = sig(L::kLeverArm);
  }

  FilterSnapshot snapshot() const override {
    FilterSnapshot s;
    s.stamp_ns = nav_.stamp_ns;
    s.nav = nav_;
    s.nav.q_bn = reported_attitude();
    s.accel_bias_b_mps2 = ba_;
    s.gyro_bias_b_radps = bg_;
    zeta_estimate(s.zeta_b_rad, s.P_zeta);
    s.zeta_b_rad = against_nominal(s.zeta_b_rad);
    const Vec3 lever_offset = lever_arm_lin_a_m_ - cfg_.lever_arm_a_m;
    s.lever_arm_err_a_m = ekf_.x().template segment<3>(L::kLeverArm) + lever_offset;
    // projection onto [δV, φ, ε_a, ε_g, (ζ), δr]
    constexpr int nc = filter::kHasZeta<L> ? 18 : 15;
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nc, L::kN);
    T.block<12, 12>(0, 0).setIdentity();
    if constexpr (filter::kHasZeta<L>) {
      T.block<3, 3>(12, L::kZetaStat).setIdentity();
      if constexpr (filter::kHasFlex<L>) {
        if (!sensor_output()) T.block<3, 3>(12, L::kZetaFlex).setIdentity();
      }
    }
    T.block<3, 3>(nc - 3, L::kLeverArm).setIdentity();
    s.x_common = T * ekf_.x();
    // a disturbance of the outputs: the attitude above already holds u = C̃_bn ζ_flex, its
    // covariance is φ + u's
    if constexpr (filter::kHasFlexRate<L>) {
      if (sensor_output()) T.block<3, 3>(3, L::kZetaFlex) = nav_.q_bn.toRotationMatrix();
    }
    // ζ and δr against the nominal mounting and lever arm (first order in the prior's offset)
    if constexpr (filter::kHasZeta<L>) s.x_common.segment<3>(12) += zeta_offset_b_rad_;
    s.x_common.segment<3>(nc - 3) += lever_offset;
    s.P_common = T * ekf_.P() * T.transpose();
    if (cfg_.vibration_is_sensor_output) {
      const Mat3 C = nav_.q_bn.toRotationMatrix();
      s.P_common.block<3, 3>(3, 3) += C * output_disturbance_var_b_rad2.asDiagonal() * C.transpose();
    }
    return s;
  }

  double mount_sigma_max() const override {
    Vec3 z;
    Mat3 pz;
    zeta_estimate(z, pz);
    return std::sqrt(pz.diagonal().maxCoeff());
  }

 private:
  /// The attitude match on the window's mean (filter::AttitudeMatchMean), at `now_ns`.
  bool attitude_mean_update(TimeNs now_ns, StepEvents& ev) {
    att_window_.now_s = core::ns_to_s(now_ns);
    att_window_.R = R_att_b_;
    const Vec3 nu = att_window_.z() - att_window_.template h<L>(ekf_.x());
    const auto H = att_window_.template H<L>(ekf_.x());
    const Mat3 S = on_innovation ? Mat3(H * ekf_.P() * H.transpose() + att_window_.R) : Mat3::Zero();
    const filter::UpdateOutcome o = ekf_.template update<3>(nu, H, att_window_.R, att_gate_, att_c);
    report_s(InnovationRecord::Kind::kAttitude, now_ns, nu, S, att_c.last_nis, o);
    return apply(o, ev);
  }

  /// The attitude match of this instant (its R is the caller's: per point or per interval mean).
  filter::AttitudeMatch attitude_match(const core::NavSample& m) const {
    filter::AttitudeMatch am;
    am.C_bn_simu = nav_.q_bn.toRotationMatrix();
    am.C_ab_nominal = C_ab_nom_;
    am.C_an = m.q_an.toRotationMatrix();
    am.flex_is_output_rotation = sensor_output();
    return am;
  }

  filter::VelocityMatch velocity_match(const core::NavSample& m) const {
    filter::VelocityMatch vm;
    vm.vel_simu_n_mps = nav_.vel_n_mps;
    vm.vel_mins_n_mps = m.vel_n_mps;
    vm.C_an = m.q_an.toRotationMatrix();
    vm.omega_ia_a_radps = m.omega_ia_a_radps;
    vm.omega_ie_n_radps = core::omega_ie_n(m.lat_rad);
    vm.lever_arm_a_m = lever_arm_lin_a_m_;
    vm.R = vm.C_an * R_v_a_ * vm.C_an.transpose();
    return vm;
  }

  void reset_position(const core::NavSample& m) {
    nav_.lat_rad = m.lat_rad;
    nav_.lon_rad = m.lon_rad;
    nav_.h_m = m.h_m;
    offset_position(nav_.lat_rad, nav_.lon_rad, nav_.h_m, m.q_an.toRotationMatrix() * lever_arm_lin_a_m_);
  }

  void report_s(InnovationRecord::Kind k, TimeNs t, const Vec3& nu, const Mat3& S, double nis,
                filter::UpdateOutcome o) const {
    if (!on_innovation) return;
    InnovationRecord r;
    r.kind = k;
    r.stamp_ns = t;
    r.nu = nu;
    r.S = S;
    r.nis = nis;
    r.applied = o == filter::UpdateOutcome::kApplied || o == filter::UpdateOutcome::kForced;
    on_innovation(r);
  }

  static bool apply(filter::UpdateOutcome o, StepEvents& ev) {
    if (o == filter::UpdateOutcome::kGated || o == filter::UpdateOutcome::kSingular) {
      ev.gated = true;
      return false;
    }
    if (o == filter::UpdateOutcome::kForced) ev.gated = true;
    return true;
  }

  void feedback() {
    Vec& x = ekf_.x();
    const Vec3 phi = x.template segment<3>(L::kPhi);
    const Vec3 dv = x.template segment<3>(L::kDv);
    nav_.q_bn = (core::rotvec_to_quat(phi) * nav_.q_bn).normalized();  // C_bn = exp([φ×]) C̃_bn
    ekf_.transform_block(L::kPhi, filter::attitude_reset_jacobian(phi));
    nav_.vel_n_mps -= dv;
    ba_ += x.template segment<3>(L::kAccelBias);
    bg_ += x.template segment<3>(L::kGyroBias);
    phi_removed_ += phi;
    dv_removed_ += dv;
    x.template head<12>().setZero();
  }

  void flush_propagation() {
    if (t_acc_ <= 0.0) return;
    const Top f = f_acc_ / t_acc_;
    Cov qc = qc_const_;  // the constant part, plus the attitude-dependent one averaged over the step
    qc.template topLeftCorner<filter::kDyn, filter::kDyn>() += qc_top_acc_ / t_acc_;
    const auto d = Model::discretise(f, qc, t_acc_, process_);
    ekf_.propagate(d);
    // the (δV, φ) columns of Φ(t, t0): Φ's other rows have no δV or φ columns (layout.hpp)
    if (since_init_valid_) phi_since_init_ = (d.phi_top.template leftCols<filter::kDyn>() * phi_since_init_).eval();
    if (!bridge_theta_.isZero(0.0) || !bridge_v_.isZero(0.0)) {
      const Mat3 C_bn = nav_.q_bn.toRotationMatrix();
      ekf_.add_noise(L::kPhi, C_bn * bridge_theta_.asDiagonal() * C_bn.transpose());
      ekf_.add_noise(L::kDv, C_bn * bridge_v_.asDiagonal() * C_bn.transpose());
      bridge_theta_.setZero();
      bridge_v_.setZero();
    }
    clear_accumulator();
  }
  void clear_accumulator() {
    f_acc_.setZero();
    qc_top_acc_.setZero();
    t_acc_ = 0.0;
  }

  /// ζ of a mounting exp([ζ_f×]) C̃_ab about the linearisation mounting, against the nominal one.
  Vec3 against_nominal(const Vec3& zeta_f) const {
    if (!cfg_.q_ab_initial) return zeta_f;
    return core::dcm_to_rotvec(core::rotvec_to_dcm(zeta_f) * C_ab_nom_ * C_ab_ref_.transpose());
  }

  /// The ζ_flex block is a resonance of the SIMU's outputs (AlignerConfig::vibration_is_sensor_output).
  bool sensor_output() const {
    return filter::kHasFlexRate<L> && cfg_.vibration_is_sensor_output && cfg_.flex_block_is_vibration;
  }

  /// The SIMU attitude as reported: the mechanised one, less the tracked output resonance
  /// u = C̃_bn ζ_flex (C_bn = exp([u×]) C̃_bn) when that is what the block carries.
  Quat reported_attitude() const {
    if constexpr (filter::kHasFlexRate<L>) {
      if (sensor_output()) {
        const Mat3 C_bn = nav_.q_bn.toRotationMatrix();
        const Vec3 u = C_bn * ekf_.x().template segment<3>(L::kZetaFlex);
        return Quat(core::rotvec_to_dcm(u) * C_bn).normalized();
      }
    }
    // the attitude the SIMU's raw increments carry on top of the denoised ones: C_bn exp([δ_b×])
    if (cfg_.denoised_motion_restored)
      return Quat(nav_.q_bn.toRotationMatrix() * core::rotvec_to_dcm(removed_motion_b_rad)).normalized();
    return nav_.q_bn;
  }
  /// Covariance of the reported attitude's error: P_φφ, or that of φ + C̃_bn ζ_flex, plus an
  /// untracked output disturbance's.
  Mat3 reported_phi_cov() const {
    const Cov& P = ekf_.P();
    Mat3 p = P.template block<3, 3>(L::kPhi, L::kPhi);
    if (cfg_.vibration_is_sensor_output) {
      const Mat3 C = nav_.q_bn.toRotationMatrix();
      p += C * output_disturbance_var_b_rad2.asDiagonal() * C.transpose();
    }
    if constexpr (filter::kHasFlexRate<L>) {
      if (sensor_output()) {
        const Mat3 C = nav_.q_bn.toRotationMatrix();
        const Mat3 pfp = C * P.template block<3, 3>(L::kZetaFlex, L::kPhi);
        p += C * P.template block<3, 3>(L::kZetaFlex, L::kZetaFlex) * C.transpose() + pfp + pfp.transpose();
      }
    }
    return p;
  }

  void zeta_estimate(Vec3& zeta, Mat3& pz) const {
    const Cov& P = ekf_.P();
    if constexpr (filter::kHasZeta<L>) {
      zeta = filter::AttitudeMatch::zeta<L>(ekf_.x());
      // the total mounting holds the vibration where the block is it; the part denoising took out
      // is the body turning against the smooth b frame: C_ab = exp(−[δ_b×]) C_ab,smooth
      if (cfg_.denoised_motion_restored && cfg_.flex_block_is_vibration) zeta -= removed_motion_b_rad;
      pz = P.template block<3, 3>(L::kZetaStat, L::kZetaStat);
      if (sensor_output()) {  // the block is not the mounting's: ζ is ζ_stat
        zeta = ekf_.x().template segment<3>(L::kZetaStat);
        return;
      }
      if constexpr (filter::kHasFlex<L>) {
        pz += P.template block<3, 3>(L::kZetaFlex, L::kZetaFlex) + P.template block<3, 3>(L::kZetaStat, L::kZetaFlex) +
              P.template block<3, 3>(L::kZetaFlex, L::kZetaStat);
      }
    } else {
      // V: the mounting follows from the SIMU attitude and the MINS attitude at the same time
      // tag, C_ab = C̃_nb C_an (error C_nb φ), ζ = log(C_ab C̃_abᵀ).
      const Mat3 C_ab = C_bn_last_.transpose() * C_an_last_;
      zeta = core::dcm_to_rotvec(C_ab * C_ab_nom_.transpose());
      pz = C_bn_last_.transpose() * P.template block<3, 3>(L::kPhi, L::kPhi) * C_bn_last_;
    }
  }

  const AlignerConfig& cfg_;
  const Mat3 C_ab_ref_;           // nominal mounting: estimates are reported against it
  const Mat3 C_ab_nom_;           // mounting the filter linearises about (nominal, or the prior's)
  const Vec3 lever_arm_lin_a_m_;  // lever arm the velocity match uses (nominal, or the prior's)
  const Vec3 zeta_offset_b_rad_;  // ζ of C_ab_nom_ against C_ab_ref_
  const TimeNs vel_period_;
  TimeNs att_period_;
  Mat3 R_v_a_, R_att_b_;          // measurement noise in the MINS / SIMU axes
  Mat3 R_v_a_cfg_, R_att_b_cfg_;  // as configured (set_extra_match_noise adds to these)
  filter::GateConfig vel_gate_, att_gate_;

  core::NavState nav_;
  core::ImuIncrement prev_;
  Vec3 ba_ = Vec3::Zero(), bg_ = Vec3::Zero();
  Vec3 phi_removed_ = Vec3::Zero(), dv_removed_ = Vec3::Zero();
  filter::Ekf<L> ekf_;
  Cov p0_ = Cov::Identity();
  Top f_acc_ = Top::Zero();
  filter::ProcessNoise process_;  // the configuration's, the ζ_flex block's set_vibration_modes
  Cov qc_const_;                  // Model::noise_cov_constant of process_
  Vec3 bridge_theta_ = Vec3::Zero(), bridge_v_ = Vec3::Zero();  // their variance, b axes, not in P yet
  Eigen::Matrix<double, filter::kDyn, filter::kDyn> qc_top_acc_ =
      Eigen::Matrix<double, filter::kDyn, filter::kDyn>::Zero();
  double t_acc_ = 0.0;
  TimeNs next_vel_ = kNever, next_att_ = kNever;
  Mat3 C_an_last_ = Mat3::Identity(), C_bn_last_ = Mat3::Identity();
  using Dyn = Eigen::Matrix<double, filter::kDyn, filter::kDyn>;
  Mat3 C_bn0_ = Mat3::Identity();         // C̃_bn at init
  Dyn phi_since_init_ = Dyn::Identity();  // (δV, φ) block of Φ(t, t0) while no update has happened
  bool since_init_valid_ = false;
  filter::AttitudeMatchMean att_window_;  // the samples of the current attitude-match interval
};

std::unique_ptr<EngineBase> make_engine_v15(const AlignerConfig& cfg);
std::unique_ptr<EngineBase> make_engine_vatt21(const AlignerConfig& cfg);
std::unique_ptr<EngineBase> make_engine_vatt18(const AlignerConfig& cfg);
std::unique_ptr<EngineBase> make_engine_vatt24(const AlignerConfig& cfg);
std::unique_ptr<EngineBase> make_engine_vatt30(const AlignerConfig& cfg);

}  // namespace tadds::pipeline::detail
