#pragma once
// The result of an alignment as a calibration (calibration.yaml, docs/installation.md): per
// station the estimated static mounting (the boresight a weapon or sensor alignment applies), its
// 1σ, the lever-arm correction and the sensor biases with their 1σ, health and time aligned. It is
// written atomically (temporary file, then rename) and can be given back as a warm start: the next
// alignment starts from the estimated mounting and lever arm with their 1σ inflated by a stated
// factor (time, temperature, handling between flights), not from the installation's tolerances.
// Biases are not carried over: they are turn-on constants that change from flight to flight.

#include <cstdint>
#include <string>
#include <vector>

#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::config {

struct StationCalibration {
  std::uint32_t sensor_id = 0;
  std::string name;
  std::string model;                                 ///< filter model name (tuning.hpp)
  double t_s = 0.0;                                  ///< time of validity [s] (the estimate's SIMU time stamp)
  double aligned_s = 0.0;                            ///< SIMU time aligned before it [s]
  std::uint64_t seq = 0;                             ///< the estimate's seq
  std::uint32_t health = 0;                          ///< HEALTH_* bits of the estimate
  core::Vec3 mounting_rpy_rad = core::Vec3::Zero();  ///< static mounting a->b, roll/pitch/yaw (installation convention)
  core::Vec3 zeta_stat_rad = core::Vec3::Zero();     ///< static misalignment against the installation's nominal, b
  core::Vec3 zeta_stat_sigma_rad = core::Vec3::Zero();
  core::Vec3 lever_arm_a_m = core::Vec3::Zero();      ///< nominal + estimated correction, a
  core::Vec3 lever_arm_err_a_m = core::Vec3::Zero();  ///< the estimated correction δr, a
  core::Vec3 lever_arm_err_sigma_a_m = core::Vec3::Zero();
  core::Vec3 accel_bias_b_mps2 = core::Vec3::Zero();
  core::Vec3 accel_bias_sigma_b_mps2 = core::Vec3::Zero();
  core::Vec3 gyro_bias_b_radps = core::Vec3::Zero();
  core::Vec3 gyro_bias_sigma_b_radps = core::Vec3::Zero();

  /// The static mounting a->b as a DCM.
  core::Mat3 c_ab() const;
};

struct Calibration {
  std::string installation;            ///< the installation's name
  std::string written_utc;             ///< ISO 8601
  std::string source = "calibration";  ///< file it was read from, for messages
  std::vector<StationCalibration> stations;

  const StationCalibration* find(std::uint32_t sensor_id) const;
};

/// The calibration of one station from its latest estimate; `aligned_s` is the SIMU time the
/// alignment ran for.
StationCalibration calibration_of(const pipeline::AlignmentEstimate& e, const StationSpec& station,
                                  const std::string& model, double aligned_s);

std::string calibration_to_yaml(const Calibration& c);
/// Throws tadds::Error naming the file, line and key for a bad file.
Calibration parse_calibration(const std::string& yaml_text, const std::string& source);
Calibration load_calibration(const std::string& path);
/// Writes `c` to `path` atomically (a temporary file in the same directory, then rename): a failed
/// write leaves no file under `path`; the error names the file and the OS error.
void write_calibration(const std::string& path, const Calibration& c);

/// Default factor on a calibration's 1σ for a warm start.
inline constexpr double kWarmStartInflation = 2.0;
/// The prior of a warm start from `c`: its static mounting and lever arm, their 1σ times
/// `inflation` (at least 0.1′ and 1 mm). Throws for an inflation below 1 or a calibration that
/// does not fit `station` (another sensor_id).
StationPrior warm_start_prior(const StationCalibration& c, const StationSpec& station,
                              double inflation = kWarmStartInflation);

}  // namespace tadds::config
