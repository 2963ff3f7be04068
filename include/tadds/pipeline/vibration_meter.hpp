#pragma once
// What the SIMU's data says its vibration does to the matches: the variance of the angle and of
// the velocity that the increments carry above a corner frequency f_c (3 Hz), per SIMU axis.
//
// The attitude match compares the SIMU's mechanised attitude with the MINS's through the mounting,
// and the velocity match its velocity with the MINS's through the lever arm; whatever the SIMU
// data carries above the flexure and the manoeuvre (vibration it really makes, or a disturbance of
// its outputs: either way the mechanisation integrates it and the MINS does not see it) is noise
// in those samples. Its variance is measured here on the stream the filter integrates (after the
// denoiser, if on): the cumulative angle Σ dθ and velocity Σ dv per axis through two
// second-order Butterworth high-pass sections at f_c (fourth order: constants, ramps, parabolas
// and cubics are removed — gravity, a steady turn, a roll-in), then an exponential mean of the
// square with memory_s, from settle_s on; ready min_mean_s later. Each bilinear section
//   H(z) = n (1 − z⁻¹)² / (1 + a1 z⁻¹ + a2 z⁻²), K = tan(π f_c/fs), n = 1/(1 + √2 K + K²),
//   a1 = 2 (K² − 1) n, a2 = (1 − √2 K + K²) n
// has b0 + b1 + b2 = 0, so the running sums can be re-based at any time without a transient.
// The pair passes 89 % of the power at 2 f_c, 50 % at 1.25 f_c. With probe_corner_hz, a second
// pair at that corner gives the same point and mean variances of the angle (the attitude match's
// rate choice reads their ratio above f_a/4, where the flexure's tail no longer dominates).
//
// With estimate_mode, an exponential mean (mode_memory_s) also runs over the high-passed angle's
// autocovariance r(k) at lags k = 0..K (K = f_s/f_c + 2, at most kMaxLag), and angular_modes()
// reads a lightly damped resonance ζ̈ = −ω²ζ − 2ξωζ̇ + η off it per axis. Its normalised
// autocorrelation ρ(τ) = e^{−ξωτ}(cos ω_d τ + ξ/√(1−ξ²) sin ω_d τ), ω_d = ω√(1−ξ²), has its
// first peak after the first negative lobe exactly at τ = T_d = 2π/ω_d, where ρ = e^{−ξωT_d}:
//   λ = −ln ρ(T_d) = 2πξ/√(1−ξ²)  →  ξ = λ/√(4π² + λ²),  ω = ω_d/√(1−ξ²)
// (T_d and ρ(T_d) from a parabola through the peak lag and its neighbours; ξ at least 0.005, so a
// pure tone keeps some process noise). σ² is r(0) over the
// share of such a mode's variance the high-pass passes (core::GaussMarkov::variance_above). A
// spectrum without such a peak (no vibration, or one too broad: ρ(T_d) ≤ 0.05), or one below 2 f_c
// (where the high-pass's own ringing, ~1.4 f_c, looks like a mode: a flexure's reads 2.7–2.9 Hz),
// or with fewer than 4 samples a period, gives no mode on that axis. With estimate_mode, ready()
// also waits for K lags of the mean.
//
// With bandpass_modes the mode is read in its band-pass form, the angle being the resonance's
// rate ζ = ẋ: ρ(τ) = e^{−ξωτ}(cos ω_d τ − ξ/√(1−ξ²) sin ω_d τ), the same decay but no power at zero
// frequency — the shape of a disturbance of the outputs (in-band pickup: a part at zero frequency
// would be a bias or a random walk, which have their own states), where the resonance's
// 4ξσ²/ω at zero frequency would teach the filter a slow wander of the attitude that the data
// does not have. Its peak after the first negative lobe is at τ_p = T_d (1 − ξ/π) with
// ρ(τ_p) = e^{−ξωτ_p}; σ² is r(0) over the share of ẋ's variance above f_c.
//
// With estimate_rectification, it also measures what the strapdown integration makes of that
// content when it is a disturbance of the outputs rather than motion: integrating increments
// δθ_k that do not commute adds ½ Σ θ_{k−1} × δθ_k to the attitude (coning; θ the high-passed
// angle, δθ its increment), and rotating the velocity increments adds ½ Σ (θ_{k−1} + θ_k) × δv_k
// (sculling). For two independent resonances these are zero-mean but have power at zero
// frequency, so they are an angle (velocity) random walk that the true attitude does not have;
// for real motion the same products are real rotation. The level of each, as a rate noise
// density q [rad²/s, m²/s³] (q = lim Var(Σ_N c)/(N Δt)), is read through a first-order low-pass
// y = a y + (1 − a) c, a = e^{−Δt/τ}, τ = rectification_tau_s well above the products'
// correlation time: q = Var(y) (1 + a)/((1 − a) Δt), Var(y) an exponential mean with
// mode_memory_s.

#include <array>
#include <cstdint>

#include "tadds/core/types.hpp"

namespace tadds::pipeline {

class VibrationMeter {
 public:
  struct Config {
    double fs_hz = 200.0;
    double corner_hz = 2.0;   ///< above the flexure (τ ≈ 0.5 s) and the manoeuvre
    double memory_s = 5.0;    ///< of the exponential mean
    double settle_s = 1.0;    ///< the high-pass's start-up, not counted
    double min_mean_s = 1.0;  ///< then ready after this much of the mean
    /// The angle's variance is that of the mean of this many consecutive samples (the attitude
    /// match on an interval's mean: the samples of one match interval); 1: of each sample.
    int angle_mean_samples = 1;
    bool estimate_mode = false;  ///< the autocovariance for angular_modes()
    /// Read the modes in their band-pass form (header comment): a disturbance of the outputs.
    bool bandpass_modes = false;
    /// Memory of that autocovariance's exponential mean: longer than memory_s, as a structure's
    /// modes change more slowly than the vibration's level (with 5 s, ξ read ±50 %).
    double mode_memory_s = 30.0;
    bool estimate_rectification = false;  ///< coning_psd_rad2ps() and sculling_psd_m2ps3()
    double rectification_tau_s = 1.0;     ///< of the low-pass that reads their level
    /// The same point and mean variances of the angle through a second high-pass pair at this
    /// corner (probe_var_rad2, probe_mean_var_rad2; 0: none): above a quarter of the match rate
    /// they see only what a match could fold, not the flexure's tail above corner_hz.
    double probe_corner_hz = 0.0;
  };
  static constexpr int kMaxMean = 256;
  static constexpr int kMaxLag = 256;
  /// An angular resonance read off the data (header comment); valid = false: none on that axis.
  struct Mode {
    bool valid = false;
    double frequency_hz = 0.0;  ///< undamped, ω/2π
    double damping = 0.0;       ///< ξ
    double sigma_rad = 0.0;     ///< of the angle (all of the mode, not only above f_c)
    /// The angle is the resonance's rate, ζ = ẋ (no power at zero frequency), not x.
    bool bandpass = false;
  };
  explicit VibrationMeter(const Config& c);
  void push(const core::ImuIncrement& s);
  void reset();
  bool ready() const {
    return static_cast<double>(n_mean_) * dt_ >= cfg_.min_mean_s && n_acov_ >= static_cast<std::uint64_t>(n_lags_);
  }
  /// Variance of the angle above f_c [rad²] and of the velocity [m²/s²], per SIMU axis.
  const core::Vec3& angle_var_rad2() const { return var_angle_; }
  /// Variance of the mean of angle_mean_samples consecutive angles above f_c [rad²] (= the
  /// angle's with 1).
  const core::Vec3& angle_mean_var_rad2() const { return cfg_.angle_mean_samples > 1 ? var_angle_mean_ : var_angle_; }
  const core::Vec3& vel_var_mps2() const { return var_vel_; }
  /// Variance of the angle above probe_corner_hz [rad²], and of the mean of angle_mean_samples
  /// of them (zero without a probe).
  const core::Vec3& probe_var_rad2() const { return var_probe_; }
  const core::Vec3& probe_mean_var_rad2() const { return cfg_.angle_mean_samples > 1 ? var_probe_mean_ : var_probe_; }
  /// Per SIMU axis (needs estimate_mode; all invalid before K lags of settled data).
  std::array<Mode, 3> angular_modes() const;
  /// The angle random walk the integration makes of the content above f_c, were it a disturbance
  /// of the outputs, per SIMU axis [rad²/s] (header comment; needs estimate_rectification).
  core::Vec3 coning_psd_rad2ps() const { return rect_scale_ * var_coning_; }
  /// The velocity random walk, likewise [m²/s³].
  core::Vec3 sculling_psd_m2ps3() const { return rect_scale_ * var_sculling_; }

 private:
  struct Section {
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
  };
  struct Channel {
    double sum = 0.0;  // Σ increments, re-based
    Section hp1, hp2;
  };
  struct Biquad {  // the header comment's n, a1, a2 of one corner
    double n0 = 0.0, a1 = 0.0, a2 = 0.0;
  };
  static Biquad high_pass(double corner_hz, double fs_hz);
  static double section(Section& f, const Biquad& q, double x);
  static double step(Channel& c, const Biquad& q, double increment);

  struct Mean {
    double ring[kMaxMean] = {};
    double sum = 0.0;
    int at = 0;
  };

  struct Lags {
    double ring[kMaxLag + 1] = {};  // the last K + 1 high-passed angles
    double acov[kMaxLag + 1] = {};  // r(0..K)
    int at = 0;
  };

  Config cfg_;
  Mean mean_[3];
  Lags lags_[3];
  int n_lags_ = 0;  // K
  std::uint64_t n_acov_ = 0;
  double dt_ = 0.0;
  Biquad hp_, probe_hp_;
  Channel ch_[6];
  Channel probe_[3];
  Mean probe_mean_[3];
  core::Vec3 var_probe_ = core::Vec3::Zero(), var_probe_mean_ = core::Vec3::Zero();
  core::Vec3 var_angle_ = core::Vec3::Zero(), var_vel_ = core::Vec3::Zero(), var_angle_mean_ = core::Vec3::Zero();
  // rectification: the last high-passed angle and velocity, the low-passed products, their variance
  core::Vec3 prev_angle_ = core::Vec3::Zero(), prev_vel_ = core::Vec3::Zero();
  core::Vec3 lp_coning_ = core::Vec3::Zero(), lp_sculling_ = core::Vec3::Zero();
  core::Vec3 var_coning_ = core::Vec3::Zero(), var_sculling_ = core::Vec3::Zero();
  double rect_a_ = 0.0, rect_scale_ = 0.0;
  std::uint64_t n_rect_ = 0;
  std::uint64_t n_ = 0, n_mean_ = 0;
};

}  // namespace tadds::pipeline
