#include "tadds/dds/format.hpp"

#include <fmt/format.h>

#include <array>

#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"

namespace tadds::dds {
namespace {

using tadds::units::kRadToDeg;

std::string vec(const std::array<double, 3>& v, double scale, const char* spec = "{:+.6g}") {
  return fmt::format("[{}, {}, {}]", fmt::format(fmt::runtime(spec), v[0] * scale),
                     fmt::format(fmt::runtime(spec), v[1] * scale), fmt::format(fmt::runtime(spec), v[2] * scale));
}

core::Vec3 rpy_deg(const std::array<double, 4>& q) {
  return core::quat_to_euler(core::Quat(q[0], q[1], q[2], q[3]).normalized()) * kRadToDeg;
}

double t_s(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;
}

}  // namespace

const char* to_string(tadds::FilterVariant v) {
  switch (v) {
    case tadds::FILTER_V:
      return "V";
    case tadds::FILTER_VATT:
      return "V&ATT";
    case tadds::FILTER_VATT_WAVELET:
      return "V&ATT+wavelet";
  }
  return "?";
}

std::string health_names(std::uint32_t h) {
  static constexpr std::pair<std::uint32_t, const char*> kBits[] = {
      {tadds::HEALTH_CONVERGED, "CONVERGED"},
      {tadds::HEALTH_DEGRADED, "DEGRADED"},
      {tadds::HEALTH_MINS_STALE, "MINS_STALE"},
      {tadds::HEALTH_IMU_GAP, "IMU_GAP"},
      {tadds::HEALTH_COVARIANCE_FAULT, "COVARIANCE_FAULT"},
      {tadds::HEALTH_INNOVATION_GATED, "INNOVATION_GATED"},
      {tadds::HEALTH_DEADLINE_MISSED, "DEADLINE_MISSED"},
      {tadds::HEALTH_BAD_INPUT, "BAD_INPUT"},
      {tadds::HEALTH_WARM_START, "WARM_START"}};
  std::string out;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kBits) {
    known |= bit;
    if (h & bit) out += (out.empty() ? "" : "|") + std::string(name);
  }
  if (h & ~known) out += fmt::format("{}0x{:x}", out.empty() ? "" : "|", h & ~known);
  return out.empty() ? "OK" : out;
}

std::string to_text(const tadds::ImuSample& m) {
  return fmt::format("imu sensor={} seq={} t={:.9f}s dt={:.3f}ms dtheta_b={} rad dv_b={} m/s status=0x{:x}",
                     m.sensor_id(), m.seq(), t_s(m.stamp_ns()), m.interval_ns() * 1e-6, vec(m.dtheta_b(), 1.0),
                     vec(m.dv_b(), 1.0), m.status());
}

std::string to_text(const tadds::NavSolution& m) {
  const core::Vec3 e = rpy_deg(m.q_an());
  return fmt::format(
      "nav source={} seq={} t={:.9f}s lat={:.7f}° lon={:.7f}° h={:.2f}m v_ned={} m/s rpy=[{:+.4f}, {:+.4f}, {:+.4f}]° "
      "omega_ia_a={} °/s f_a={} m/s² valid=0x{:x}",
      m.source_id(), m.seq(), t_s(m.stamp_ns()), m.lat_rad() * kRadToDeg, m.lon_rad() * kRadToDeg, m.height_m(),
      vec(m.vel_n_mps(), 1.0, "{:+.3f}"), e.x(), e.y(), e.z(), vec(m.omega_ia_a_radps(), kRadToDeg, "{:+.4f}"),
      vec(m.f_a_mps2(), 1.0, "{:+.4f}"), m.validity());
}

std::string to_text(const tadds::AlignmentState& m) {
  const double arcmin = 1.0 / tadds::units::kArcminToRad;
  const double dph = 1.0 / tadds::units::kDegPerHour_radps;
  const double ug = 1.0 / tadds::units::kMicroG_mps2;
  const auto& mr = m.mount_rpy_rad();
  return fmt::format(
      "alignment sensor={} seq={} t={:.3f}s variant={} health={} producer={}\n"
      "  mounting rpy     = [{:+.4f}, {:+.4f}, {:+.4f}]°\n"
      "  zeta             = {} ± {} arcmin\n"
      "  zeta_stat        = {} ± {} arcmin\n"
      "  phi              = {} ± {} arcmin\n"
      "  gyro bias        = {} ± {} °/h\n"
      "  accel bias       = {} ± {} µg\n"
      "  lever-arm error  = {} ± {} m\n"
      "  NIS vel/att = {:.2f}/{:.2f}  updates vel/att = {}/{} (rejected {}/{})  imu samples {} gaps {} bad {}  "
      "denoise delay {:.3f}s",
      m.sensor_id(), m.seq(), t_s(m.stamp_ns()), to_string(m.variant()), health_names(m.health()),
      m.producer().to_string(), mr[0] * kRadToDeg, mr[1] * kRadToDeg, mr[2] * kRadToDeg,
      vec(m.zeta_rad(), arcmin, "{:+.3f}"), vec(m.zeta_sigma_rad(), arcmin, "{:.3f}"),
      vec(m.zeta_stat_rad(), arcmin, "{:+.3f}"), vec(m.zeta_stat_sigma_rad(), arcmin, "{:.3f}"),
      vec(m.phi_rad(), arcmin, "{:+.3f}"), vec(m.phi_sigma_rad(), arcmin, "{:.3f}"),
      vec(m.gyro_bias_b_radps(), dph, "{:+.3f}"), vec(m.gyro_bias_sigma_b_radps(), dph, "{:.3f}"),
      vec(m.accel_bias_b_mps2(), ug, "{:+.1f}"), vec(m.accel_bias_sigma_b_mps2(), ug, "{:.1f}"),
      vec(m.lever_arm_err_a_m(), 1.0, "{:+.3f}"), vec(m.lever_arm_err_sigma_a_m(), 1.0, "{:.3f}"), m.vel_innov_nis(),
      m.att_innov_nis(), m.vel_updates(), m.att_updates(), m.vel_rejected(), m.att_rejected(), m.imu_samples(),
      m.imu_gaps(), m.bad_samples(), m.denoise_delay_s());
}

nlohmann::json to_json(const tadds::ImuSample& m) {
  return {{"type", "ImuSample"},
          {"sensor_id", m.sensor_id()},
          {"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"interval_ns", m.interval_ns()},
          {"dtheta_b", m.dtheta_b()},
          {"dv_b", m.dv_b()},
          {"status", m.status()}};
}

nlohmann::json to_json(const tadds::NavSolution& m) {
  return {{"type", "NavSolution"},    {"source_id", m.source_id()},
          {"seq", m.seq()},           {"stamp_ns", m.stamp_ns()},
          {"lat_rad", m.lat_rad()},   {"lon_rad", m.lon_rad()},
          {"height_m", m.height_m()}, {"vel_n_mps", m.vel_n_mps()},
          {"q_an", m.q_an()},         {"omega_ia_a_radps", m.omega_ia_a_radps()},
          {"f_a_mps2", m.f_a_mps2()}, {"validity", m.validity()}};
}

nlohmann::json to_json(const tadds::AlignmentState& m) {
  return {{"type", "AlignmentState"},
          {"sensor_id", m.sensor_id()},
          {"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"variant", to_string(m.variant())},
          {"q_bn", m.q_bn()},
          {"q_ab", m.q_ab()},
          {"mount_rpy_rad", m.mount_rpy_rad()},
          {"phi_rad", m.phi_rad()},
          {"phi_sigma_rad", m.phi_sigma_rad()},
          {"zeta_rad", m.zeta_rad()},
          {"zeta_sigma_rad", m.zeta_sigma_rad()},
          {"zeta_stat_rad", m.zeta_stat_rad()},
          {"zeta_stat_sigma_rad", m.zeta_stat_sigma_rad()},
          {"vel_err_n_mps", m.vel_err_n_mps()},
          {"vel_err_sigma_n_mps", m.vel_err_sigma_n_mps()},
          {"accel_bias_b_mps2", m.accel_bias_b_mps2()},
          {"accel_bias_sigma_b_mps2", m.accel_bias_sigma_b_mps2()},
          {"gyro_bias_b_radps", m.gyro_bias_b_radps()},
          {"gyro_bias_sigma_b_radps", m.gyro_bias_sigma_b_radps()},
          {"lever_arm_err_a_m", m.lever_arm_err_a_m()},
          {"lever_arm_err_sigma_a_m", m.lever_arm_err_sigma_a_m()},
          {"vel_innov_nis", m.vel_innov_nis()},
          {"att_innov_nis", m.att_innov_nis()},
          {"vel_updates", m.vel_updates()},
          {"att_updates", m.att_updates()},
          {"vel_rejected", m.vel_rejected()},
          {"att_rejected", m.att_rejected()},
          {"imu_samples", m.imu_samples()},
          {"imu_gaps", m.imu_gaps()},
          {"bad_samples", m.bad_samples()},
          {"denoise_delay_s", m.denoise_delay_s()},
          {"health", m.health()},
          {"health_names", health_names(m.health())},
          {"producer", m.producer().to_string()}};
}

}  // namespace tadds::dds
