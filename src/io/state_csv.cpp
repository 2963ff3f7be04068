#include "tadds/io/state_csv.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "tadds/core/error.hpp"
#include "tadds/io/imu_csv.hpp"

namespace tadds::io {

namespace {

std::vector<std::string> make_columns() {
  std::vector<std::string> c = {"t_s", "seq"};
  for (const char* q : {"bn", "ab"})
    for (const char* k : {"qw", "qx", "qy", "qz"}) c.push_back(fmt::format("{}_{}", k, q));
  c.insert(c.end(), {"mount_roll_rad", "mount_pitch_rad", "mount_yaw_rad"});
  const auto add3 = [&](const char* name, const char* unit, const char* x, const char* y, const char* z) {
    for (const char* a : {x, y, z}) c.push_back(fmt::format("{}_{}_{}", name, a, unit));
  };
  add3("phi", "rad", "x", "y", "z");
  add3("phi_sigma", "rad", "x", "y", "z");
  add3("zeta", "rad", "x", "y", "z");
  add3("zeta_sigma", "rad", "x", "y", "z");
  add3("zeta_stat", "rad", "x", "y", "z");
  add3("zeta_stat_sigma", "rad", "x", "y", "z");
  add3("zeta_flex", "rad", "x", "y", "z");
  add3("zeta_flex_sigma", "rad", "x", "y", "z");
  add3("vel_err", "mps", "n", "e", "d");
  add3("vel_err_sigma", "mps", "n", "e", "d");
  add3("accel_bias", "mps2", "x", "y", "z");
  add3("accel_bias_sigma", "mps2", "x", "y", "z");
  add3("gyro_bias", "radps", "x", "y", "z");
  add3("gyro_bias_sigma", "radps", "x", "y", "z");
  add3("lever_arm_err", "m", "x", "y", "z");
  add3("lever_arm_err_sigma", "m", "x", "y", "z");
  c.insert(c.end(), {"vel_innov_nis", "att_innov_nis", "vel_updates", "att_updates", "vel_rejected", "att_rejected",
                     "imu_samples", "imu_gaps", "bad_samples", "denoise_delay_s", "health"});
  return c;
}

// The 3-vectors in column order (after the quaternions).
template <class E>
auto vectors(E& e) {
  return std::array{&e.mount_rpy_rad,           &e.phi_rad,           &e.phi_sigma_rad,           &e.zeta_rad,
                    &e.zeta_sigma_rad,          &e.zeta_stat_rad,     &e.zeta_stat_sigma_rad,     &e.zeta_flex_rad,
                    &e.zeta_flex_sigma_rad,     &e.vel_err_n_mps,     &e.vel_err_sigma_n_mps,     &e.accel_bias_b_mps2,
                    &e.accel_bias_sigma_b_mps2, &e.gyro_bias_b_radps, &e.gyro_bias_sigma_b_radps, &e.lever_arm_err_a_m,
                    &e.lever_arm_err_sigma_a_m};
}

}  // namespace

const std::vector<std::string>& state_csv_columns() {
  static const std::vector<std::string> c = make_columns();
  return c;
}

void state_csv_row(const pipeline::AlignmentEstimate& e, std::vector<double>& v) {
  v.clear();
  v.reserve(state_csv_columns().size());
  v.push_back(core::ns_to_s(e.stamp_ns));
  v.push_back(static_cast<double>(e.seq));
  for (const core::Quat& q : {e.q_bn, e.q_ab}) v.insert(v.end(), {q.w(), q.x(), q.y(), q.z()});
  for (const core::Vec3* x : vectors(e)) v.insert(v.end(), {x->x(), x->y(), x->z()});
  v.insert(v.end(),
           {e.vel_innov_nis, e.att_innov_nis, static_cast<double>(e.vel_updates), static_cast<double>(e.att_updates),
            static_cast<double>(e.vel_rejected), static_cast<double>(e.att_rejected),
            static_cast<double>(e.imu_samples), static_cast<double>(e.imu_gaps), static_cast<double>(e.bad_samples),
            e.denoise_delay_s, static_cast<double>(e.health)});
}

StateCsvWriter::StateCsvWriter(const std::string& path, const std::vector<std::string>& comments)
    : csv_(path, state_csv_columns(), comments) {}

void StateCsvWriter::write(const pipeline::AlignmentEstimate& e) {
  state_csv_row(e, row_);
  csv_.row(row_);
}

StateCsvReader::StateCsvReader(const std::string& path, std::uint32_t sensor_id) : csv_(path), sensor_id_(sensor_id) {
  for (const std::string& c : state_csv_columns()) {
    // Files written before the flexure part was reported lack its columns: ζ_flex = ζ − ζ_stat, σ unknown (0).
    const bool optional = c.rfind("zeta_flex", 0) == 0;
    cols_.push_back(optional && !csv_.has(c) ? kAbsent : csv_.index(c));
  }
}

std::optional<pipeline::AlignmentEstimate> StateCsvReader::next() {
  if (!csv_.next()) return std::nullopt;  // a torn last line ends the data (CsvReader)
  pipeline::AlignmentEstimate e;
  e.sensor_id = sensor_id_;
  std::size_t k = 0;
  const auto get = [&]() { return csv_.get(cols_[k++]); };
  const auto get_u = [&]() { return csv_.get_uint(cols_[k++]); };
  e.stamp_ns = core::s_to_ns(csv_.get(cols_[k++], core::limits::kTime_s));
  e.seq = get_u();
  for (core::Quat* q : {&e.q_bn, &e.q_ab}) {
    const double w = get(), x = get(), y = get(), z = get();
    *q = core::Quat(w, x, y, z);
  }
  for (core::Vec3* x : vectors(e)) {
    if (cols_[k] == kAbsent) {
      k += 3;
      *x = x == &e.zeta_flex_rad ? core::Vec3(e.zeta_rad - e.zeta_stat_rad) : core::Vec3::Zero();
      continue;
    }
    const double a = get(), b = get(), c = get();
    *x = core::Vec3(a, b, c);
  }
  e.vel_innov_nis = get();
  e.att_innov_nis = get();
  e.vel_updates = static_cast<std::uint32_t>(get_u());
  e.att_updates = static_cast<std::uint32_t>(get_u());
  e.vel_rejected = static_cast<std::uint32_t>(get_u());
  e.att_rejected = static_cast<std::uint32_t>(get_u());
  e.imu_samples = get_u();
  e.imu_gaps = static_cast<std::uint32_t>(get_u());
  e.bad_samples = static_cast<std::uint32_t>(get_u());
  e.denoise_delay_s = get();
  e.health = static_cast<std::uint32_t>(get_u());
  return e;
}

std::vector<pipeline::AlignmentEstimate> read_state_csv(const std::string& path, std::uint32_t sensor_id) {
  StateCsvReader r(path, sensor_id);
  std::vector<pipeline::AlignmentEstimate> out;
  while (auto e = r.next()) out.push_back(*e);
  return out;
}

}  // namespace tadds::io
