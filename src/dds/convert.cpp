#include "tadds/dds/convert.hpp"

#include <array>
#include <cmath>

namespace tadds::dds {

static_assert(static_cast<std::uint32_t>(tadds::FilterVariant::FILTER_V) ==
              static_cast<std::uint32_t>(pipeline::FilterVariant::kV));
static_assert(static_cast<std::uint32_t>(tadds::FilterVariant::FILTER_VATT) ==
              static_cast<std::uint32_t>(pipeline::FilterVariant::kVAtt));
static_assert(static_cast<std::uint32_t>(tadds::FilterVariant::FILTER_VATT_WAVELET) ==
              static_cast<std::uint32_t>(pipeline::FilterVariant::kVAttWavelet));
static_assert(tadds::HEALTH_CONVERGED == pipeline::kHealthConverged &&
                  tadds::HEALTH_DEGRADED == pipeline::kHealthDegraded &&
                  tadds::HEALTH_MINS_STALE == pipeline::kHealthMinsStale &&
                  tadds::HEALTH_IMU_GAP == pipeline::kHealthImuGap &&
                  tadds::HEALTH_COVARIANCE_FAULT == pipeline::kHealthCovarianceFault &&
                  tadds::HEALTH_INNOVATION_GATED == pipeline::kHealthInnovationGated &&
                  tadds::HEALTH_DEADLINE_MISSED == pipeline::kHealthDeadlineMissed &&
                  tadds::HEALTH_BAD_INPUT == pipeline::kHealthBadInput,
              "the IDL's HEALTH_* bits and pipeline::HealthBits must agree");

namespace {
std::array<double, 3> arr(const core::Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
core::Vec3 vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
std::array<double, 4> arr(const core::Quat& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}
core::Quat quat(const std::array<double, 4>& a) {
  return {a[0], a[1], a[2], a[3]};
}
}  // namespace

namespace {
// ImuSample and ImuStreamSample have the same members.
template <class Msg>
void fill_imu(const core::ImuIncrement& s, std::uint32_t sensor_id, Msg& m) {
  m.sensor_id(sensor_id);
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.interval_ns(static_cast<std::uint32_t>(std::llround(s.dt_s * 1e9)));
  m.dtheta_b(arr(s.dtheta_b_rad));
  m.dv_b(arr(s.dv_b_mps));
  m.status(s.status);
}

template <class Msg>
core::ImuIncrement imu_from(const Msg& m) {
  core::ImuIncrement s;
  s.stamp_ns = m.stamp_ns();
  s.dt_s = core::ns_to_s(m.interval_ns());
  s.dtheta_b_rad = vec(m.dtheta_b());
  s.dv_b_mps = vec(m.dv_b());
  s.seq = m.seq();
  s.status = m.status();
  return s;
}
}  // namespace

tadds::ImuSample to_msg(const core::ImuIncrement& s, std::uint32_t sensor_id) {
  tadds::ImuSample m;
  fill_imu(s, sensor_id, m);
  return m;
}

core::ImuIncrement from_msg(const tadds::ImuSample& m) {
  return imu_from(m);
}

void to_msg(const core::ImuIncrement& s, std::uint32_t sensor_id, tadds::ImuStreamSample& m) {
  fill_imu(s, sensor_id, m);
}

core::ImuIncrement from_msg(const tadds::ImuStreamSample& m) {
  return imu_from(m);
}

tadds::NavSolution to_msg(const core::NavSample& s, std::uint32_t source_id) {
  tadds::NavSolution m;
  m.source_id(source_id);
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.lat_rad(s.lat_rad);
  m.lon_rad(s.lon_rad);
  m.height_m(s.h_m);
  m.vel_n_mps(arr(s.vel_n_mps));
  m.q_an({s.q_an.w(), s.q_an.x(), s.q_an.y(), s.q_an.z()});
  m.omega_ia_a_radps(arr(s.omega_ia_a_radps));
  m.f_a_mps2(arr(s.f_a_mps2));
  m.validity(s.validity);
  return m;
}

core::NavSample from_msg(const tadds::NavSolution& m) {
  core::NavSample s;
  s.stamp_ns = m.stamp_ns();
  s.lat_rad = m.lat_rad();
  s.lon_rad = m.lon_rad();
  s.h_m = m.height_m();
  s.vel_n_mps = vec(m.vel_n_mps());
  const auto& q = m.q_an();
  s.q_an = core::Quat(q[0], q[1], q[2], q[3]);
  s.omega_ia_a_radps = vec(m.omega_ia_a_radps());
  s.f_a_mps2 = vec(m.f_a_mps2());
  s.seq = m.seq();
  s.validity = m.validity();
  return s;
}

tadds::AlignmentState to_msg(const pipeline::AlignmentEstimate& e) {
  tadds::AlignmentState m;
  m.sensor_id(e.sensor_id);
  m.seq(e.seq);
  m.stamp_ns(e.stamp_ns);
  m.variant(static_cast<tadds::FilterVariant>(static_cast<std::uint32_t>(e.variant)));
  m.q_bn(arr(e.q_bn));
  m.q_ab(arr(e.q_ab));
  m.mount_rpy_rad(arr(e.mount_rpy_rad));
  m.phi_rad(arr(e.phi_rad));
  m.phi_sigma_rad(arr(e.phi_sigma_rad));
  m.zeta_rad(arr(e.zeta_rad));
  m.zeta_sigma_rad(arr(e.zeta_sigma_rad));
  m.zeta_stat_rad(arr(e.zeta_stat_rad));
  m.zeta_stat_sigma_rad(arr(e.zeta_stat_sigma_rad));
  m.zeta_flex_rad(arr(e.zeta_flex_rad));
  m.zeta_flex_sigma_rad(arr(e.zeta_flex_sigma_rad));
  m.vel_err_n_mps(arr(e.vel_err_n_mps));
  m.vel_err_sigma_n_mps(arr(e.vel_err_sigma_n_mps));
  m.accel_bias_b_mps2(arr(e.accel_bias_b_mps2));
  m.accel_bias_sigma_b_mps2(arr(e.accel_bias_sigma_b_mps2));
  m.gyro_bias_b_radps(arr(e.gyro_bias_b_radps));
  m.gyro_bias_sigma_b_radps(arr(e.gyro_bias_sigma_b_radps));
  m.lever_arm_err_a_m(arr(e.lever_arm_err_a_m));
  m.lever_arm_err_sigma_a_m(arr(e.lever_arm_err_sigma_a_m));
  m.vel_innov_nis(e.vel_innov_nis);
  m.att_innov_nis(e.att_innov_nis);
  m.vel_updates(e.vel_updates);
  m.att_updates(e.att_updates);
  m.vel_rejected(e.vel_rejected);
  m.att_rejected(e.att_rejected);
  m.imu_samples(e.imu_samples);
  m.imu_gaps(e.imu_gaps);
  m.bad_samples(e.bad_samples);
  m.denoise_delay_s(e.denoise_delay_s);
  m.health(e.health);
  return m;
}

pipeline::AlignmentEstimate from_msg(const tadds::AlignmentState& m) {
  pipeline::AlignmentEstimate e;
  e.sensor_id = m.sensor_id();
  e.seq = m.seq();
  e.stamp_ns = m.stamp_ns();
  e.variant = static_cast<pipeline::FilterVariant>(static_cast<std::uint32_t>(m.variant()));
  e.q_bn = quat(m.q_bn());
  e.q_ab = quat(m.q_ab());
  e.mount_rpy_rad = vec(m.mount_rpy_rad());
  e.phi_rad = vec(m.phi_rad());
  e.phi_sigma_rad = vec(m.phi_sigma_rad());
  e.zeta_rad = vec(m.zeta_rad());
  e.zeta_sigma_rad = vec(m.zeta_sigma_rad());
  e.zeta_stat_rad = vec(m.zeta_stat_rad());
  e.zeta_stat_sigma_rad = vec(m.zeta_stat_sigma_rad());
  e.zeta_flex_rad = vec(m.zeta_flex_rad());
  e.zeta_flex_sigma_rad = vec(m.zeta_flex_sigma_rad());
  e.vel_err_n_mps = vec(m.vel_err_n_mps());
  e.vel_err_sigma_n_mps = vec(m.vel_err_sigma_n_mps());
  e.accel_bias_b_mps2 = vec(m.accel_bias_b_mps2());
  e.accel_bias_sigma_b_mps2 = vec(m.accel_bias_sigma_b_mps2());
  e.gyro_bias_b_radps = vec(m.gyro_bias_b_radps());
  e.gyro_bias_sigma_b_radps = vec(m.gyro_bias_sigma_b_radps());
  e.lever_arm_err_a_m = vec(m.lever_arm_err_a_m());
  e.lever_arm_err_sigma_a_m = vec(m.lever_arm_err_sigma_a_m());
  e.vel_innov_nis = m.vel_innov_nis();
  e.att_innov_nis = m.att_innov_nis();
  e.vel_updates = m.vel_updates();
  e.att_updates = m.att_updates();
  e.vel_rejected = m.vel_rejected();
  e.att_rejected = m.att_rejected();
  e.imu_samples = m.imu_samples();
  e.imu_gaps = m.imu_gaps();
  e.bad_samples = m.bad_samples();
  e.denoise_delay_s = m.denoise_delay_s();
  e.health = m.health();
  return e;
}

}  // namespace tadds::dds
