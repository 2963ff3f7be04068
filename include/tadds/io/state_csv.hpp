#pragma once
// Alignment state files: one row per AlignmentEstimate (pipeline/alignment_estimate.hpp, field for
// field the IDL AlignmentState), units in the column names:
//
//   t_s,seq,qw_bn..qz_bn,qw_ab..qz_ab,mount_roll_rad..,phi_*_rad,phi_sigma_*_rad,zeta_*_rad,
//   zeta_sigma_*_rad,zeta_stat_*_rad,zeta_stat_sigma_*_rad,vel_err_*_mps,vel_err_sigma_*_mps,
//   accel_bias_*_mps2,accel_bias_sigma_*_mps2,gyro_bias_*_radps,gyro_bias_sigma_*_radps,
//   lever_arm_err_*_m,lever_arm_err_sigma_*_m,vel_innov_nis,att_innov_nis,vel_updates,att_updates,
//   vel_rejected,att_rejected,imu_samples,imu_gaps,bad_samples,denoise_delay_s,health
//
// Written by `tadds align` (offline: one file; live and `tadds record`: per sensor, through an
// io::CsvAppender, a whole row per write, so a killed writer leaves complete rows) and read back
// by the resume of a restarted aligner and by the tests.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tadds/io/csv.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"

namespace tadds::io {

/// The column names of a state file, in the order written.
const std::vector<std::string>& state_csv_columns();
/// The row of `e` in that order.
void state_csv_row(const pipeline::AlignmentEstimate& e, std::vector<double>& out);

/// A whole state file (offline); see CsvWriter.
class StateCsvWriter {
 public:
  explicit StateCsvWriter(const std::string& path, const std::vector<std::string>& comments = {});
  void write(const pipeline::AlignmentEstimate& e);
  void close() { csv_.close(); }

 private:
  CsvWriter csv_;
  std::vector<double> row_;
};

/// Streams a state file. The sensor_id is not a column: it is `sensor_id`. Files without the
/// zeta_flex columns (written before they existed) read with ζ_flex = ζ − ζ_stat and its σ 0.
class StateCsvReader {
 public:
  StateCsvReader(const std::string& path, std::uint32_t sensor_id);
  /// Next estimate, or nullopt at the end. Throws tadds::Error on bad data, except for a torn
  /// final line (no line end: a writer cut off in the row), which ends the data and sets
  /// torn_final_line().
  std::optional<pipeline::AlignmentEstimate> next();
  bool torn_final_line() const { return csv_.torn(); }

 private:
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);  ///< an optional column the file lacks
  CsvReader csv_;
  std::uint32_t sensor_id_;
  std::vector<std::size_t> cols_;
};

/// Every estimate of a state file.
std::vector<pipeline::AlignmentEstimate> read_state_csv(const std::string& path, std::uint32_t sensor_id);

}  // namespace tadds::io
