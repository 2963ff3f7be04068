#pragma once
// The paper's Monte Carlo study (section 4): for each seed, one simulation of the scenario
// (sim::simulate), then every filter variant on the SAME data through pipeline::Aligner (the
// code path of `tadds align`), with the errors evaluated against the simulator's truth.
//
// Errors at each evaluation instant t (the Aligner's estimates on the grid k / eval_rate_hz of
// SIMU time; the denoiser's delay does not shift them, estimates keep their SIMU time stamps):
//   φ   = log(C_bn C̃_bnᵀ)                    SIMU attitude error, n (C̃ = exp(−[φ×]) C)
//   ζ   = ζ_true − ζ̂,  ζ_true = ζ_stat + ζ_flex  (the IDL's mounting misalignment; ζ_vib is noise)
//   ζ_s = ζ_stat − ζ̂_stat                      (the static part; ζ̂_stat = ζ̂ in V and 18 states)
//   ε_a, ε_g = true bias − estimate (b),  δV = Ṽ − V (n)
//   NEES = eᵀ P⁻¹ e over the filter's own states [δV, φ, ε_a, ε_g, (ζ), δr] (15 or 18 dof), with
//          the ζ of the model (ζ_stat + ζ_flex) — meaningful as a consistency test when the model
//          is true (no flexure, no vibration).
// Runs are spread over threads; each run's result is stored by its index, so the numbers are the
// same whatever the thread count and whatever order the runs finish in.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tadds/config/calibration.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/scenario.hpp"

namespace tadds::study {

/// One filter of the study: a model of config::model_choices() (v, vatt, vatt-rw, vatt18, vatt24,
/// vatt30, vatt-wavelet), tuned from the scenario's installation (never from its truth).
struct VariantSpec {
  std::string name;                               ///< label in tables, files and plots: MODEL[+KEY=VALUE...]
  std::string model;                              ///< the filter model (config::model_choices())
  std::optional<config::DenoiseSetting> denoise;  ///< wavelet denoising (default: the model's own choice)
  std::optional<config::AttMatch> att_match;      ///< point | mean | auto (default: the installation's)
  std::optional<bool> match_noise_measured;       ///< match noise from the data (default: the installation's)
  std::optional<config::VibrationStates>
      vibration_states;  ///< a vibration mode as states (default: the installation's)
  std::optional<config::VibrationSource> vibration_source;  ///< what the vibration is (default: the installation's)
  /// Attitude-match rate [Hz] (filter.att_rate_hz; default: the study's, MonteCarloConfig::settings)
  std::optional<double> att_rate_hz;
};
/// "MODEL", then optionally "+denoise=off|on|auto", "+match_noise=installation|measured",
/// "+att_match=point|mean|auto", "+vibration_states=off|on|measured", "+vibration_source=..." and
/// "+att_rate_hz=HZ" (the installation's filter.model, filter.denoise, filter.match_noise,
/// filter.att_match, filter.vibration_states, filter.vibration_source and filter.att_rate_hz; the
/// options --variant, --denoise, --match-noise, --att-match, ... and --att-rate of `tadds align`). Throws
/// tadds::Error listing the model names for an unknown one, or naming the bad setting.
VariantSpec variant_spec(const std::string& name);

/// The paper's matching rates: velocity at 1 Hz, attitude at 20 Hz, propagation every SIMU sample.
void paper_rates(config::FilterSettings& f);

struct MonteCarloConfig {
  sim::Scenario scenario;
  std::size_t station = 0;       ///< SIMU station of the scenario
  std::uint64_t first_seed = 1;  ///< run i uses seed first_seed + i
  std::size_t runs = 30;
  std::vector<VariantSpec> variants;
  unsigned threads = 0;             ///< 0: std::thread::hardware_concurrency()
  double eval_rate_hz = 10.0;       ///< evaluation instants per second of SIMU time
  bool record_innovations = false;  ///< keep every velocity/attitude innovation (whiteness tests)
  /// Warm start: before each run, the same aircraft (the run's true static mounting and lever-arm
  /// error) flies once more with other sensor errors, noise and flexure (another seed); its cold
  /// alignment's final estimate, as a calibration with its 1σ × warm_start_inflation, is the prior
  /// of the run (config::warm_start_prior). The same seeds without it give the cold runs.
  bool warm_start = false;
  double warm_start_inflation = config::kWarmStartInflation;
  /// Called on the station's filter settings (the installation's) before the tuning. Default: the
  /// paper's matching rates (velocity 1 Hz, attitude 20 Hz, covariance propagated every sample),
  /// so that the study reproduces the paper's conditions whatever the installation recommends.
  std::function<void(config::FilterSettings&)> settings = paper_rates;
  /// Called for each Aligner configuration before the run.
  std::function<void(pipeline::AlignerConfig&)> customize;
  /// Progress: runs done (called from worker threads, serialised).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// Time series of one run of one variant, at the evaluation instants.
struct RunSeries {
  std::vector<double> t_s;  ///< seconds from the flight start
  std::vector<Eigen::Vector3d> phi_err, phi_sig, zeta_err, zeta_stat_err, zeta_sig, zeta_stat_sig, gyro_err, gyro_sig,
      accel_err, accel_sig, vel_err, vel_sig;
  std::vector<double> nees;
  int nees_dof = 0;
  std::vector<pipeline::InnovationRecord> innovations;  ///< if record_innovations
  pipeline::AlignmentEstimate final_estimate;
  pipeline::AlignerCounters counters;
};

struct MonteCarloResult {
  MonteCarloConfig config;
  double duration_s = 0.0;  ///< flight duration
  /// runs[v][r]: variant v, run r.
  std::vector<std::vector<RunSeries>> runs;
};

/// Runs the study. Throws tadds::Error for a bad configuration (unknown station, no variants).
MonteCarloResult run_monte_carlo(const MonteCarloConfig& cfg);

/// Statistics over the runs of one variant at one evaluation index.
struct AxisStats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();   ///< mean error per axis
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();    ///< RMS error per axis
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< RMS of the filter's 1σ per axis
};
enum class Quantity { kPhi, kZeta, kZetaStat, kGyroBias, kAccelBias, kVelocity };
AxisStats stats_at(const MonteCarloResult& r, std::size_t variant, Quantity q, std::size_t k);
/// Mean NEES over the runs at index k, and the two-sided 95 % band of that mean for N runs.
struct NeesStats {
  double mean = 0.0, lo = 0.0, hi = 0.0;
  int dof = 0;
};
NeesStats nees_at(const MonteCarloResult& r, std::size_t variant, std::size_t k);
/// Index of the evaluation instant closest to t_s. Every variant is evaluated on the same grid
/// from the same start, but one with denoising ends its look-ahead earlier; the first form is the
/// first variant's grid, the second that variant's own (use it for the end of the record).
std::size_t index_at(const MonteCarloResult& r, double t_s);
std::size_t index_at(const MonteCarloResult& r, std::size_t variant, double t_s);

}  // namespace tadds::study
