#include "tadds/io/nav_csv.hpp"

#include <fmt/format.h>

#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/io/imu_csv.hpp"

namespace tadds::io {

const std::vector<std::string>& nav_csv_columns() {
  static const std::vector<std::string> cols = {
      "t_s",           "seq",           "lat_rad",   "lon_rad",   "h_m",       "vn_mps",    "ve_mps",  "vd_mps",
      "qw_an",         "qx_an",         "qy_an",     "qz_an",     "roll_rad",  "pitch_rad", "yaw_rad", "wx_ia_a_radps",
      "wy_ia_a_radps", "wz_ia_a_radps", "fx_a_mps2", "fy_a_mps2", "fz_a_mps2", "validity"};
  return cols;
}

namespace {
std::optional<std::size_t> opt_index(const CsvReader& csv, const std::string& name) {
  if (csv.has(name)) return csv.index(name);
  return std::nullopt;
}
}  // namespace

NavCsvReader::NavCsvReader(const std::string& path) : csv_(path) {
  c_t_ = csv_.index("t_s");
  c_lat_ = csv_.index("lat_rad");
  c_lon_ = csv_.index("lon_rad");
  c_h_ = csv_.index("h_m");
  c_v_[0] = csv_.index("vn_mps");
  c_v_[1] = csv_.index("ve_mps");
  c_v_[2] = csv_.index("vd_mps");
  const char* q[4] = {"qw_an", "qx_an", "qy_an", "qz_an"};
  const char* rpy[3] = {"roll_rad", "pitch_rad", "yaw_rad"};
  const char* ax = "xyz";
  for (int i = 0; i < 4; ++i) c_q_[i] = opt_index(csv_, q[i]);
  for (int i = 0; i < 3; ++i) {
    c_rpy_[i] = opt_index(csv_, rpy[i]);
    c_w_[i] = opt_index(csv_, fmt::format("w{}_ia_a_radps", ax[i]));
    c_f_[i] = opt_index(csv_, fmt::format("f{}_a_mps2", ax[i]));
  }
  c_seq_ = opt_index(csv_, "seq");
  c_valid_ = opt_index(csv_, "validity");
  const bool have_q = c_q_[0] && c_q_[1] && c_q_[2] && c_q_[3];
  const bool have_rpy = c_rpy_[0] && c_rpy_[1] && c_rpy_[2];
  if (!have_q && !have_rpy)
    throw Error(
        fmt::format("{}: no attitude columns: need qw_an,qx_an,qy_an,qz_an or "
                    "roll_rad,pitch_rad,yaw_rad",
                    path));
}

std::optional<core::NavSample> NavCsvReader::next() {
  if (!csv_.next()) return std::nullopt;
  core::NavSample s;
  namespace lim = core::limits;
  s.stamp_ns = core::s_to_ns(csv_.get(c_t_, lim::kTime_s));
  if (last_t_ns_ && s.stamp_ns <= *last_t_ns_)
    throw Error(fmt::format("{}: time stamp does not increase (previous row t_s = {})", csv_.where(c_t_),
                            core::ns_to_s(*last_t_ns_)));
  last_t_ns_ = s.stamp_ns;
  s.lat_rad = csv_.get(c_lat_);
  if (!lim::kLatitude_rad.contains(s.lat_rad))
    throw Error(
        fmt::format("{}: latitude {} outside [-pi/2, pi/2] rad (degrees given?)", csv_.where(c_lat_), s.lat_rad));
  s.lon_rad = csv_.get(c_lon_, lim::kLongitude_rad);
  s.h_m = csv_.get(c_h_, lim::kHeight_m);
  for (int i = 0; i < 3; ++i) s.vel_n_mps[i] = csv_.get(c_v_[i], lim::kVelocity_mps);
  std::uint32_t valid = core::kNavValidAll;
  if (c_q_[0] && c_q_[1] && c_q_[2] && c_q_[3]) {
    core::Quat q(csv_.get(*c_q_[0]), csv_.get(*c_q_[1]), csv_.get(*c_q_[2]), csv_.get(*c_q_[3]));
    const double n = q.norm();
    if (std::fabs(n - 1.0) > 1e-6)
      throw Error(fmt::format("{}: attitude quaternion has norm {} (must be 1)", csv_.where(*c_q_[0]), n));
    s.q_an = q.normalized();
  } else {
    const double roll = csv_.get(*c_rpy_[0], lim::kEulerAngle_rad);
    const double pitch = csv_.get(*c_rpy_[1], lim::kPitch_rad);
    const double yaw = csv_.get(*c_rpy_[2], lim::kEulerAngle_rad);
    s.q_an = core::euler_to_quat(core::Vec3(roll, pitch, yaw));
  }
  if (c_w_[0] && c_w_[1] && c_w_[2]) {
    for (int i = 0; i < 3; ++i) s.omega_ia_a_radps[i] = csv_.get(*c_w_[i], lim::kRate_radps);
  } else {
    valid &= ~static_cast<std::uint32_t>(core::kNavValidRate);
  }
  if (c_f_[0] && c_f_[1] && c_f_[2]) {
    for (int i = 0; i < 3; ++i) s.f_a_mps2[i] = csv_.get(*c_f_[i], lim::kSpecificForce_mps2);
  } else {
    valid &= ~static_cast<std::uint32_t>(core::kNavValidForce);
  }
  s.seq = c_seq_ ? csv_.get_uint(*c_seq_) : row_;
  s.validity = c_valid_ ? static_cast<std::uint32_t>(csv_.get_uint(*c_valid_)) : valid;
  ++row_;
  return s;
}

NavCsvWriter::NavCsvWriter(const std::string& path, const std::vector<std::string>& comments)
    : csv_(path, nav_csv_columns(), comments) {}

void nav_csv_row(const core::NavSample& s, std::vector<double>& out) {
  const core::Vec3 rpy = core::quat_to_euler(s.q_an);
  out = {core::ns_to_s(s.stamp_ns),
         static_cast<double>(s.seq),
         s.lat_rad,
         s.lon_rad,
         s.h_m,
         s.vel_n_mps.x(),
         s.vel_n_mps.y(),
         s.vel_n_mps.z(),
         s.q_an.w(),
         s.q_an.x(),
         s.q_an.y(),
         s.q_an.z(),
         rpy.x(),
         rpy.y(),
         rpy.z(),
         s.omega_ia_a_radps.x(),
         s.omega_ia_a_radps.y(),
         s.omega_ia_a_radps.z(),
         s.f_a_mps2.x(),
         s.f_a_mps2.y(),
         s.f_a_mps2.z(),
         static_cast<double>(s.validity)};
}

void NavCsvWriter::write(const core::NavSample& s) {
  nav_csv_row(s, row_);
  csv_.row(row_);
}

std::vector<core::NavSample> read_nav_csv(const std::string& path) {
  NavCsvReader r(path);
  std::vector<core::NavSample> out;
  while (auto s = r.next()) out.push_back(*s);
  return out;
}

void write_nav_csv(const std::string& path, const std::vector<core::NavSample>& samples,
                   const std::vector<std::string>& comments) {
  NavCsvWriter w(path, comments);
  for (const auto& s : samples) w.write(s);
  w.close();
}

}  // namespace tadds::io
