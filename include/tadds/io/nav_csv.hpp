#pragma once
// MINS navigation files: one row per solution.
//
//   t_s,seq,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,qw_an,qx_an,qy_an,qz_an,
//   roll_rad,pitch_rad,yaw_rad,wx_ia_a_radps,wy_ia_a_radps,wz_ia_a_radps,
//   fx_a_mps2,fy_a_mps2,fz_a_mps2,validity
//
// n = NED, a = MINS body. q_an (a->n, w first) is what is read back; roll/pitch/yaw (3-2-1) are
// written for people and used only when a file has no quaternion columns. seq and validity are
// optional on input; rate and force columns too (validity then says they are missing).

#include <optional>
#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/io/csv.hpp"

namespace tadds::io {

const std::vector<std::string>& nav_csv_columns();
/// The row of `s` in the order of nav_csv_columns().
void nav_csv_row(const core::NavSample& s, std::vector<double>& out);

class NavCsvReader {
 public:
  explicit NavCsvReader(const std::string& path);
  std::optional<core::NavSample> next();
  const std::string& path() const { return csv_.path(); }

 private:
  CsvReader csv_;
  std::size_t c_t_, c_lat_, c_lon_, c_h_, c_v_[3];
  std::optional<std::size_t> c_q_[4], c_rpy_[3], c_w_[3], c_f_[3], c_seq_, c_valid_;
  std::uint64_t row_ = 0;
  std::optional<core::TimeNs> last_t_ns_;
};

class NavCsvWriter {
 public:
  explicit NavCsvWriter(const std::string& path, const std::vector<std::string>& comments = {});
  void write(const core::NavSample& s);
  void close() { csv_.close(); }

 private:
  CsvWriter csv_;
  std::vector<double> row_;
};

std::vector<core::NavSample> read_nav_csv(const std::string& path);
void write_nav_csv(const std::string& path, const std::vector<core::NavSample>& samples,
                   const std::vector<std::string>& comments = {});

}  // namespace tadds::io
