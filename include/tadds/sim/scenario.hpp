#pragma once
// A simulation scenario: the flight, the installation (what the filter knows: config::Installation,
// from an installation file the scenario refers to or embeds), and the truth the installation does
// not know — the true mounting misalignment and lever-arm error, the true sensor errors, the
// flexure and vibration that happen, the MINS's output errors. In memory everything is SI (rad,
// m/s, m/s², rad/s, s); the YAML file format (docs/simulation.md) carries the unit in every key.
//
// Each station's truth (SimuSpec) starts from its installation station and takes what the
// scenario fixes (StationTruth); what it does not fix is drawn per seed: ζ_stat from the mounting
// tolerance, δr from the lever-arm tolerance, the biases from the sensor grade. The flexure and
// vibration are the installation's structural model unless the scenario gives the true ones.
//
// Mounting and misalignment, per docs/ALGORITHM.md: C_ab is the DCM a -> b (MINS body to SIMU
// body). The nominal (assumed) mounting is C_ab_nom = euler_to_dcm(mounting_rpy)ᵀ, i.e. the SIMU
// axes are the MINS axes turned by roll/pitch/yaw (3-2-1). The true mounting is
//     C_ab_true(t) = exp([ζ(t)×]) C_ab_nom,   ζ = ζ_stat + ζ_flex(t) + ζ_vib(t)   (ζ in b),
// so C_ab_nom = exp(−[ζ×]) C_ab_true ≈ (I − [ζ×]) C_ab_true exactly as the filter models it.
// The paper's initial misalignment (roll 0.5°, pitch 1.0°, yaw 1.0° about the SIMU's x, y, z axes)
// is a fixed ζ_stat of the default scenario, within its installation's 1° tolerance.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tadds/config/installation.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/trajectory.hpp"

namespace tadds::sim {

using config::FlexureSpec;
using config::VibrationMode;
using config::VibrationSpec;

/// A disturbance of one sensor channel's output that is not motion: the true attitude and velocity
/// do not follow it (sensor-internal resonance, mount pickup the sensor measures but the body does
/// not make; docs/simulation.md). On the rate [rad/s] (gyros) or the specific force [m/s²]
/// (accelerometers), per axis; the increments carry its exact integral over each interval.
struct ChannelDisturbance {
  struct Tone {
    double frequency_hz = 0.0;
    Vec3 amplitude = Vec3::Zero();  ///< peak amplitude per axis; phase drawn per run
  };
  struct Band {
    double lo_hz = 0.0, hi_hz = 0.0;
    Vec3 rms = Vec3::Zero();  ///< rms per axis of noise with a flat spectrum in [lo_hz, hi_hz]
  };
  std::vector<Tone> tones;
  std::vector<Band> bands;
  bool empty() const { return tones.empty() && bands.empty(); }
};

struct SensorDisturbance {
  ChannelDisturbance gyro;   ///< on the angular rate [rad/s]
  ChannelDisturbance accel;  ///< on the specific force [m/s²]
  bool empty() const { return gyro.empty() && accel.empty(); }
};

/// The true SIMU inertial sensor errors, SI: biases are random constants drawn per run with these
/// standard deviations (unless a fixed value is given), white noise densities are per axis.
struct SensorSpec {
  double accel_bias_sigma_mps2 = 200.0 * units::kMicroG_mps2;     ///< 200 µg, 1σ per axis
  double accel_noise_mps2_rthz = 50.0 * units::kMicroG_mps2;      ///< 50 µg/√Hz (velocity random walk)
  double gyro_bias_sigma_radps = 1.0 * units::kDegPerHour_radps;  ///< 1.0 °/h, 1σ per axis
  double gyro_noise_radps_rthz = 1.8 * units::kDegPerHour_radps;  ///< 1.8 °/(h·√Hz) = 0.03 °/√h (ARW)
  std::optional<Vec3> accel_bias_mps2;                            ///< fixed bias instead of a draw
  std::optional<Vec3> gyro_bias_radps;                            ///< fixed bias instead of a draw
  double accel_scale_sigma = 0.0;  ///< scale-factor error, 1σ per axis (dimensionless; 1e-6 = 1 ppm)
  double gyro_scale_sigma = 0.0;
  double accel_quantum_mps = 0.0;  ///< dv quantisation step (0: none); residual carried to the next sample
  double gyro_quantum_rad = 0.0;   ///< dtheta quantisation step (0: none)
  SensorDisturbance disturbance;   ///< sensor-level vibration (none by default)

  /// The error levels of a sensor grade (no fixed biases).
  static SensorSpec of(const config::SensorGrade& g);
};

/// One slave IMU station as the simulator makes it: the installation's station plus the truth.
struct SimuSpec {
  std::uint32_t sensor_id = 1;  ///< unique; also selects the random streams
  std::string name = "simu";
  double rate_hz = 200.0;
  double time_offset_s = 0.0;                   ///< first sample grid point after the flight start, [0, 1/rate)
  Vec3 lever_arm_m = Vec3::Zero();              ///< nominal r^a: SIMU position relative to the MINS, in a
  Vec3 lever_arm_error_m = Vec3::Zero();        ///< fixed part of δr (true r = nominal + δr)
  Vec3 lever_arm_error_sigma_m = Vec3::Zero();  ///< random part of δr, 1σ per axis
  Vec3 mounting_rpy_rad = Vec3::Zero();         ///< nominal mounting (see the header comment)
  Vec3 misalignment_rad = Vec3::Zero();         ///< ζ_stat, fixed part
  Vec3 misalignment_sigma_rad = Vec3::Zero();   ///< random part of ζ_stat, 1σ per axis
  SensorSpec sensors;
  FlexureSpec flexure;
  VibrationSpec vibration;

  /// C_ab_nom (a -> b) of mounting_rpy_rad.
  Mat3 c_ab_nominal() const;
};

/// What a scenario fixes of one station's truth; everything left empty follows the installation
/// (drawn from its tolerances and grade, or its structural model).
struct StationTruth {
  std::uint32_t sensor_id = 1;
  double time_offset_s = 0.0;              ///< SIMU sample grid offset after the flight start, [0, 1/rate)
  std::optional<Vec3> misalignment_rad;    ///< ζ_stat (else drawn from the mounting tolerance)
  std::optional<Vec3> lever_arm_error_m;   ///< δr (else drawn from the lever-arm tolerance)
  std::optional<SensorSpec> sensors;       ///< the true error levels and fixed biases (else the grade's)
  std::optional<FlexureSpec> flexure;      ///< the true flexure (else the installation's)
  std::optional<VibrationSpec> vibration;  ///< the true vibration (else the installation's)
};

/// The truth of installation station `st` with what `t` fixes (nullptr: nothing).
SimuSpec resolve_station(const config::StationSpec& st, const StationTruth* t);

/// MINS output errors (all zero by default: the paper's MINS is error-free).
struct MinsErrors {
  Vec3 attitude_bias_rad = Vec3::Zero();  ///< constant attitude error φ_m: output q = exp(−[φ_m×]) q_true
  double attitude_noise_rad = 0.0;        ///< white, 1σ per axis per sample
  Vec3 velocity_bias_mps = Vec3::Zero();
  double velocity_noise_mps = 0.0;
  double position_noise_m = 0.0;  ///< white, 1σ per NED axis per sample
  double rate_noise_radps = 0.0;  ///< on omega_ia_a
  double accel_noise_mps2 = 0.0;  ///< on f_a
};

struct MinsSpec {
  double rate_hz = 100.0;   ///< the installation's MINS rate
  bool imu_output = false;  ///< also produce the MINS's own (error-free) IMU increments
  MinsErrors errors;
};

struct Scenario {
  std::string name = "c_manoeuvre";
  std::string source = "built-in";  ///< file it was read from, for messages
  std::uint64_t seed = 1;           ///< default seed (the CLI's --seed overrides it)
  FlightPlan flight;
  /// What the filter knows (the file named by the scenario's `installation:` key, or embedded).
  config::Installation installation;
  MinsSpec mins;               ///< the MINS as simulated (truth)
  std::vector<SimuSpec> simu;  ///< the stations as simulated (truth), those of the installation in its order

  /// The truth of station `sensor_id`; throws tadds::Error naming the scenario and the ids it has.
  std::size_t station_index(std::uint32_t sensor_id) const;

  /// Throws tadds::Error naming the scenario source and the offending field.
  void validate() const;
};

/// Adds a station to the installation and its truth to the simulated stations.
void add_station(Scenario& s, const config::StationSpec& station, const StationTruth& truth);

/// The paper's conditions (docs/simulation.md): c_manoeuvre_plan() flown with
/// config::default_installation() (error-free MINS at 100 Hz; one SIMU, sensor_id 1, 200 Hz, on a
/// wing pylon at r^a = [-2, 4.5, 0.5] m; Table 4 grade; the paper's flexure and vibration) and the
/// truth ζ_stat = (0.5°, 1.0°, 1.0°) fixed; δr and the biases drawn per seed.
/// examples/scenarios/c_manoeuvre.yaml is the same scenario as a file.
Scenario default_scenario();

/// Reads a scenario file (YAML). Unknown keys, wrong types and bad values are tadds::Error naming
/// the file, line and key path (e.g. "truth[0].sensors.gyro_bias_dph"). An `installation:` path is
/// relative to the scenario file's directory.
Scenario load_scenario(const std::string& path);
/// Same from text; `source` names it in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);
/// The scenario as YAML in the file format (the installation embedded, every truth field written,
/// units in the keys): random parts are those of the installation's tolerances and grade.
std::string scenario_to_yaml(const Scenario& s);

}  // namespace tadds::sim
