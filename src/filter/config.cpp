#include "tadds/filter/config.hpp"

#include <cmath>
#include <string>

#include "tadds/core/error.hpp"

namespace tadds::filter {

namespace {
void check(const core::Vec3& v, const char* name, bool positive) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v(i)) || v(i) < 0.0 || (positive && v(i) == 0.0)) {
      throw Error(std::string("filter config: ") + name + "[" + std::to_string(i) + "] = " + std::to_string(v(i)) +
                  (positive ? " must be finite and > 0" : " must be finite and >= 0"));
    }
  }
}
void check(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw Error(std::string("filter config: ") + name + " = " + std::to_string(v) + " must be finite and > 0");
  }
}
}  // namespace

void FilterConfig::validate() const {
  check(init_vel_sigma_n_mps, "init_vel_sigma_n_mps", true);
  check(init_att_extra_sigma_n_rad, "init_att_extra_sigma_n_rad", true);
  check(init_accel_bias_sigma_b_mps2, "init_accel_bias_sigma_b_mps2", true);
  check(init_gyro_bias_sigma_b_radps, "init_gyro_bias_sigma_b_radps", true);
  check(init_mount_sigma_b_rad, "init_mount_sigma_b_rad", true);
  check(init_flex_sigma_b_rad, "init_flex_sigma_b_rad", false);
  check(init_att_vib_sigma_b_rad, "init_att_vib_sigma_b_rad", false);
  check(init_flex_rate_sigma_b_radps, "init_flex_rate_sigma_b_radps", false);
  check(init_lever_arm_sigma_a_m, "init_lever_arm_sigma_a_m", true);
  check(init_lever_flex_sigma_a_m, "init_lever_flex_sigma_a_m", false);
  check(init_lever_flex_rate_sigma_a_mps, "init_lever_flex_rate_sigma_a_mps", false);
  check(process.accel_mps2_rthz, "process.accel_mps2_rthz", false);
  check(process.gyro_radps_rthz, "process.gyro_radps_rthz", false);
  check(process.accel_bias_rw_mps2_rts, "process.accel_bias_rw_mps2_rts", false);
  check(process.gyro_bias_rw_radps_rts, "process.gyro_bias_rw_radps_rts", false);
  check(process.flex_rw_rad_rts, "process.flex_rw_rad_rts", false);
  check(process.flex_tau_s, "process.flex_tau_s", false);
  check(process.flex2_beta_per_s, "process.flex2_beta_per_s", false);
  check(process.flex2_noise_radps2_rthz, "process.flex2_noise_radps2_rthz", false);
  check(process.lever_flex_beta_per_s, "process.lever_flex_beta_per_s", false);
  check(process.lever_flex_noise_mps2_rthz, "process.lever_flex_noise_mps2_rthz", false);
  check(vel_meas_sigma_a_mps, "vel_meas_sigma_a_mps", true);
  check(att_meas_sigma_b_rad, "att_meas_sigma_b_rad", true);
  check(vel_gate_nis, "vel_gate_nis");
  check(att_gate_nis, "att_gate_nis");
}

}  // namespace tadds::filter
