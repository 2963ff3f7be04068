#pragma once
// IMU sample files: one row per sample, increments over the sample interval.
//
//   t_s,dt_s,seq,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,status
//
// t_s is the end of the interval [s] on the common time base (read back to the exact ns for |t| < 2^51 ns, ~26 days;
// within 250 ns on a Unix-epoch time base: docs/conventions.md); dt_s the interval [s]; dtheta_* angle increments [rad]
// and dv_* velocity increments [m/s] in the IMU's body frame. seq and status are optional on input (default: row index,
// 0). Reading rejects non-finite values, dt_s <= 0 and time stamps that do not increase, naming the file, line and
// column.

#include <optional>
#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/io/csv.hpp"

namespace tadds::io {

/// The column names of an IMU file, in the order written.
const std::vector<std::string>& imu_csv_columns();
/// The row of `s` in the order of imu_csv_columns().
void imu_csv_row(const core::ImuIncrement& s, std::vector<double>& out);

/// Streams an IMU file one sample at a time.
class ImuCsvReader {
 public:
  explicit ImuCsvReader(const std::string& path);
  /// Next sample, or nullopt at the end of the file. Throws tadds::Error on bad data.
  std::optional<core::ImuIncrement> next();
  const std::string& path() const { return csv_.path(); }

 private:
  CsvReader csv_;
  std::size_t c_t_, c_dt_, c_dth_[3], c_dv_[3];
  std::optional<std::size_t> c_seq_, c_status_;
  std::uint64_t row_ = 0;
  std::optional<core::TimeNs> last_t_ns_;
};

class ImuCsvWriter {
 public:
  explicit ImuCsvWriter(const std::string& path, const std::vector<std::string>& comments = {});
  void write(const core::ImuIncrement& s);
  void close() { csv_.close(); }

 private:
  CsvWriter csv_;
  std::vector<double> row_;
};

std::vector<core::ImuIncrement> read_imu_csv(const std::string& path);
void write_imu_csv(const std::string& path, const std::vector<core::ImuIncrement>& samples,
                   const std::vector<std::string>& comments = {});

}  // namespace tadds::io
