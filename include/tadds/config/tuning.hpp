#pragma once
// From an installation to the Aligner: the filter model names, the tuning (P0, Q, R) of a station
// from its installation numbers only, and a start from an earlier estimate (warm start, resume).
// docs/filter.md explains each choice:
//
//   P0:  ζ_stat 1σ = the mounting tolerance (floor 0.01′); ζ_flex 1σ = angular flexure σ; biases =
//        the grade's turn-on 1σ (floor 1 µg, 0.01 °/h); δr = the lever-arm tolerance (floor 1 mm);
//        δV = √R_v ⊕ 1 cm/s; φ beyond the mounting = MINS attitude σ ⊕ MINS attitude noise ⊕ 0.1′.
//   Q:   accelerometer and gyro white noise densities of the grade; biases random constants (no
//        random walk, as in the paper); ζ_flex (21 states) either a first-order Gauss-Markov
//        process of the flexure's σ and τ₁ = 2/β (FlexModel::kGaussMarkov, default), or the
//        paper's random walk with Q_F = 2σ²(1 − ρ(T))/T, ρ = the flexure's normalised
//        autocorrelation, T = 1/f_att: the walk that matches the flexure's change over one
//        attitude-update period (FlexModel::kRandomWalk); 24/30 states: the flexure's own
//        second-order processes.
//   R_v: per MINS axis, variance of the flexure + vibration velocity ṙ (eq. 8) ⊕ MINS velocity
//        noise ⊕ 1 mm/s (interpolation); the 30-state model carries the linear flexure as states.
//   R_att: per SIMU axis, ζ_vib variance ⊕ MINS attitude noise ⊕ 2″; in the 18-state model (ζ̇ = 0,
//        paper eq. 20) the flexure is measurement noise too, entered as the white noise of the
//        same low-frequency power: σ_eq² = 2 S_flex(0) f_att = 4σ² f_att / β (≥ σ²).
// Sensor scale-factor errors and quantisation are not modelled (docs/installation.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tadds/config/installation.hpp"
#include "tadds/filter/config.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::config {

/// How the 21-state model's ζ_flex is modelled.
enum class FlexModel {
  /// First-order Gauss-Markov with the flexure's σ and the correlation time τ₁ = 2/β that gives
  /// the same low-frequency power as the (2nd-order) flexure: S(0) = 2σ²τ₁ = 4σ²/β. Bounded, so
  /// the filter can average the flexure out (default).
  kGaussMarkov,
  /// The paper's random walk (eq. 18) with Q_F = 2σ²(1 − ρ(T))/T, T = 1/f_att.
  kRandomWalk,
};

/// A filter model by name: the same names in `tadds align`, `tadds montecarlo`, the installation
/// file and the docs.
struct ModelChoice {
  std::string name;
  filter::Variant variant = filter::Variant::kVAtt;
  pipeline::StateModel model = pipeline::StateModel::kAuto;
  FlexModel flex = FlexModel::kGaussMarkov;
  bool denoise = false;     ///< the model's own choice (the installation's filter.denoise overrides it)
  const char* description;  ///< one line for --help and the docs
};
/// v, vatt, vatt-rw, vatt18, vatt24, vatt30, vatt-wavelet.
const std::vector<ModelChoice>& model_choices();
/// The model of `name`; throws tadds::Error listing the names.
const ModelChoice& model_choice(const std::string& name);
/// "v, vatt, ..." for messages and help texts.
std::string model_names();

/// Filter tuning of a station for the state model that will run (the header comment).
filter::FilterConfig filter_config(const StationSpec& station, const MinsSpec& mins, pipeline::StateModel model,
                                   FlexModel flex, double att_update_hz);

/// A start from an earlier estimate instead of the installation's prior: the filter linearises
/// about this mounting and lever arm with these 1σ (and, on a resume within the same flight, the
/// bias estimates). Estimates are still reported against the installation's nominal values.
struct StationPrior {
  core::Quat q_ab = core::Quat::Identity();           ///< mounting a->b
  core::Vec3 mount_sigma_b_rad = core::Vec3::Zero();  ///< 1σ of ζ about it, b
  core::Vec3 lever_arm_a_m = core::Vec3::Zero();      ///< lever arm (nominal + estimated δr), a
  core::Vec3 lever_arm_sigma_a_m = core::Vec3::Zero();
  /// Bias estimates and their 1σ (resume only: turn-on biases change between flights).
  std::optional<core::Vec3> accel_bias_b_mps2, accel_bias_sigma_b_mps2, gyro_bias_b_radps, gyro_bias_sigma_b_radps;
  std::string origin;  ///< what it came from, for the log (e.g. "calibration.yaml, inflated x2")
};

/// The Aligner configuration of station `sensor_id` of `inst` (its filter settings, its tuning),
/// optionally started from `prior`. Throws tadds::Error naming the installation, the station and
/// the setting (unknown sensor_id, unknown model name, a model the station cannot run).
pipeline::AlignerConfig aligner_config(const Installation& inst, std::uint32_t sensor_id,
                                       const StationPrior* prior = nullptr);
pipeline::AlignerConfig aligner_config(const StationSpec& station, const MinsSpec& mins,
                                       const StationPrior* prior = nullptr);

/// The prior of a resumed alignment: the last published state of the same flight, as it was (the
/// static mounting, lever arm and biases with their 1σ; correlations are not published and start
/// at 0; the flexure restarts from its stationary prior).
StationPrior resume_prior(const pipeline::AlignmentEstimate& state, const StationSpec& station);

}  // namespace tadds::config
