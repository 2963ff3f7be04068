#pragma once
// pipeline::Aligner — transfer alignment of ONE SIMU to the MINS: the one place where the
// streaming denoiser, the SIMU strapdown mechanization and the error-state filter meet
// (docs/filter.md; README "Architecture"). The offline CLI, the Monte Carlo study and the DDS
// alignment participant all drive it the same way:
//
//   Aligner a(cfg);
//   a.set_estimate_callback([](const AlignmentEstimate& e) { ... });   // optional
//   a.push_nav(nav_sample);  a.push_imu(imu_sample);   // any interleaving, each stream in time order
//   a.finish();                                         // end of input (offline): process all
//
// Data path per SIMU sample: input checks (NaN, dt, status bits, time backwards, duplicates:
// rejected and counted; gaps: counted, bridged by interpolated increments up to imu_max_fill_s,
// longer ones restart the alignment) → streaming denoiser (V&ATT+wavelet; fixed delay, the sample
// keeps its time stamp) → wait for MINS data covering its time stamp (at most mins_wait_s of SIMU
// time, then coast) → mechanization with the bias estimates removed → covariance propagation →
// velocity update (1 Hz) and attitude update (20 Hz) against MINS data interpolated to the SAME
// time stamp → closed-loop feedback → estimate out (output_rate_hz, and whenever the health bits
// change).
//
// Closed loop: after each update φ (into the SIMU attitude), δV (into its velocity) and the
// accelerometer and gyro biases (removed from every later increment) are fed back and their
// states reset to zero; P is kept (reset Jacobian ≈ I for small corrections). ζ and δr stay
// states: they are parameters of the measurement models, not of the mechanization, and ζ is
// defined against the FIXED nominal mounting, so its estimate is directly the reported mounting
// correction. The SIMU position is not a state: it is reset from the MINS position plus the
// nominal lever arm at every velocity-update time (it only feeds gravity and the earth rates).
//
// Determinism: the result depends only on the samples' values and time stamps, never on wall-clock
// time or on how the two streams interleave — provided the SIMU stream does not run more than
// mins_wait_s (of SIMU time, after the denoiser) ahead of the MINS stream; beyond that the filter
// coasts over the samples concerned and flags MINS_STALE.
//
// Not thread-safe: one thread (or one lock) per Aligner. No exceptions during operation: bad data
// is counted and reported via the log callback; only the constructor throws (bad configuration).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tadds/core/mechanization.hpp"
#include "tadds/core/types.hpp"
#include "tadds/core/units.hpp"
#include "tadds/denoise/auto_rule.hpp"
#include "tadds/denoise/streaming.hpp"
#include "tadds/filter/config.hpp"
#include "tadds/filter/layout.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::pipeline {

/// Which state model the filter runs. kAuto: the variant's own (V → 15, V&ATT → 21,
/// V&ATT+wavelet → 18). The others exist for studies (e.g. the 18-state model on raw data) and
/// for V&ATT with the wing model's flexure: second-order angular flexure (kVAtt24,
/// filter::LayoutVAtt24), and also the lever arm's linear flexure (kVAtt30, filter::LayoutVAtt30).
enum class StateModel { kAuto, kV15, kVAtt21, kVAtt18, kVAtt24, kVAtt30 };
/// Whether the SIMU data is denoised. kModel: the variant's own choice (on for V&ATT+wavelet only);
/// kAuto: decided from the first AlignerConfig::denoise_auto.probe_s of raw data by
/// denoise::decide_denoise (the power above the cascade's edges against the sensor's white noise);
/// the filter starts on the decided stream once the probe is full.
enum class DenoiseMode { kModel, kOn, kOff, kAuto };

struct AlignerConfig {
  std::uint32_t sensor_id = 0;
  filter::Variant variant = filter::Variant::kVAtt;
  StateModel model = StateModel::kAuto;
  DenoiseMode denoise = DenoiseMode::kModel;
  denoise::AutoRuleConfig denoise_auto;  ///< the rule of DenoiseMode::kAuto
  /// Streaming denoiser; nullopt: denoise::StreamingConfig::for_rate(SIMU rate).
  std::optional<denoise::StreamingConfig> denoiser;

  core::Quat q_ab_nominal = core::Quat::Identity();  ///< nominal mounting a->b (C̃_ab)
  core::Vec3 lever_arm_a_m = core::Vec3::Zero();     ///< nominal lever arm r^a of the SIMU
  /// A start from an earlier estimate (warm start, resume; config::StationPrior): the filter
  /// linearises about this mounting and lever arm instead of the nominal ones (their 1σ are in
  /// `filter`), and removes these bias estimates from the first sample on. ζ and δr are still
  /// reported against the nominal values above, so a warm-started estimate means what a cold one
  /// does; the estimates carry HEALTH_WARM_START.
  std::optional<core::Quat> q_ab_initial;
  std::optional<core::Vec3> lever_arm_initial_a_m;
  core::Vec3 init_accel_bias_b_mps2 = core::Vec3::Zero();
  core::Vec3 init_gyro_bias_b_radps = core::Vec3::Zero();

  filter::FilterConfig filter;
  /// Match noise from the data (VibrationMeter): once the meter is ready, the attitude and velocity
  /// matches' R are those of `filter` plus what the measured variance above the meter's corner
  /// exceeds what the installation's model already holds there (the `declared_*` terms: its
  /// vibration modes, in `filter`'s R, and its flexure, in states or R, as the meter sees them).
  bool match_noise_from_data = false;
  /// The attitude match on the mean of the match interval's samples (SIMU axes) instead of its last
  /// sample: a vibration at the match rate or its multiples averages out instead of aliasing to a
  /// bias, and R (`filter.att_meas_sigma_b_rad`, the meter) is the variance of that mean.
  bool att_match_mean = false;
  /// With match_noise_from_data, a point match and a value > att_update_hz: the rate is chosen
  /// once the vibration meter is ready, before the first update. The meter's variance of the mean
  /// of a match interval's samples against that of a point sample, both above f_a/4 (its probe:
  /// not the flexure's tail), is for a tone at f sinc²(f/f_a) (f_a = att_update_hz): at or above
  /// sinc²(½) = 4/π² the vibration lies below f_a's Nyquist frequency and the samples see it as it
  /// is (the match stays at att_update_hz); below, it folds about f_a towards zero frequency,
  /// where white R cannot describe it (measured: RMS/σ up to 1.6 at 20 Hz), and the match runs at
  /// this rate (every MINS solution) instead. Logged either way.
  double att_rate_folded_hz = 0.0;
  /// With match_noise_from_data and a ζ_flex rate block (24, 30 states, a rigid structure): the
  /// angular resonance the meter finds on an axis (VibrationMeter::angular_modes, read again every
  /// 0.5 s) becomes that axis's ζ_flex block (Engine::set_vibration_modes) instead of R.
  bool vibration_mode_from_data = false;
  /// The ζ_flex block of the 24/30-state model carries a vibration mode, not the flexure
  /// (filter.vibration_states on or measured).
  bool flex_block_is_vibration = false;
  /// The vibration is a disturbance of the SIMU's outputs, not mounting motion: the attitude match
  /// sees φ + C̃_bn ζ either way, so it is part of the SIMU's attitude error. Tracked in the ζ_flex
  /// block (flex_block_is_vibration), u = C̃_bn ζ_flex: estimates and snapshots report the
  /// attitude exp([u×]) C̃_bn with φ + u's covariance, and the mounting as ζ_stat alone. Not tracked
  /// (the meter's excess, match_noise_from_data): its variance is added to the reported φ's. The
  /// modes read off the data are then band-pass resonances (VibrationMeter::Config::bandpass_modes:
  /// no power at zero frequency).
  bool vibration_is_sensor_output = false;
  /// The vibration is the SIMU's motion: what denoising takes out of its increments (raw − denoised,
  /// integrated to an angle δ_b and high-passed with removed_motion_tau_s) is given back to the
  /// reported attitude, C_bn = C̃_bn exp([δ_b×]), and, where the ζ_flex block is the vibration
  /// (flex_block_is_vibration), to the total mounting, ζ − δ_b. The filter itself runs on the
  /// denoised data; δ_b's own error (the sensor noise above the cascade's edges, integrated) is not
  /// in σ. No effect without denoising.
  bool denoised_motion_restored = false;
  double removed_motion_tau_s = 0.5;  ///< the high-pass of δ_b [s]: the removed band lies above ~10 Hz
  core::Vec3 declared_att_vibration_var_b_rad2 = core::Vec3::Zero();  ///< angle above the corner [rad²]
  /// The same for the mean of a match interval's samples (= the above without att_match_mean).
  core::Vec3 declared_att_mean_vibration_var_b_rad2 = core::Vec3::Zero();
  core::Vec3 declared_vel_vibration_var_a_mps2 = core::Vec3::Zero();  ///< velocity above the corner [m²/s²]

  double vel_update_hz = 1.0;       ///< velocity-matching rate (0: off)
  double att_update_hz = 20.0;      ///< attitude-matching rate (0: off; ignored by V)
  double propagation_step_s = 0.0;  ///< covariance propagation step (0: every SIMU sample)
  double output_rate_hz = 10.0;     ///< estimates per second of SIMU time (0: on health changes only)

  double imu_rate_hz = 0.0;                           ///< nominal SIMU rate (0: from the first sample's dt_s)
  double imu_max_fill_s = 0.25;                       ///< gaps up to this are bridged; longer ones restart
  double mins_max_gap_s = 0.1;                        ///< MINS interpolation across time steps up to this
  double mins_wait_s = 1.0;                           ///< SIMU data waits at most this long for MINS data, then coasts
  double convergence_sigma_rad = units::arcmin(1.0);  ///< CONVERGED below this mounting σ (cleared above 1.25×)
  double health_hold_s = 2.0;                         ///< event bits (gap, gated, bad input, fault) stay set this long

  /// Throws tadds::Error naming the field.
  void validate() const;
};

/// Counters beyond those carried by AlignmentEstimate.
struct AlignerCounters {
  std::uint64_t imu_accepted = 0;     ///< SIMU input samples accepted
  std::uint64_t imu_filled = 0;       ///< increments synthesised to bridge gaps
  std::uint64_t imu_before_init = 0;  ///< SIMU samples dropped before initialisation (no MINS data yet)
  std::uint64_t nav_accepted = 0;     ///< MINS solutions accepted
  std::uint64_t coast_samples = 0;    ///< SIMU samples processed without MINS data
  std::uint64_t restarts = 0;         ///< alignment restarts (long SIMU gaps, reset())
  std::uint64_t covariance_faults = 0;
  std::uint64_t vel_forced = 0;  ///< velocity updates forced through the gate (see filter/ekf.hpp)
  std::uint64_t att_forced = 0;
  std::uint64_t estimates = 0;  ///< estimates delivered to the callback
};

enum class LogLevel { kInfo, kWarn, kError };

/// Internal state for evaluation (Monte Carlo truth comparisons, NEES); not part of the DDS type.
struct FilterSnapshot {
  core::TimeNs stamp_ns = 0;
  core::NavState nav;                                 ///< corrected SIMU navigation state
  core::Vec3 accel_bias_b_mps2 = core::Vec3::Zero();  ///< total estimates (fed back)
  core::Vec3 gyro_bias_b_radps = core::Vec3::Zero();
  core::Vec3 zeta_b_rad = core::Vec3::Zero();  ///< ζ estimate (derived from φ in V)
  core::Vec3 lever_arm_err_a_m = core::Vec3::Zero();
  /// Error state in the common order [δV, φ, ε_a, ε_g, (ζ = ζ_stat + ζ_flex), δr] — 15 entries
  /// for V, 18 otherwise — and its covariance (the 21-state ζ_stat/ζ_flex split summed).
  Eigen::VectorXd x_common;
  Eigen::MatrixXd P_common;
  /// ζ covariance (3×3, b); in V derived from the φ covariance.
  core::Mat3 P_zeta = core::Mat3::Zero();
};

/// One measurement update attempted (diagnostics: whiteness and consistency tests).
struct InnovationRecord {
  enum class Kind { kVelocity, kAttitude };
  Kind kind = Kind::kVelocity;
  core::TimeNs stamp_ns = 0;
  core::Vec3 nu = core::Vec3::Zero();  ///< innovation z − h(x̂)
  core::Mat3 S = core::Mat3::Zero();   ///< its predicted covariance H P Hᵀ + R
  double nis = 0.0;
  bool applied = false;
};

class Aligner {
 public:
  using EstimateFn = std::function<void(const AlignmentEstimate&)>;
  using LogFn = std::function<void(LogLevel, const std::string&)>;
  using InnovationFn = std::function<void(const InnovationRecord&)>;

  /// Throws tadds::Error for an invalid configuration.
  explicit Aligner(const AlignerConfig& cfg);
  ~Aligner();
  Aligner(Aligner&&) noexcept;
  Aligner& operator=(Aligner&&) noexcept;
  Aligner(const Aligner&) = delete;
  Aligner& operator=(const Aligner&) = delete;

  void set_estimate_callback(EstimateFn fn);
  void set_log_callback(LogFn fn);
  /// Called for every measurement update attempted (off by default: costs one 3×3 product).
  void set_innovation_callback(InnovationFn fn);

  /// One MINS solution. False if rejected (non-finite, bad quaternion, duplicate, time backwards,
  /// time stamp beyond ±2^62 ns): counted in bad_samples, logged, nothing else changes.
  bool push_nav(const core::NavSample& s);
  /// One SIMU sample (raw). False if rejected (non-finite, dt_s <= 0, increments beyond 1e4 rad/s
  /// or 1e6 m/s² over dt_s, IMU error status bits, duplicate, time backwards, time stamp beyond
  /// ±2^62 ns): counted in bad_samples, logged, nothing else changes.
  bool push_imu(const core::ImuIncrement& s);
  /// End of input: processes every pending sample (coasting where no MINS data covers it) and
  /// delivers a final estimate: the one right after the last measurement update, if no later one
  /// was delivered (a state between updates carries the σ grown since). Samples still inside the
  /// denoiser's look-ahead are not used (their output needs samples that never came; logged).
  void finish();
  /// Restarts the alignment (filter, denoiser, pending data); counters and seq continue.
  void reset();
  /// Raises health bits from outside (e.g. kHealthDeadlineMissed from the DDS layer); they are
  /// held for health_hold_s of SIMU time like the internal event bits.
  void raise_health(std::uint32_t bits);

  bool initialized() const;
  /// The current estimate (does not advance seq). Before initialisation: counters only.
  AlignmentEstimate estimate() const;
  FilterSnapshot snapshot() const;
  const AlignerCounters& counters() const;
  /// Output delay of the denoiser [s] (0 if off; known once the SIMU rate is).
  double denoise_delay_s() const;
  /// Whether the SIMU data is denoised; nullopt while DenoiseMode::kAuto has not decided.
  std::optional<bool> denoise_active() const;
  /// DenoiseMode::kAuto: the rule's last decision (nullopt before it, and for the other modes).
  const std::optional<denoise::AutoDecision>& denoise_decision() const;
  /// The state model actually run.
  StateModel state_model() const;
  const AlignerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The offline pipeline on recorded data: pushes the MINS and SIMU samples merged by time stamp
/// (MINS first at equal stamps, so a SIMU sample finds the solution of its own instant), then
/// finish(). Rejected samples are counted by the Aligner as in a live run. The Monte Carlo study,
/// the benchmarks and the tests use it; `tadds align --offline` streams its files by the same rule.
void run_offline(Aligner& a, const std::vector<core::NavSample>& nav, const std::vector<core::ImuIncrement>& imu);

/// Resolves kAuto for a variant.
StateModel resolve_state_model(filter::Variant v, StateModel m);
/// nullopt for DenoiseMode::kAuto: the data decides.
std::optional<bool> resolve_denoise(filter::Variant v, DenoiseMode m);
/// The number of states of a (resolved) state model.
int state_count(StateModel m);

}  // namespace tadds::pipeline
