#include "align_common.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/study/tuning.hpp"

namespace tadds::cli {

pipeline::AlignerConfig aligner_config(const AlignOptions& o, const sim::Scenario& sc, std::size_t station) {
  study::TuningOptions topt;
  topt.flex = o.flex == "rw" ? study::FlexModel::kRandomWalk : study::FlexModel::kGaussMarkov;
  topt.att_update_hz = o.att_rate_hz > 0.0 ? o.att_rate_hz : 20.0;
  const filter::Variant variant = filter::parse_variant(o.variant.c_str());
  pipeline::StateModel model = pipeline::StateModel::kAuto;
  if (o.flex == "gm2" || o.flex == "wing") {
    if (variant != filter::Variant::kVAtt) {
      throw Error("--flex " + o.flex + ": the second-order flexure models are V&ATT models (--variant vatt), not " +
                  o.variant);
    }
    model = o.flex == "gm2" ? pipeline::StateModel::kVAtt24 : pipeline::StateModel::kVAtt30;
  }
  pipeline::AlignerConfig cfg =
      study::aligner_config_for(sc, station, variant, model, pipeline::DenoiseMode::kAuto, topt);
  cfg.output_rate_hz = o.output_rate_hz;
  cfg.vel_update_hz = o.vel_rate_hz;
  cfg.att_update_hz = o.att_rate_hz;
  cfg.propagation_step_s = o.propagation_step_s;
  cfg.mins_wait_s = o.mins_wait_s;
  cfg.validate();
  return cfg;
}

const std::vector<std::string>& state_columns() {
  static const std::vector<std::string> c = {
      "t_s",
      "seq",
      "qw_bn",
      "qx_bn",
      "qy_bn",
      "qz_bn",
      "qw_ab",
      "qx_ab",
      "qy_ab",
      "qz_ab",
      "mount_roll_rad",
      "mount_pitch_rad",
      "mount_yaw_rad",
      "phi_x_rad",
      "phi_y_rad",
      "phi_z_rad",
      "phi_sigma_x_rad",
      "phi_sigma_y_rad",
      "phi_sigma_z_rad",
      "zeta_x_rad",
      "zeta_y_rad",
      "zeta_z_rad",
      "zeta_sigma_x_rad",
      "zeta_sigma_y_rad",
      "zeta_sigma_z_rad",
      "vel_err_n_mps",
      "vel_err_e_mps",
      "vel_err_d_mps",
      "vel_err_sigma_n_mps",
      "vel_err_sigma_e_mps",
      "vel_err_sigma_d_mps",
      "accel_bias_x_mps2",
      "accel_bias_y_mps2",
      "accel_bias_z_mps2",
      "accel_bias_sigma_x_mps2",
      "accel_bias_sigma_y_mps2",
      "accel_bias_sigma_z_mps2",
      "gyro_bias_x_radps",
      "gyro_bias_y_radps",
      "gyro_bias_z_radps",
      "gyro_bias_sigma_x_radps",
      "gyro_bias_sigma_y_radps",
      "gyro_bias_sigma_z_radps",
      "lever_arm_err_x_m",
      "lever_arm_err_y_m",
      "lever_arm_err_z_m",
      "lever_arm_err_sigma_x_m",
      "lever_arm_err_sigma_y_m",
      "lever_arm_err_sigma_z_m",
      "vel_innov_nis",
      "att_innov_nis",
      "vel_updates",
      "att_updates",
      "vel_rejected",
      "att_rejected",
      "imu_samples",
      "imu_gaps",
      "bad_samples",
      "denoise_delay_s",
      "health",
  };
  return c;
}

void write_row(io::CsvWriter& w, const pipeline::AlignmentEstimate& e) {
  std::vector<double> v;
  v.reserve(state_columns().size());
  v.push_back(core::ns_to_s(e.stamp_ns));
  v.push_back(static_cast<double>(e.seq));
  for (const core::Quat& q : {e.q_bn, e.q_ab}) {
    v.insert(v.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  for (const core::Vec3* x :
       {&e.mount_rpy_rad, &e.phi_rad, &e.phi_sigma_rad, &e.zeta_rad, &e.zeta_sigma_rad, &e.vel_err_n_mps,
        &e.vel_err_sigma_n_mps, &e.accel_bias_b_mps2, &e.accel_bias_sigma_b_mps2, &e.gyro_bias_b_radps,
        &e.gyro_bias_sigma_b_radps, &e.lever_arm_err_a_m, &e.lever_arm_err_sigma_a_m}) {
    v.insert(v.end(), {x->x(), x->y(), x->z()});
  }
  v.insert(v.end(),
           {e.vel_innov_nis, e.att_innov_nis, static_cast<double>(e.vel_updates), static_cast<double>(e.att_updates),
            static_cast<double>(e.vel_rejected), static_cast<double>(e.att_rejected),
            static_cast<double>(e.imu_samples), static_cast<double>(e.imu_gaps), static_cast<double>(e.bad_samples),
            e.denoise_delay_s, static_cast<double>(e.health)});
  w.row(v);
}

std::string health_text(std::uint32_t h) {
  static const char* names[] = {"converged", "degraded", "mins_stale",      "imu_gap",
                                "cov_fault", "gated",    "deadline_missed", "bad_input"};
  std::string s;
  for (int i = 0; i < 8; ++i) {
    if (h & (1u << i)) s += (s.empty() ? "" : ",") + std::string(names[i]);
  }
  return s.empty() ? "none" : s;
}

void log_to_spdlog(pipeline::LogLevel level, const std::string& message) {
  if (level == pipeline::LogLevel::kInfo) {
    spdlog::info("{}", message);
  } else if (level == pipeline::LogLevel::kWarn) {
    spdlog::warn("{}", message);
  } else {
    spdlog::error("{}", message);
  }
}

std::string summary_text(const pipeline::AlignmentEstimate& last, const std::string& variant) {
  const auto am = [](double r) { return units::to_arcmin(r); };
  const double dph = units::kDegPerHour_radps, ug = units::kMicroG_mps2;
  std::string s;
  s += fmt::format("  variant {}  t = {:.3f} s  health {}\n", variant, core::ns_to_s(last.stamp_ns),
                   health_text(last.health));
  s += fmt::format("  mounting roll/pitch/yaw [deg]  {:.4f} {:.4f} {:.4f}\n", units::to_deg(last.mount_rpy_rad.x()),
                   units::to_deg(last.mount_rpy_rad.y()), units::to_deg(last.mount_rpy_rad.z()));
  s += fmt::format("  zeta [arcmin]  {:.3f} {:.3f} {:.3f}  (1 sigma {:.3f} {:.3f} {:.3f})\n", am(last.zeta_rad.x()),
                   am(last.zeta_rad.y()), am(last.zeta_rad.z()), am(last.zeta_sigma_rad.x()),
                   am(last.zeta_sigma_rad.y()), am(last.zeta_sigma_rad.z()));
  s += fmt::format("  gyro bias [deg/h]  {:.3f} {:.3f} {:.3f}  (1 sigma {:.3f} {:.3f} {:.3f})\n",
                   last.gyro_bias_b_radps.x() / dph, last.gyro_bias_b_radps.y() / dph, last.gyro_bias_b_radps.z() / dph,
                   last.gyro_bias_sigma_b_radps.x() / dph, last.gyro_bias_sigma_b_radps.y() / dph,
                   last.gyro_bias_sigma_b_radps.z() / dph);
  s += fmt::format("  accel bias [ug]  {:.1f} {:.1f} {:.1f}  (1 sigma {:.1f} {:.1f} {:.1f})\n",
                   last.accel_bias_b_mps2.x() / ug, last.accel_bias_b_mps2.y() / ug, last.accel_bias_b_mps2.z() / ug,
                   last.accel_bias_sigma_b_mps2.x() / ug, last.accel_bias_sigma_b_mps2.y() / ug,
                   last.accel_bias_sigma_b_mps2.z() / ug);
  s += fmt::format("  updates vel {} (rejected {})  att {} (rejected {})  imu gaps {}  bad samples {}\n",
                   last.vel_updates, last.vel_rejected, last.att_updates, last.att_rejected, last.imu_gaps,
                   last.bad_samples);
  return s;
}

}  // namespace tadds::cli
