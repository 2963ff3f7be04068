#include "tadds/io/imu_csv.hpp"

#include <fmt/format.h>

#include <cmath>

#include "tadds/core/error.hpp"

namespace tadds::io {

const std::vector<std::string>& imu_csv_columns() {
  static const std::vector<std::string> cols = {"t_s",          "dt_s",     "seq",      "dtheta_x_rad", "dtheta_y_rad",
                                                "dtheta_z_rad", "dv_x_mps", "dv_y_mps", "dv_z_mps",     "status"};
  return cols;
}

ImuCsvReader::ImuCsvReader(const std::string& path) : csv_(path) {
  c_t_ = csv_.index("t_s");
  c_dt_ = csv_.index("dt_s");
  const char* ax = "xyz";
  for (int i = 0; i < 3; ++i) {
    c_dth_[i] = csv_.index(fmt::format("dtheta_{}_rad", ax[i]));
    c_dv_[i] = csv_.index(fmt::format("dv_{}_mps", ax[i]));
  }
  if (csv_.has("seq")) c_seq_ = csv_.index("seq");
  if (csv_.has("status")) c_status_ = csv_.index("status");
}

std::optional<core::ImuIncrement> ImuCsvReader::next() {
  if (!csv_.next()) return std::nullopt;
  core::ImuIncrement s;
  namespace lim = core::limits;
  s.stamp_ns = core::s_to_ns(csv_.get(c_t_, lim::kTime_s));
  s.dt_s = csv_.get(c_dt_, lim::kImuInterval_s);
  if (last_t_ns_ && s.stamp_ns <= *last_t_ns_)
    throw Error(fmt::format("{}: time stamp does not increase (previous row t_s = {})", csv_.where(c_t_),
                            core::ns_to_s(*last_t_ns_)));
  last_t_ns_ = s.stamp_ns;
  for (int i = 0; i < 3; ++i) {
    s.dtheta_b_rad[i] = csv_.get(c_dth_[i], lim::angle_increment(s.dt_s));
    s.dv_b_mps[i] = csv_.get(c_dv_[i], lim::velocity_increment(s.dt_s));
  }
  s.seq = c_seq_ ? csv_.get_uint(*c_seq_) : row_;
  s.status = c_status_ ? static_cast<std::uint32_t>(csv_.get_uint(*c_status_)) : 0U;
  ++row_;
  return s;
}

ImuCsvWriter::ImuCsvWriter(const std::string& path, const std::vector<std::string>& comments)
    : csv_(path, imu_csv_columns(), comments) {}

void imu_csv_row(const core::ImuIncrement& s, std::vector<double>& out) {
  out = {core::ns_to_s(s.stamp_ns),
         s.dt_s,
         static_cast<double>(s.seq),
         s.dtheta_b_rad.x(),
         s.dtheta_b_rad.y(),
         s.dtheta_b_rad.z(),
         s.dv_b_mps.x(),
         s.dv_b_mps.y(),
         s.dv_b_mps.z(),
         static_cast<double>(s.status)};
}

void ImuCsvWriter::write(const core::ImuIncrement& s) {
  imu_csv_row(s, row_);
  csv_.row(row_);
}

std::vector<core::ImuIncrement> read_imu_csv(const std::string& path) {
  ImuCsvReader r(path);
  std::vector<core::ImuIncrement> out;
  while (auto s = r.next()) out.push_back(*s);
  return out;
}

void write_imu_csv(const std::string& path, const std::vector<core::ImuIncrement>& samples,
                   const std::vector<std::string>& comments) {
  ImuCsvWriter w(path, comments);
  for (const auto& s : samples) w.write(s);
  w.close();
}

}  // namespace tadds::io
