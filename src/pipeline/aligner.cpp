#include "tadds/pipeline/aligner.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <vector>

#include "engine.hpp"
#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/limits.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/filter/ekf.hpp"
#include "tadds/filter/measurements.hpp"
#include "tadds/filter/process_model.hpp"
#include "tadds/pipeline/nav_buffer.hpp"
#include "tadds/pipeline/vibration_meter.hpp"

namespace tadds::pipeline {

namespace {

using namespace detail;

// Attitude-match samples per cycle of a vibration mode carried as states below which the
// aligner warns (docs/filter.md, "Sampling").
constexpr double kModeSamplesPerCycle = 10.0;

std::unique_ptr<EngineBase> make_engine(StateModel m, const AlignerConfig& cfg) {
  switch (m) {
    case StateModel::kV15:
      return make_engine_v15(cfg);
    case StateModel::kVAtt21:
      return make_engine_vatt21(cfg);
    case StateModel::kVAtt18:
      return make_engine_vatt18(cfg);
    case StateModel::kVAtt24:
      return make_engine_vatt24(cfg);
    case StateModel::kVAtt30:
      return make_engine_vatt30(cfg);
    case StateModel::kAuto:
      break;
  }
  throw Error("aligner: unresolved state model");
}

void check_positive(double v, const char* name, bool allow_zero) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
    std::ostringstream os;
    os << "aligner config: " << name << " = " << v << " must be finite and " << (allow_zero ? ">= 0" : "> 0");
    throw Error(os.str());
  }
}

}  // namespace

StateModel resolve_state_model(filter::Variant v, StateModel m) {
  if (m != StateModel::kAuto) return m;
  switch (v) {
    case filter::Variant::kV:
      return StateModel::kV15;
    case filter::Variant::kVAtt:
      return StateModel::kVAtt21;
    case filter::Variant::kVAttWavelet:
      return StateModel::kVAtt18;
  }
  return StateModel::kVAtt21;
}

int state_count(StateModel m) {
  switch (m) {
    case StateModel::kV15:
      return filter::LayoutV::kN;
    case StateModel::kVAtt18:
      return filter::LayoutVAtt18::kN;
    case StateModel::kVAtt24:
      return filter::LayoutVAtt24::kN;
    case StateModel::kVAtt30:
      return filter::LayoutVAtt30::kN;
    case StateModel::kAuto:
    case StateModel::kVAtt21:
      break;
  }
  return filter::LayoutVAtt::kN;
}

std::optional<bool> resolve_denoise(filter::Variant v, DenoiseMode m) {
  switch (m) {
    case DenoiseMode::kModel:
      return v == filter::Variant::kVAttWavelet;
    case DenoiseMode::kOn:
      return true;
    case DenoiseMode::kOff:
      return false;
    case DenoiseMode::kAuto:
      break;
  }
  return std::nullopt;
}

void AlignerConfig::validate() const {
  filter.validate();
  if (denoise == DenoiseMode::kAuto) denoise_auto.validate();
  check_positive(vel_update_hz, "vel_update_hz", true);
  check_positive(att_update_hz, "att_update_hz", true);
  check_positive(att_rate_folded_hz, "att_rate_folded_hz", true);
  if (att_rate_folded_hz > 0.0 && att_match_mean)
    throw Error("aligner config: att_rate_folded_hz chooses a point match's rate, not att_match_mean's");
  check_positive(propagation_step_s, "propagation_step_s", true);
  check_positive(output_rate_hz, "output_rate_hz", true);
  check_positive(imu_rate_hz, "imu_rate_hz", true);
  check_positive(imu_max_fill_s, "imu_max_fill_s", true);
  check_positive(mins_max_gap_s, "mins_max_gap_s", false);
  check_positive(mins_wait_s, "mins_wait_s", true);
  check_positive(convergence_sigma_rad, "convergence_sigma_rad", false);
  check_positive(health_hold_s, "health_hold_s", true);
  if (!q_ab_nominal.coeffs().allFinite() || std::fabs(q_ab_nominal.norm() - 1.0) > 1e-6) {
    throw Error("aligner config: q_ab_nominal must be a unit quaternion");
  }
  if (!lever_arm_a_m.allFinite()) throw Error("aligner config: lever_arm_a_m must be finite");
  if (q_ab_initial && (!q_ab_initial->coeffs().allFinite() || std::fabs(q_ab_initial->norm() - 1.0) > 1e-6))
    throw Error("aligner config: q_ab_initial must be a unit quaternion");
  if (lever_arm_initial_a_m && !lever_arm_initial_a_m->allFinite())
    throw Error("aligner config: lever_arm_initial_a_m must be finite");
  if (!init_accel_bias_b_mps2.allFinite() || !init_gyro_bias_b_radps.allFinite())
    throw Error("aligner config: init_accel_bias_b_mps2 and init_gyro_bias_b_radps must be finite");
  const StateModel m = resolve_state_model(variant, model);
  const bool flex_state = m == StateModel::kVAtt21 || m == StateModel::kVAtt24 || m == StateModel::kVAtt30;
  if (flex_state && !(filter.init_flex_sigma_b_rad.minCoeff() > 0.0)) {
    throw Error(
        "aligner config: filter.init_flex_sigma_b_rad must be > 0 on every axis for the 21-, 24- and 30-state "
        "models (their P0 is singular otherwise; without flexure use the 18-state model)");
  }
  if (m == StateModel::kVAtt30 && (!(filter.init_lever_flex_sigma_a_m.minCoeff() > 0.0) ||
                                   !(filter.init_lever_flex_rate_sigma_a_mps.minCoeff() > 0.0) ||
                                   !(filter.process.lever_flex_beta_per_s.minCoeff() > 0.0))) {
    throw Error(
        "aligner config: the 30-state model needs filter.init_lever_flex_sigma_a_m, "
        "filter.init_lever_flex_rate_sigma_a_mps and filter.process.lever_flex_beta_per_s > 0 on every axis");
  }
  if (m == StateModel::kVAtt24 || m == StateModel::kVAtt30) {
    if (!(filter.init_flex_rate_sigma_b_radps.minCoeff() > 0.0) ||
        !(filter.process.flex2_beta_per_s.minCoeff() > 0.0)) {
      throw Error(
          "aligner config: the 24- and 30-state models need filter.init_flex_rate_sigma_b_radps > 0 and "
          "filter.process.flex2_beta_per_s > 0 on every axis (second-order flexure)");
    }
  }
  if (flex_block_is_vibration && !(m == StateModel::kVAtt24 || m == StateModel::kVAtt30))
    throw Error("aligner config: flex_block_is_vibration needs the 24- or 30-state model (the ζ_flex rate block)");
  if (vibration_is_sensor_output && !flex_block_is_vibration && !match_noise_from_data)
    throw Error(
        "aligner config: vibration_is_sensor_output needs the mode as states (flex_block_is_vibration) or the "
        "measured match noise (match_noise_from_data)");
  if (denoised_motion_restored && vibration_is_sensor_output)
    throw Error("aligner config: denoised_motion_restored and vibration_is_sensor_output exclude each other");
  if (!(removed_motion_tau_s > 0.0 && removed_motion_tau_s <= 100.0))
    throw Error(fmt::format("aligner config: removed_motion_tau_s {} s outside (0, 100]", removed_motion_tau_s));
  if (vibration_mode_from_data && (!match_noise_from_data || !(m == StateModel::kVAtt24 || m == StateModel::kVAtt30)))
    throw Error(
        "aligner config: vibration_mode_from_data needs match_noise_from_data (the meter) and the 24- or 30-state "
        "model (the ζ_flex rate block)");
}

// ---- the front end: input checks, gaps, denoiser, time alignment, health, output ----------------

struct Aligner::Impl {
  explicit Impl(const AlignerConfig& c)
      : cfg(c),
        model(resolve_state_model(c.variant, c.model)),
        denoise_on(resolve_denoise(c.variant, c.denoise)),
        nav([&] {
          NavBuffer::Config b;
          b.max_gap_s = c.mins_max_gap_s;
          return b;
        }()) {
    cfg.validate();
    cfg.q_ab_nominal.normalize();
    if (cfg.q_ab_initial) cfg.q_ab_initial->normalize();
    engine = make_engine(model, cfg);
    if (cfg.imu_rate_hz > 0.0) set_rate(cfg.imu_rate_hz);
  }

  AlignerConfig cfg;
  StateModel model;
  std::optional<bool> denoise_on;  // nullopt: kAuto, still probing
  std::unique_ptr<EngineBase> engine;
  std::optional<denoise::StreamingDenoiser> den;  // also while probing: it checks dt_s
  std::vector<core::ImuIncrement> probe_raw;      // kAuto: the raw samples the rule looks at
  std::optional<denoise::AutoDecision> decision;
  std::optional<VibrationMeter> vib;  // match_noise_from_data
  bool vib_in_p0 = false;             // its excess added to P0 since the last init
  bool warned_sparse_mode = false;
  bool att_rate_chosen = false;          // AlignerConfig::att_rate_folded_hz: decided (once)
  std::array<bool, 3> mode_in_states{};  // vibration_mode_from_data: the axis's mode is in ζ_flex since the last init
  TimeNs next_mode_ns = 0;               // when the modes are read off the meter again
  Vec3 declared_vel_var_b = Vec3::Zero();  // the installation's in SIMU axes: diag(C_ab diag(v) C_abᵀ)
  std::vector<core::ImuIncrement> den_out;
  NavBuffer nav;
  std::deque<core::ImuIncrement> pending;
  // denoised_motion_restored: the raw increments in the denoiser (their denoised twins come out
  // delay_samples() later, same stamps), δ_b after each denoised sample not yet processed, δ_b,
  // and its high-pass per sample exp(−1/(fs τ)) (the denoiser holds dt to 1/fs)
  std::deque<std::pair<TimeNs, Vec3>> raw_in_denoiser;
  std::deque<std::pair<TimeNs, Vec3>> removed_angle;
  Vec3 removed_b_rad = Vec3::Zero();
  Vec3 kept_slow_b_rad = Vec3::Zero();  // the denoised increments low-passed (removed_decay)
  bool kept_slow_started = false;       // from a segment's first increment on
  double removed_decay = 1.0;
  EstimateFn on_estimate;
  LogFn on_log;
  InnovationFn on_innovation;

  AlignerCounters counters;
  std::uint64_t imu_samples = 0;
  std::uint32_t imu_gaps = 0, bad_samples = 0;
  bool have_last = false;
  core::ImuIncrement last;
  // the error of bridging a gap of 1..kBridgeSpans samples (track_interpolation_error)
  std::array<Vec3, kBridgeSpans + 2> recent_w{}, recent_a{};  // rates of the last consecutive samples
  std::size_t recent_n = 0;
  BridgeNoise bridge_var_w{}, bridge_var_a{};  // [rad²/s²], [m²/s⁴]: per gap length, per axis
  std::array<std::uint64_t, kBridgeSpans> bridge_samples{};
  TimeNs nominal_dt_ns = 0;
  TimeNs now_ns = 0;  // stamp of the last SIMU sample processed
  bool stale = false;
  bool converged = false;
  bool warned_invalid_nav = false;
  std::array<std::optional<TimeNs>, 8> last_event;  // per health bit (bit index)
  std::uint32_t last_health = 0;
  std::optional<TimeNs> last_emitted_ns;  // stamp of the last estimate delivered
  // A gap bridged beyond the spans whose interpolation error is measured (its noise extrapolated):
  // the filter coasts from its start to its end, and CONVERGED is withheld until health_hold_s after.
  std::optional<std::pair<TimeNs, TimeNs>> long_bridge;
  // The estimate right after the last measurement update: the final one when the stream ends
  // between updates (its σ has not grown with the propagation since).
  std::uint64_t updates_seen = 0;
  std::optional<AlignmentEstimate> at_last_update;
  bool emitted_any = false;
  TimeNs next_out = kNever;
  std::uint64_t seq = 0;
  std::uint64_t log_count = 0;

  void log(LogLevel l, const std::string& msg) {
    ++log_count;
    if (on_log) on_log(l, msg);
  }
  /// Bad input: counted, flagged, logged (the first 20, then every 1000th).
  void bad(const std::string& what) {
    ++bad_samples;
    mark(kHealthBadInput);
    if (bad_samples <= 20 || bad_samples % 1000 == 0) {
      log(LogLevel::kWarn, "sensor " + std::to_string(cfg.sensor_id) + ": dropped " + what + " (" +
                               std::to_string(bad_samples) + " bad samples so far)");
    }
  }
  void mark(std::uint32_t bits) {
    for (int i = 0; i < 8; ++i) {
      if (bits & (1u << i)) last_event[i] = now_ns;
    }
  }

  void set_rate(double hz) {
    nominal_dt_ns = s_to_ns(1.0 / hz);
    if (cfg.match_noise_from_data && !vib) {
      VibrationMeter::Config vc;
      vc.fs_hz = hz;
      vc.estimate_mode = cfg.vibration_mode_from_data;
      vc.estimate_rectification = cfg.vibration_is_sensor_output;
      vc.bandpass_modes = cfg.vibration_is_sensor_output;
      if ((cfg.att_match_mean || choose_att_rate()) && cfg.att_update_hz > 0.0)
        vc.angle_mean_samples =
            std::clamp(static_cast<int>(std::lround(hz / cfg.att_update_hz)), 1, VibrationMeter::kMaxMean);
      if (choose_att_rate()) vc.probe_corner_hz = 0.25 * cfg.att_update_hz;  // decide_att_rate
      vib.emplace(vc);
      declared_vel_var_b = cfg.q_ab_nominal.toRotationMatrix().cwiseAbs2() * cfg.declared_vel_vibration_var_a_mps2;
    }
    removed_decay = std::exp(-1.0 / (hz * cfg.removed_motion_tau_s));
    if (denoise_on.value_or(true) && !den) {
      denoise::StreamingConfig sc = cfg.denoiser ? *cfg.denoiser : denoise::StreamingConfig::for_rate(hz);
      den.emplace(sc);
    }
  }
  /// The point match's rate is the data's to choose (AlignerConfig::att_rate_folded_hz).
  bool choose_att_rate() const {
    return cfg.match_noise_from_data && !cfg.att_match_mean && cfg.att_update_hz > 0.0 &&
           cfg.att_rate_folded_hz > cfg.att_update_hz && model != StateModel::kV15;
  }
  /// Once the meter is ready: does the vibration fold about the match rate? (AlignerConfig)
  void decide_att_rate() {
    att_rate_chosen = true;
    // above f_a/4 (the probe): what the match samples well or folds, not the flexure's tail
    // above the meter's corner, which would dominate a small vibration's ratio
    const double point = vib->probe_var_rad2().sum(), mean = vib->probe_mean_var_rad2().sum();
    const double ratio = point > 0.0 ? mean / point : 1.0;
    const double folds_below = 4.0 / (units::kPi * units::kPi);  // sinc²(½): a tone at the Nyquist frequency
    const bool folds = ratio < folds_below;
    if (folds) engine->set_att_update_hz(cfg.att_rate_folded_hz);
    log(LogLevel::kInfo,
        fmt::format("sensor {}: attitude match at {:g} Hz: the vibration above {:g} Hz ({:.3g} arcmin rms) {} "
                    "(variance of a {:g} Hz interval's mean / of a sample {:.3f}, {} {:.3f})",
                    cfg.sensor_id, folds ? cfg.att_rate_folded_hz : cfg.att_update_hz, 0.25 * cfg.att_update_hz,
                    units::to_arcmin(std::sqrt(point)),
                    folds ? "folds about the match rate" : "lies below the match rate's Nyquist frequency",
                    cfg.att_update_hz, ratio, folds ? "<" : ">=", folds_below));
  }
  /// More than 1.5 sample intervals between two samples (2 * step would overflow for long steps).
  bool is_gap(TimeNs step) const { return step > nominal_dt_ns + nominal_dt_ns / 2; }

  double delay_s() const { return den ? den->delay_s() : 0.0; }
  TimeNs nav_history_ns() const { return s_to_ns(delay_s() + cfg.mins_wait_s + 10.0); }

  static std::string describe(const core::ImuIncrement& s) {
    std::ostringstream os;
    os << "SIMU sample seq " << s.seq << " t=" << core::ns_to_s(s.stamp_ns) << " s";
    return os.str();
  }
  static std::string describe(const core::NavSample& s) {
    std::ostringstream os;
    os << "MINS sample seq " << s.seq << " t=" << core::ns_to_s(s.stamp_ns) << " s";
    return os.str();
  }

  bool push_nav(const core::NavSample& s) {
    if (const auto why = core::limits::check(s)) {
      bad(describe(s) + ": " + *why);
      return false;
    }
    const NavBuffer::PushResult r = nav.push(s);
    if (r != NavBuffer::PushResult::kAccepted) {
      bad(describe(s) + ": " + NavBuffer::describe(r));
      return false;
    }
    ++counters.nav_accepted;
    nav.discard_before(s.stamp_ns - nav_history_ns());  // bounded memory if the SIMU stream stops
    process_pending(false);
    return true;
  }

  bool push_imu(const core::ImuIncrement& in) {
    core::ImuIncrement s = in;
    s.status &= ~(kImuBridged | kImuBridgeGapMask);  // only the pipeline sets them
    if (const auto why = core::limits::check(s)) {
      bad(describe(s) + ": " + *why);
      return false;
    }
    if (s.status & kImuErrorBits) {
      bad(describe(s) + ": IMU status " + std::to_string(s.status) + " (saturation or sensor fault)");
      return false;
    }
    if (have_last) {
      if (s.stamp_ns == last.stamp_ns) {
        bad(describe(s) + ": duplicate time stamp");
        return false;
      }
      if (s.stamp_ns < last.stamp_ns) {
        bad(describe(s) + ": time stamp before the previous sample's (" + std::to_string(core::ns_to_s(last.stamp_ns)) +
            " s)");
        return false;
      }
      if (s.seq == last.seq) {
        bad(describe(s) + ": duplicate sequence number");
        return false;
      }
    }
    if (nominal_dt_ns == 0) set_rate(1.0 / s.dt_s);
    if (den) {
      // The denoiser needs dt_s = 1/fs (within its tolerance); a gap is handled below.
      core::ImuIncrement probe = s;
      if (have_last) probe.stamp_ns = last.stamp_ns + nominal_dt_ns;
      if (den->check(probe) == denoise::InputFault::kBadDt) {
        bad(describe(s) + ": interval dt_s = " + std::to_string(s.dt_s) + " s does not match the denoiser's rate");
        return false;
      }
    }
    if (have_last) {
      const TimeNs step = s.stamp_ns - last.stamp_ns;
      if (is_gap(step)) {
        ++imu_gaps;
        mark(kHealthImuGap);
        if (core::ns_to_s(step) <= cfg.imu_max_fill_s) {
          fill_gap(s, step);
        } else {
          log(LogLevel::kWarn, "sensor " + std::to_string(cfg.sensor_id) + ": SIMU gap of " +
                                   std::to_string(core::ns_to_s(step)) + " s before " + describe(s) +
                                   ": alignment restarts");
          restart();
        }
      } else if (s.seq != last.seq + 1) {
        ++imu_gaps;
        mark(kHealthImuGap);
      }
    }
    track_interpolation_error(s);
    feed(s);
    last = s;
    have_last = true;
    ++counters.imu_accepted;
    process_pending(false);
    return true;
  }

  /// The error bridging makes, learnt from the data: over the last consecutive samples, for each
  /// gap length k = 1..kBridgeSpans, the interior k samples' rates against the line between their
  /// neighbours, summed over the gap (the angle / velocity error of the gap is that sum × dt),
  /// squared and averaged over ~2 s, per axis. It holds the SIMU's vibration and noise that
  /// interpolation cannot know; the engine adds it to P for each bridged gap.
  void track_interpolation_error(const core::ImuIncrement& s) {
    const bool consecutive = have_last && s.seq == last.seq + 1 && !is_gap(s.stamp_ns - last.stamp_ns);
    if (!consecutive) recent_n = 0;
    recent_w[recent_n % recent_w.size()] = s.dtheta_b_rad / s.dt_s;
    recent_a[recent_n % recent_a.size()] = s.dv_b_mps / s.dt_s;
    ++recent_n;
    const auto at = [&](const auto& ring, std::size_t back) {  // back = 0: the newest
      return ring[(recent_n - 1 - back) % ring.size()];
    };
    for (std::size_t k = 1; k <= kBridgeSpans && recent_n >= k + 2; ++k) {
      const Vec3 w0 = at(recent_w, k + 1), w1 = at(recent_w, 0), a0 = at(recent_a, k + 1), a1 = at(recent_a, 0);
      Vec3 ew = Vec3::Zero(), ea = Vec3::Zero();
      for (std::size_t i = 1; i <= k; ++i) {  // interior sample i after the first end point
        const double u = static_cast<double>(i) / static_cast<double>(k + 1);
        ew += at(recent_w, k + 1 - i) - (w0 + u * (w1 - w0));
        ea += at(recent_a, k + 1 - i) - (a0 + u * (a1 - a0));
      }
      auto& vw = bridge_var_w[k - 1];
      auto& va = bridge_var_a[k - 1];
      // the mean of the first squares until ~2 s of them, then exponential with ~2 s memory
      const double n = static_cast<double>(++bridge_samples[k - 1]);
      if (n == 1.0) {  // (the arrays are not zero-initialised)
        vw = ew.cwiseAbs2();
        va = ea.cwiseAbs2();
      } else {
        const double alpha = std::max(1.0 / n, std::min(1.0, s.dt_s / 2.0));
        vw += alpha * (ew.cwiseAbs2() - vw);
        va += alpha * (ea.cwiseAbs2() - va);
      }
    }
  }

  /// Bridges a gap by increments interpolated between the samples on either side, marked
  /// kImuBridged: the engine adds the interpolation error (track_interpolation_error) to P.
  void fill_gap(const core::ImuIncrement& s, TimeNs step) {
    engine->set_bridge_noise(bridge_var_w, bridge_var_a);
    const long k = std::lround(static_cast<double>(step) / static_cast<double>(nominal_dt_ns)) - 1;
    if (k > static_cast<long>(kBridgeSpans)) long_bridge = std::make_pair(last.stamp_ns, s.stamp_ns);
    const double dt = core::ns_to_s(step) / static_cast<double>(k + 1);
    const Vec3 w0 = last.dtheta_b_rad / last.dt_s, w1 = s.dtheta_b_rad / s.dt_s;
    const Vec3 a0 = last.dv_b_mps / last.dt_s, a1 = s.dv_b_mps / s.dt_s;
    for (long i = 1; i <= k; ++i) {
      const double u = static_cast<double>(i) / static_cast<double>(k + 1);
      core::ImuIncrement f;
      f.stamp_ns = last.stamp_ns + static_cast<TimeNs>(std::llround(static_cast<double>(step) * u));
      f.dt_s = dt;
      f.dtheta_b_rad = (w0 + u * (w1 - w0)) * dt;
      f.dv_b_mps = (a0 + u * (a1 - a0)) * dt;
      f.seq = last.seq;
      f.status = kImuBridged;
      if (i == 1) f.status |= static_cast<std::uint32_t>(std::min<long>(k, 127)) << 24;
      feed(f);
      ++counters.imu_filled;
    }
  }

  /// DenoiseMode::kAuto: the rule on the probe, then the probe through the decided path.
  void decide() {
    decision = denoise::decide_denoise(probe_raw, den->config().cascade, cfg.filter.process.gyro_radps_rthz,
                                       cfg.filter.process.accel_mps2_rthz, cfg.denoise_auto);
    denoise_on = decision->on;
    log(LogLevel::kInfo, "sensor " + std::to_string(cfg.sensor_id) + ": " + decision->describe());
    if (!decision->on) den.reset();
    std::vector<core::ImuIncrement> held;
    held.swap(probe_raw);
    for (const core::ImuIncrement& s : held) feed(s);
  }
  /// The end of a segment (restart, finish) before the probe is full decides on what there is.
  void decide_if_probing() {
    if (!denoise_on && den && !probe_raw.empty()) decide();
  }

  void feed(const core::ImuIncrement& s) {
    if (!denoise_on && den) {
      probe_raw.push_back(s);
      if (static_cast<double>(probe_raw.size()) >= cfg.denoise_auto.probe_s * den->config().cascade.fs_hz) decide();
      return;
    }
    if (!den) {
      pending.push_back(s);
      return;
    }
    den_out.clear();
    try {
      den->push(s, den_out);
    } catch (const Error& e) {  // checked above; a fault here would be a denoiser bug: report it
      log(LogLevel::kError,
          "sensor " + std::to_string(cfg.sensor_id) + ": denoiser refused " + describe(s) + ": " + e.what());
      return;
    }
    if (cfg.denoised_motion_restored) raw_in_denoiser.emplace_back(s.stamp_ns, s.dtheta_b_rad);
    take_denoised();
  }

  /// den_out to pending; with denoised_motion_restored, δ_b ← a δ_b + (dθ_raw − dθ_denoised),
  /// a = exp(−dt/τ): the removed band (above the cascade's edges, ~10 Hz and up) passes, the noise
  /// its thresholds take below them does not accumulate.
  void take_denoised() {
    if (cfg.denoised_motion_restored) {
      for (const core::ImuIncrement& d : den_out) {
        while (!raw_in_denoiser.empty() && raw_in_denoiser.front().first < d.stamp_ns) raw_in_denoiser.pop_front();
        Vec3 r = Vec3::Zero();
        if (!raw_in_denoiser.empty() && raw_in_denoiser.front().first == d.stamp_ns) {
          r = raw_in_denoiser.front().second - d.dtheta_b_rad;
          raw_in_denoiser.pop_front();
        }
        removed_b_rad = removed_decay * removed_b_rad + r;
        removed_angle.emplace_back(d.stamp_ns, removed_b_rad);
      }
    }
    pending.insert(pending.end(), den_out.begin(), den_out.end());
  }

  // A segment ends (the end of the stream, or a gap too long to bridge) with samples still inside
  // the cascade's look-ahead. Their output needs samples that never came: the batch transform's
  // mirrored right boundary would invent them, and under strong vibration the error of those last
  // outputs is many times the filter's σ. So they are not used: the segment's last estimate is at
  // the last sample whose look-ahead arrived, denoise_delay_s before the newest input.
  void end_denoiser_segment(const char* at) {
    if (!den) return;
    const std::size_t left = den->segment_samples() - den->segment_emitted();
    if (left > 0) {
      log(LogLevel::kInfo,
          fmt::format("sensor {}: the last {} SIMU samples ({:.3f} s) before {} stay in the "
                      "denoiser's look-ahead (their output needs later samples): not used",
                      cfg.sensor_id, left,
                      static_cast<double>(left) * den->delay_s() / static_cast<double>(den->delay_samples()), at));
    }
    den->reset();
    raw_in_denoiser.clear();  // a new segment: the high-pass starts again
    removed_b_rad.setZero();
    kept_slow_started = false;
  }

  void restart() {
    decide_if_probing();
    end_denoiser_segment("the gap");
    process_pending(true);
    engine->initialized = false;
    at_last_update.reset();
    ++counters.restarts;
  }

  void process_pending(bool final) {
    const TimeNs wait = s_to_ns(cfg.mins_wait_s);
    while (!pending.empty()) {
      const core::ImuIncrement s = pending.front();
      core::NavSample m;
      const NavBuffer::Lookup look = nav.at(s.stamp_ns, m);
      if (look == NavBuffer::Lookup::kNotYet && !final && pending.back().stamp_ns - s.stamp_ns < wait) break;
      process_one(s, look == NavBuffer::Lookup::kOk ? &m : nullptr);
      nav.discard_before(s.stamp_ns);
      pending.pop_front();
    }
  }

  void process_one(const core::ImuIncrement& sample, const core::NavSample* m) {
    core::ImuIncrement s = sample;
    now_ns = s.stamp_ns;
    if (cfg.denoised_motion_restored) {
      while (!removed_angle.empty() && removed_angle.front().first < s.stamp_ns) removed_angle.pop_front();
      const bool have = !removed_angle.empty() && removed_angle.front().first == s.stamp_ns;
      const Vec3 removed_prev = kept_slow_started ? engine->removed_motion_b_rad : Vec3::Zero();  // δ of a segment
      engine->removed_motion_b_rad = have ? removed_angle.front().second : Vec3::Zero();
      if (have) {
        removed_angle.pop_front();
        // the reported attitude is C̃_bn exp([δ×]): the filter's frame must not pick up the coning
        // between the kept and the removed motion (for a resonance of a few arcmin that straddles
        // the cascade's edge, a random walk of the order of a tactical gyro's white noise). Only
        // the kept increment's part above the high-pass cones: its slow part against δ would just
        // turn the restore's own errors into the filter's frame.
        const Vec3 r = engine->removed_motion_b_rad - removed_decay * removed_prev;
        kept_slow_b_rad = kept_slow_started ? removed_decay * kept_slow_b_rad + (1.0 - removed_decay) * s.dtheta_b_rad
                                            : s.dtheta_b_rad;
        kept_slow_started = true;
        s.dtheta_b_rad += core::split_coning(s.dtheta_b_rad - kept_slow_b_rad, removed_prev, r);
      }
    }
    stale = m == nullptr;
    if (!engine->initialized) {
      if (m == nullptr || (m->validity & kNavNeededForInit) != kNavNeededForInit) {
        ++counters.imu_before_init;
        if (m != nullptr && !warned_invalid_nav) {
          warned_invalid_nav = true;
          log(LogLevel::kWarn, "sensor " + std::to_string(cfg.sensor_id) +
                                   ": cannot initialise: the MINS data lacks position, velocity, attitude or body "
                                   "rate (validity " +
                                   std::to_string(m->validity) + "); waiting for a complete solution");
        }
        return;
      }
      engine->init(s, *m);
      vib_in_p0 = false;
      mode_in_states = {};
      next_mode_ns = now_ns;
      next_out = period_ns(cfg.output_rate_hz) ? now_ns : kNever;
      log(LogLevel::kInfo, "sensor " + std::to_string(cfg.sensor_id) +
                               ": alignment initialised from the MINS at t=" + std::to_string(core::ns_to_s(now_ns)) +
                               " s (" + variant_name(cfg.variant) + ", " + std::to_string(state_count(model)) +
                               " states" + (cfg.q_ab_initial ? ", from an earlier estimate" : "") + ")");
    } else {
      if (vib) {
        vib->push(s);
        // a match with the installation's R before the meter knows better would teach the filter
        // more than the data holds (measured: the gyro bias's RMS/σ 5 instead of 3 at 10 s)
        engine->hold_updates = !vib->ready();
        if (!att_rate_chosen && vib->ready() && choose_att_rate()) decide_att_rate();
        if (vib->ready()) {
          // what the data shows beyond the installation's vibration, already in R
          const Vec3 att = (vib->angle_var_rad2() - cfg.declared_att_vibration_var_b_rad2).cwiseMax(0.0);
          Vec3 att_r = ((cfg.att_match_mean ? vib->angle_mean_var_rad2() : vib->angle_var_rad2()) -
                        cfg.declared_att_mean_vibration_var_b_rad2)
                           .cwiseMax(0.0);
          if (cfg.vibration_mode_from_data) {
            // the mode each axis shows, as states (ζ_flex) instead of R, read again every 0.5 s
            // as the meter's mean grows
            if (now_ns >= next_mode_ns) {
              next_mode_ns = now_ns + s_to_ns(0.5);
              const auto modes = vib->angular_modes();
              std::array<bool, 3> restart{};
              for (std::size_t ax = 0; ax < 3; ++ax) {
                restart[ax] = modes[ax].valid && !mode_in_states[ax];
                if (restart[ax]) {
                  mode_in_states[ax] = true;
                  log(LogLevel::kInfo,
                      fmt::format("sensor {}: axis {} vibrates at {:.2f} Hz (damping {:.3f}, {:.3g} arcmin): carried "
                                  "as states",
                                  cfg.sensor_id, "xyz"[ax], modes[ax].frequency_hz, modes[ax].damping,
                                  units::to_arcmin(modes[ax].sigma_rad)));
                  // between sparse samples the two-state model has to predict a band it only
                  // approximates (measured: 2.5 samples a cycle left σ 1.5× too large)
                  const double per_cycle = cfg.att_update_hz / modes[ax].frequency_hz;
                  if (cfg.att_update_hz > 0.0 && per_cycle < kModeSamplesPerCycle && !warned_sparse_mode) {
                    warned_sparse_mode = true;
                    log(LogLevel::kWarn,
                        fmt::format("sensor {}: the attitude match at {:g} Hz samples that mode {:.1f} times a cycle; "
                                    "a mode carried as states wants {:g} or more (filter.att_rate_hz, e.g. every "
                                    "MINS solution)",
                                    cfg.sensor_id, cfg.att_update_hz, per_cycle, kModeSamplesPerCycle));
                  }
                }
              }
              engine->set_vibration_modes(modes, restart);
            }
            // the meter's angle above f_c is that mode's (σ was read off it)
            for (int ax = 0; ax < 3; ++ax)
              if (mode_in_states[static_cast<std::size_t>(ax)]) att_r[ax] = 0.0;
          }
          // an untracked disturbance of the outputs is in the reported attitude's error
          if (cfg.vibration_is_sensor_output) {
            Vec3 d = att;
            for (int ax = 0; ax < 3; ++ax)
              if (mode_in_states[static_cast<std::size_t>(ax)]) d[ax] = 0.0;
            engine->output_disturbance_var_b_rad2 = d;
            // and what its integration rectifies into a random walk of attitude and velocity
            engine->set_extra_process_noise(vib->coning_psd_rad2ps(), vib->sculling_psd_m2ps3());
          }
          const Vec3 vel = (vib->vel_var_mps2() - declared_vel_var_b).cwiseMax(0.0);
          engine->set_extra_match_noise(att_r, vel);
          // and in φ(0), δV(0): the vibration at t0 (a point value) went into the initial attitude
          // and velocity
          if (!vib_in_p0) vib_in_p0 = engine->add_initial_noise(att, vel);
        }
      }
      const StepEvents ev = engine->step(s, m);
      ++imu_samples;
      if (ev.gated) mark(kHealthInnovationGated);
      if (ev.vel_skipped_invalid && !warned_invalid_nav) {
        warned_invalid_nav = true;
        log(LogLevel::kWarn, "sensor " + std::to_string(cfg.sensor_id) +
                                 ": velocity updates skipped: the MINS data lacks position, velocity, attitude or "
                                 "body rate (validity bits); the lever-arm compensation needs all four");
      }
      if (ev.covariance_fault) {
        mark(kHealthCovarianceFault);
        ++counters.covariance_faults;
        log(LogLevel::kWarn, "sensor " + std::to_string(cfg.sensor_id) +
                                 ": covariance lost positive definiteness at t=" +
                                 std::to_string(core::ns_to_s(now_ns)) + " s (repaired)");
      }
    }
    if (stale) ++counters.coast_samples;
    bool due = false;
    if (now_ns >= next_out) {
      due = true;
      next_out = next_multiple_after(now_ns, period_ns(cfg.output_rate_hz));
    }
    // convergence is judged on the output grid only: between two attitude updates the σ of
    // ζ_stat + ζ_flex grows with the flexure's process noise (a 20 Hz sawtooth)
    if (due || !engine->initialized || period_ns(cfg.output_rate_hz) == 0) update_converged();
    const std::uint32_t h = health();
    if (engine->initialized) {
      const std::uint64_t updates = engine->vel_c.applied + engine->att_c.applied;
      if (updates != updates_seen) {
        updates_seen = updates;
        at_last_update = build(h);
      }
    }
    if (due || h != last_health || !emitted_any) emit(h);
  }

  /// The filter coasts: no MINS to match, or inside (or health_hold_s after) a long bridged gap.
  bool coasting() const {
    if (stale) return true;
    return long_bridge && now_ns > long_bridge->first && now_ns <= long_bridge->second + s_to_ns(cfg.health_hold_s);
  }

  /// CONVERGED with hysteresis: set when the mounting σ drops below the threshold, cleared only
  /// when it rises above 1.25 times it (σ breathes with the flexure; no chattering of the bit).
  void update_converged() {
    if (!engine->initialized) {
      converged = false;
      return;
    }
    const double sig = engine->mount_sigma_max();
    if (sig < cfg.convergence_sigma_rad) converged = true;
    if (sig > 1.25 * cfg.convergence_sigma_rad) converged = false;
  }

  std::uint32_t health() const {
    std::uint32_t h = 0;
    if (converged && !coasting()) h |= kHealthConverged;
    if (stale) h |= kHealthMinsStale;
    const TimeNs hold = s_to_ns(cfg.health_hold_s);
    for (int i = 0; i < 8; ++i) {
      const std::uint32_t bit = 1u << i;
      if ((bit & kHealthFaultMask) && !(bit & kHealthMinsStale) && last_event[i] && now_ns - *last_event[i] <= hold) {
        h |= bit;
      }
    }
    if (h & kHealthFaultMask) h |= kHealthDegraded;
    if (cfg.q_ab_initial) h |= kHealthWarmStart;
    return h;
  }

  AlignmentEstimate build(std::uint32_t h) const {
    AlignmentEstimate e;
    e.sensor_id = cfg.sensor_id;
    e.seq = seq;
    e.stamp_ns = now_ns;
    e.variant = static_cast<FilterVariant>(static_cast<std::uint32_t>(cfg.variant));
    if (engine->initialized) engine->fill(e);
    e.vel_innov_nis = engine->vel_c.last_nis;
    e.att_innov_nis = engine->att_c.last_nis;
    e.vel_updates = static_cast<std::uint32_t>(engine->vel_c.applied);
    e.att_updates = static_cast<std::uint32_t>(engine->att_c.applied);
    e.vel_rejected = static_cast<std::uint32_t>(engine->vel_c.rejected);
    e.att_rejected = static_cast<std::uint32_t>(engine->att_c.rejected);
    e.imu_samples = imu_samples;
    e.imu_gaps = imu_gaps;
    e.bad_samples = bad_samples;
    e.denoise_delay_s = delay_s();
    e.health = h;
    return e;
  }

  void emit(std::uint32_t h) {
    last_health = h;
    emitted_any = true;
    if (!engine->initialized) return;
    const AlignmentEstimate e = build(h);
    deliver(e);
  }

  void deliver(const AlignmentEstimate& e) {
    last_emitted_ns = e.stamp_ns;
    ++seq;
    ++counters.estimates;
    if (on_estimate) on_estimate(e);
  }

  void finish() {
    decide_if_probing();
    end_denoiser_segment("the end of the stream");
    process_pending(true);
    // The final estimate is the one right after the last measurement update, unless one delivered
    // is as late already: a stream ending between updates (its last samples lost, or just the
    // phase of the end) must not leave a last state whose σ grew with the propagation since.
    if (!engine->initialized) return;
    if (!last_emitted_ns) {
      emit(health());
    } else if (at_last_update && at_last_update->stamp_ns > *last_emitted_ns) {
      AlignmentEstimate e = *at_last_update;
      e.seq = seq;
      deliver(e);
    }
  }
};

Aligner::Aligner(const AlignerConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) {}
Aligner::~Aligner() = default;
Aligner::Aligner(Aligner&&) noexcept = default;
Aligner& Aligner::operator=(Aligner&&) noexcept = default;

void Aligner::set_estimate_callback(EstimateFn fn) {
  impl_->on_estimate = std::move(fn);
}
void Aligner::set_log_callback(LogFn fn) {
  impl_->on_log = std::move(fn);
}
void Aligner::set_innovation_callback(InnovationFn fn) {
  impl_->on_innovation = std::move(fn);
  impl_->engine->on_innovation = impl_->on_innovation;
}
bool Aligner::push_nav(const core::NavSample& s) {
  return impl_->push_nav(s);
}
bool Aligner::push_imu(const core::ImuIncrement& s) {
  return impl_->push_imu(s);
}
void Aligner::finish() {
  impl_->finish();
}
void Aligner::reset() {
  Impl& i = *impl_;
  if (i.den) i.den->reset();
  if (i.vib) i.vib->reset();
  i.probe_raw.clear();
  i.pending.clear();
  i.raw_in_denoiser.clear();
  i.removed_angle.clear();
  i.removed_b_rad.setZero();
  i.kept_slow_started = false;
  i.nav.clear();
  i.have_last = false;
  i.engine->initialized = false;
  i.stale = false;
  ++i.counters.restarts;
}
void Aligner::raise_health(std::uint32_t bits) {
  impl_->mark(bits & kHealthFaultMask & ~kHealthMinsStale);
}
bool Aligner::initialized() const {
  return impl_->engine->initialized;
}
AlignmentEstimate Aligner::estimate() const {
  return impl_->build(impl_->health());
}
FilterSnapshot Aligner::snapshot() const {
  return impl_->engine->initialized ? impl_->engine->snapshot() : FilterSnapshot{};
}
const AlignerCounters& Aligner::counters() const {
  return impl_->counters;
}
double Aligner::denoise_delay_s() const {
  return impl_->delay_s();
}
std::optional<bool> Aligner::denoise_active() const {
  return impl_->denoise_on;
}
const std::optional<denoise::AutoDecision>& Aligner::denoise_decision() const {
  return impl_->decision;
}
StateModel Aligner::state_model() const {
  return impl_->model;
}
const AlignerConfig& Aligner::config() const {
  return impl_->cfg;
}

void run_offline(Aligner& a, const std::vector<core::NavSample>& nav, const std::vector<core::ImuIncrement>& imu) {
  std::size_t i = 0, j = 0;
  while (i < nav.size() || j < imu.size()) {
    if (j >= imu.size() || (i < nav.size() && nav[i].stamp_ns <= imu[j].stamp_ns)) {
      a.push_nav(nav[i++]);
    } else {
      a.push_imu(imu[j++]);
    }
  }
  a.finish();
}

}  // namespace tadds::pipeline
