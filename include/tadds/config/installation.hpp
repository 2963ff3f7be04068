#pragma once
// config::Installation — an aircraft's transfer-alignment installation as the integrator knows it
// from the installation drawing and the sensors' data sheets: the MINS, and per SIMU station its
// nominal lever arm and mounting with their tolerances, the sensor grade, the structural model
// (wing flexure, vibration) and the filter settings. No truth is in it: the filter's P0, Q and R
// come from these numbers only (config/tuning.hpp); the simulator adds the truth on top
// (sim::Scenario). In memory everything is SI; the YAML file (docs/installation.md) carries the
// unit in every key.
//
// Mounting, as in docs/ALGORITHM.md: C_ab (a = MINS body, b = SIMU body) nominal is
// euler_to_dcm(mounting_rpy)ᵀ, i.e. the SIMU axes are the MINS axes turned by roll, pitch, yaw
// (3-2-1). The tolerance mounting_sigma is the 1σ of the mounting misalignment ζ per SIMU axis
// (the true C_ab = exp([ζ×]) C_ab_nominal); lever_arm_sigma the 1σ of the lever-arm error δr per
// MINS axis (true r = nominal + δr).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/core/units.hpp"

namespace tadds::config {

using core::Mat3;
using core::Vec3;

/// Sensor grade of a SIMU (data sheet), SI; paper Table 4 by default. Biases are turn-on
/// constants of this 1σ per axis; noises are white densities per axis.
struct SensorGrade {
  double accel_bias_sigma_mps2 = 200.0 * units::kMicroG_mps2;     ///< 200 µg
  double accel_noise_mps2_rthz = 50.0 * units::kMicroG_mps2;      ///< 50 µg/√Hz (velocity random walk)
  double gyro_bias_sigma_radps = 1.0 * units::kDegPerHour_radps;  ///< 1.0 °/h
  double gyro_noise_radps_rthz = 1.8 * units::kDegPerHour_radps;  ///< 1.8 °/(h·√Hz) = 0.03 °/√h
  double accel_scale_sigma = 0.0;  ///< scale-factor error 1σ per axis (dimensionless; 1e-6 = 1 ppm)
  double gyro_scale_sigma = 0.0;
  double accel_quantum_mps = 0.0;  ///< dv quantisation step (0: none)
  double gyro_quantum_rad = 0.0;   ///< dtheta quantisation step (0: none)
};

/// Wing flexure between MINS and SIMU: angular ζ_flex per axis a 2nd-order Markov process, linear
/// (lever-arm) flexure per axis a 3rd-order Markov process, both critically damped with the given
/// standard deviation and 1/e correlation time (core/markov.hpp). σ = 0 disables an axis; all
/// zero is a rigid mount.
struct FlexureSpec {
  Vec3 angular_sigma_rad = Vec3::Constant(3.0 * units::kArcminToRad);  ///< 3 arcmin
  Vec3 angular_tau_s = Vec3::Constant(0.5);
  Vec3 linear_sigma_m = Vec3(0.005, 0.005, 0.01);
  Vec3 linear_tau_s = Vec3::Constant(1.0);

  bool rigid() const { return angular_sigma_rad.isZero() && linear_sigma_m.isZero(); }
  static FlexureSpec none();
};

/// One vibration mode (a damped resonance driven by white noise), per axis.
struct VibrationMode {
  double frequency_hz = 0.0;
  double damping = 0.1;       ///< damping ratio ξ
  Vec3 sigma = Vec3::Zero();  ///< angular: rms angle [rad]; linear: rms acceleration [m/s²]
};

/// Vibration of the SIMU relative to the MINS: angular modes add to ζ (ζ_vib), linear modes to the
/// lever arm (3rd order per mode, σ on ẍ). The filter sees it as measurement noise (R).
struct VibrationSpec {
  std::vector<VibrationMode> angular;
  std::vector<VibrationMode> linear;
};

/// Wavelet denoising of a station's SIMU data: off, on, or auto (the data decides at the start:
/// denoise/auto_rule.hpp). Written `off | on | auto` in files and on the command line.
enum class DenoiseSetting { kOff, kOn, kAuto };
std::string to_string(DenoiseSetting d);
/// "off" / "on" / "auto" (also "false" / "true"); throws tadds::Error naming the accepted words.
DenoiseSetting denoise_setting_from_string(const std::string& s);

/// The attitude match (`filter.att_match`): on the match interval's last sample (`point`), on the
/// mean of its SIMU samples (`mean`), or `auto`: point, at att_rate_hz when the vibration the data
/// shows lies below that rate's Nyquist frequency, else at every MINS solution (docs/filter.md,
/// "Choosing the match rate from the data").
enum class AttMatch { kPoint, kMean, kAuto };
std::string to_string(AttMatch m);
/// "point" / "mean" / "auto"; throws tadds::Error naming the accepted words.
AttMatch att_match_from_string(const std::string& s);

/// Written `off | on | measured` in files and on the command line.
enum class VibrationStates { kOff, kOn, kMeasured };
std::string to_string(VibrationStates v);
/// "off" / "on" / "measured"; throws tadds::Error naming the accepted words.
VibrationStates vibration_states_from_string(const std::string& s);

/// What the SIMU's vibration above the matches is, as the installation states it (one SIMU's data
/// cannot tell): `unstated`, `motion` of its mounting, or a disturbance of its outputs (`sensor`).
enum class VibrationSource { kUnstated, kMotion, kSensor };
std::string to_string(VibrationSource v);
/// "unstated" / "motion" / "sensor"; throws tadds::Error naming the accepted words.
VibrationSource vibration_source_from_string(const std::string& s);

/// The filter of a station. The model names are those of config::model_choices() (tuning.hpp):
/// v, vatt, vatt-rw, vatt18, vatt24, vatt30, vatt-wavelet.
struct FilterSettings {
  std::string model = "vatt30";           ///< the most accurate consistent model (docs/results.md)
  std::optional<DenoiseSetting> denoise;  ///< wavelet denoising of the SIMU data; nullopt: the model's own choice
  /// `att_match: mean`: the attitude match compares the SIMU and MINS attitudes averaged over the
  /// match interval (every SIMU sample of it) instead of at its last sample (`point`); `auto`
  /// chooses the point match's rate from the data (AttMatch).
  AttMatch att_match = AttMatch::kPoint;
  bool match_noise_measured = false;  ///< `match_noise: measured`: R follows the data's vibration (else `installation`)
  /// `vibration_states`: an angular vibration mode carried as states (the second-order ζ_flex block
  /// of vatt24/vatt30 as that resonance) instead of as attitude-match noise. `on`: the structure's
  /// first declared angular mode; `measured`: per axis, the mode the data shows
  /// (pipeline::VibrationMeter, so `match_noise: measured`). A rigid structure only (the block is
  /// the wing's flexure otherwise), point matching.
  VibrationStates vibration_states = VibrationStates::kOff;
  /// `vibration_source`. `sensor` (with vibration_states on or measured, or match_noise: measured):
  /// the mode is a disturbance of the SIMU's outputs (its own resonance), not motion of its
  /// mounting — the attitude match cannot tell the two apart, the installation can. The tracked
  /// oscillation is then reported as part of the SIMU's attitude error (and removed from its
  /// attitude), not of the mounting. `motion`: the vibration is the SIMU's; where denoising removes
  /// it from the filter's inputs it is given back to the reported attitude. Default `unstated`
  /// (neither).
  VibrationSource vibration_source = VibrationSource::kUnstated;
  double vel_rate_hz = 5.0;                    ///< velocity-matching rate (0: off)
  double att_rate_hz = 20.0;                   ///< attitude-matching rate (0: off; V has none)
  double propagation_step_s = 0.02;            ///< covariance propagation step (0: every SIMU sample)
  double output_rate_hz = 10.0;                ///< estimates per second of SIMU time (0: on health changes only)
  double vel_gate_nis = 21.107516;             ///< χ²(3) gate on the velocity NIS (1 − 1e-4)
  double att_gate_nis = 21.107516;             ///< χ²(3) gate on the attitude NIS
  std::uint32_t max_consecutive_rejects = 10;  ///< then an update is forced through the gate
  double mins_wait_s = 1.0;      ///< SIMU data waits this long [s of SIMU time] for MINS data, then coasts
  double imu_max_fill_s = 0.25;  ///< SIMU gaps up to this are bridged; longer ones restart
  double mins_max_gap_s = 0.1;   ///< MINS interpolation across time steps up to this
  double convergence_sigma_rad = units::arcmin(1.0);  ///< CONVERGED below this mounting 1σ
  double health_hold_s = 2.0;                         ///< event health bits stay set this long [s of SIMU time]
};

/// One slave IMU station.
struct StationSpec {
  std::uint32_t sensor_id = 1;  ///< ImuSample key; unique in the installation
  std::string name = "simu";
  double rate_hz = 200.0;                                     ///< nominal SIMU rate
  Vec3 lever_arm_a_m = Vec3::Zero();                          ///< nominal r^a: SIMU position relative to the MINS, in a
  Vec3 lever_arm_sigma_a_m = Vec3::Constant(0.02);            ///< tolerance of r^a, 1σ per axis
  Vec3 mounting_rpy_rad = Vec3::Zero();                       ///< nominal mounting (see the header comment)
  Vec3 mounting_sigma_rad = Vec3::Constant(units::deg(1.0));  ///< tolerance of the mounting, 1σ per SIMU axis
  SensorGrade grade;
  FlexureSpec flexure;
  VibrationSpec vibration;
  /// The installation's filter section with this station's overrides applied.
  FilterSettings filter;

  /// C_ab nominal (a -> b) of mounting_rpy_rad.
  Mat3 c_ab_nominal() const;
};

/// filter.vibration_states: on | measured needs vatt24 or vatt30, a rigid structure and point
/// attitude matching; `on` an angular vibration mode, `measured` match_noise: measured; throws
/// tadds::Error saying which is missing (no-op when off).
void check_vibration_states(const StationSpec& s);

/// filter.att_match: auto needs match_noise: measured (the vibration meter decides), a model with
/// a flexure state (vatt, vatt24, vatt30: the 18-state model's R folds the flexure at one rate)
/// and an attitude match (att_rate_hz > 0); throws tadds::Error saying which is missing (no-op
/// otherwise). vibration_states on or measured refuses it (check_vibration_states).
void check_att_match(const StationSpec& s);

/// The checks the installation file's loader makes on a station's `filter` settings (ranges
/// against the SIMU rate, then check_vibration_states and check_att_match), for a station put
/// together in code;
/// throws tadds::Error naming the key, its value and its range.
void check_filter_settings(const StationSpec& s);

/// The master INS: which NavSolution source to follow and how accurate its output is.
struct MinsSpec {
  std::optional<std::uint32_t> source_id;  ///< NavSolution source_id (nullopt: the first seen)
  double rate_hz = 100.0;                  ///< nominal output rate
  double attitude_sigma_rad = 0.0;         ///< slowly varying attitude error, 1σ per axis (into the SIMU's φ(0))
  double attitude_noise_rad = 0.0;         ///< white attitude noise per solution, 1σ per axis (into R_att)
  double velocity_noise_mps = 0.0;         ///< white velocity noise per solution, 1σ per axis (into R_v)
};

struct Installation {
  std::string name = "installation";
  std::string source = "built-in";  ///< file it was read from, for messages
  MinsSpec mins;
  FilterSettings filter;  ///< the defaults every station starts from
  std::vector<StationSpec> stations;

  /// The station of `sensor_id`, or nullptr.
  const StationSpec* find(std::uint32_t sensor_id) const;
  /// The station of `sensor_id`; throws tadds::Error naming the source and the ids it has.
  const StationSpec& station(std::uint32_t sensor_id) const;
  std::vector<std::uint32_t> sensor_ids() const;

  /// Throws tadds::Error naming the source and the offending station and field.
  void validate() const;
};

/// The paper's installation (Sun & Deng 2009, section 4.1; docs/installation.md): an error-free
/// MINS at 100 Hz and one SIMU (sensor_id 1, 200 Hz) on a wing pylon at r^a = [-2, 4.5, 0.5] m,
/// nominal mounting aligned with the MINS (tolerance 1° per axis, lever arm 2 cm), Table 4 sensor
/// grade, angular flexure σ = 3', τ = 0.5 s, linear flexure σ = (5, 5, 10) mm, τ = 1 s, vibration
/// modes at 8/20 Hz (angular) and 12/25 Hz (linear). examples/aircraft/paper_pylon.yaml is the
/// same installation as a file.
Installation default_installation();
/// The station of default_installation().
StationSpec default_station();

/// Reads an installation file (YAML). Unknown keys, wrong types and bad values are tadds::Error
/// naming the file, line, column and key path (e.g. "stations[0].grade.gyro_bias_dph").
Installation load_installation(const std::string& path);
/// Same from text; `source` names it in messages.
Installation parse_installation(const std::string& yaml_text, const std::string& source);
/// The installation as YAML in the file format (every field written, units in the keys).
std::string installation_to_yaml(const Installation& inst);

}  // namespace tadds::config
