#include "tadds/config/calibration.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "yaml_reader.hpp"

namespace tadds::config {

using units::kArcminToRad;
using units::kDegPerHour_radps;
using units::kDegToRad;
using units::kMicroG_mps2;

core::Mat3 StationCalibration::c_ab() const {
  return core::euler_to_dcm(mounting_rpy_rad).transpose();
}

const StationCalibration* Calibration::find(std::uint32_t sensor_id) const {
  for (const StationCalibration& s : stations)
    if (s.sensor_id == sensor_id) return &s;
  return nullptr;
}

StationCalibration calibration_of(const pipeline::AlignmentEstimate& e, const StationSpec& st, const std::string& model,
                                  double aligned_s) {
  StationCalibration c;
  c.sensor_id = e.sensor_id;
  c.name = st.name;
  c.model = model;
  c.t_s = core::ns_to_s(e.stamp_ns);
  c.aligned_s = aligned_s;
  c.seq = e.seq;
  c.health = e.health;
  c.zeta_stat_rad = e.zeta_stat_rad;
  c.zeta_stat_sigma_rad = e.zeta_stat_sigma_rad;
  const core::Mat3 C_ab = core::rotvec_to_dcm(e.zeta_stat_rad) * st.c_ab_nominal();  // C_ab = exp([ζ×]) C̃_ab
  c.mounting_rpy_rad = core::dcm_to_euler(C_ab.transpose());
  c.lever_arm_err_a_m = e.lever_arm_err_a_m;
  c.lever_arm_err_sigma_a_m = e.lever_arm_err_sigma_a_m;
  c.lever_arm_a_m = st.lever_arm_a_m + e.lever_arm_err_a_m;
  c.accel_bias_b_mps2 = e.accel_bias_b_mps2;
  c.accel_bias_sigma_b_mps2 = e.accel_bias_sigma_b_mps2;
  c.gyro_bias_b_radps = e.gyro_bias_b_radps;
  c.gyro_bias_sigma_b_radps = e.gyro_bias_sigma_b_radps;
  return c;
}

namespace {

void emit3(YAML::Emitter& y, const char* key, const core::Vec3& v, double scale) {
  y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() / scale << v.y() / scale
    << v.z() / scale << YAML::EndSeq;
}

}  // namespace

std::string calibration_to_yaml(const Calibration& c) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap;
  y << YAML::Key << "installation" << YAML::Value << c.installation;
  y << YAML::Key << "written_utc" << YAML::Value << c.written_utc;
  y << YAML::Key << "stations" << YAML::Value << YAML::BeginSeq;
  for (const StationCalibration& s : c.stations) {
    y << YAML::BeginMap;
    y << YAML::Key << "sensor_id" << YAML::Value << s.sensor_id;
    y << YAML::Key << "name" << YAML::Value << s.name;
    y << YAML::Key << "model" << YAML::Value << s.model;
    y << YAML::Key << "t_s" << YAML::Value << s.t_s;
    y << YAML::Key << "aligned_s" << YAML::Value << s.aligned_s;
    y << YAML::Key << "seq" << YAML::Value << s.seq;
    y << YAML::Key << "health_bits" << YAML::Value << s.health;
    emit3(y, "mounting_rpy_deg", s.mounting_rpy_rad, kDegToRad);
    emit3(y, "zeta_arcmin", s.zeta_stat_rad, kArcminToRad);
    emit3(y, "zeta_sigma_arcmin", s.zeta_stat_sigma_rad, kArcminToRad);
    emit3(y, "lever_arm_m", s.lever_arm_a_m, 1.0);
    emit3(y, "lever_arm_error_m", s.lever_arm_err_a_m, 1.0);
    emit3(y, "lever_arm_error_sigma_m", s.lever_arm_err_sigma_a_m, 1.0);
    emit3(y, "accel_bias_ug", s.accel_bias_b_mps2, kMicroG_mps2);
    emit3(y, "accel_bias_sigma_ug", s.accel_bias_sigma_b_mps2, kMicroG_mps2);
    emit3(y, "gyro_bias_dph", s.gyro_bias_b_radps, kDegPerHour_radps);
    emit3(y, "gyro_bias_sigma_dph", s.gyro_bias_sigma_b_radps, kDegPerHour_radps);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  return std::string(
             "# tadds calibration: the static mounting (boresight) of each SIMU station, estimated by transfer\n"
             "# alignment, with 1-sigma. mounting_rpy_deg: roll/pitch/yaw of the SIMU axes in the MINS axes (3-2-1);\n"
             "# zeta_arcmin: its correction to the installation's nominal mounting, in the SIMU axes; biases in the\n"
             "# SIMU axes. Give it back to `tadds align --warm-start` (docs/installation.md).\n") +
         y.c_str() + "\n";
}

Calibration parse_calibration(const std::string& text, const std::string& source) {
  using detail::YamlReader;
  const YAML::Node root = YamlReader::load(text, source);
  const YamlReader r(source);
  Calibration c;
  c.source = source;
  if (!root || root.IsNull()) throw Error(source + ": empty calibration file");
  r.check_keys(root, "", {"installation", "written_utc", "stations"});
  c.installation = r.get_string(root, "", "installation", "");
  c.written_utc = r.get_string(root, "", "written_utc", "");
  const YAML::Node sl = root["stations"];
  if (!sl || !sl.IsSequence()) r.fail(root, "stations", "expected a list of calibrated stations");
  for (std::size_t i = 0; i < sl.size(); ++i) {
    const YAML::Node& n = sl[i];
    const std::string p = fmt::format("stations[{}]", i);
    r.check_keys(n, p,
                 {"sensor_id", "name", "model", "t_s", "aligned_s", "seq", "health_bits", "mounting_rpy_deg",
                  "zeta_arcmin", "zeta_sigma_arcmin", "lever_arm_m", "lever_arm_error_m", "lever_arm_error_sigma_m",
                  "accel_bias_ug", "accel_bias_sigma_ug", "gyro_bias_dph", "gyro_bias_sigma_dph"});
    for (const char* k : {"sensor_id", "mounting_rpy_deg", "zeta_arcmin", "zeta_sigma_arcmin", "lever_arm_m",
                          "lever_arm_error_m", "lever_arm_error_sigma_m"})
      if (!n[k]) r.fail(n, p, fmt::format("missing key '{}'", k));
    StationCalibration s;
    s.sensor_id = r.get_uint32(n, p, "sensor_id", 0);
    s.name = r.get_string(n, p, "name", "");
    s.model = r.get_string(n, p, "model", "");
    s.t_s = r.get(n, p, "t_s", 0.0);
    s.aligned_s = r.get(n, p, "aligned_s", 0.0);
    s.seq = r.get_uint(n, p, "seq", 0);
    s.health = r.get_uint32(n, p, "health_bits", 0);
    const core::Vec3 z = core::Vec3::Zero();
    s.mounting_rpy_rad = r.get3(n, p, "mounting_rpy_deg", z) * kDegToRad;
    s.zeta_stat_rad = r.get3(n, p, "zeta_arcmin", z) * kArcminToRad;
    s.zeta_stat_sigma_rad = r.get3(n, p, "zeta_sigma_arcmin", z) * kArcminToRad;
    s.lever_arm_a_m = r.get3(n, p, "lever_arm_m", z);
    s.lever_arm_err_a_m = r.get3(n, p, "lever_arm_error_m", z);
    s.lever_arm_err_sigma_a_m = r.get3(n, p, "lever_arm_error_sigma_m", z);
    s.accel_bias_b_mps2 = r.get3(n, p, "accel_bias_ug", z) * kMicroG_mps2;
    s.accel_bias_sigma_b_mps2 = r.get3(n, p, "accel_bias_sigma_ug", z) * kMicroG_mps2;
    s.gyro_bias_b_radps = r.get3(n, p, "gyro_bias_dph", z) * kDegPerHour_radps;
    s.gyro_bias_sigma_b_radps = r.get3(n, p, "gyro_bias_sigma_dph", z) * kDegPerHour_radps;
    r.range3(n, p, "zeta_sigma_arcmin", s.zeta_stat_sigma_rad / kArcminToRad, 0.0, 600.0);
    r.range3(n, p, "lever_arm_error_sigma_m", s.lever_arm_err_sigma_a_m, 0.0, 10.0);
    r.range3(n, p, "mounting_rpy_deg", s.mounting_rpy_rad / kDegToRad, -360.0, 360.0);
    if (c.find(s.sensor_id)) r.fail(n["sensor_id"], p + ".sensor_id", "a second calibration of the same station");
    c.stations.push_back(s);
  }
  return c;
}

Calibration load_calibration(const std::string& path) {
  return parse_calibration(detail::read_text_file(path, "calibration file"), path);
}

void write_calibration(const std::string& path, const Calibration& c) {
  core::write_file_atomic(path, calibration_to_yaml(c), "calibration", core::ReplaceInput::kAllowed);
}

StationPrior warm_start_prior(const StationCalibration& c, const StationSpec& st, double inflation) {
  if (!(inflation >= 1.0) || !std::isfinite(inflation))
    throw Error(fmt::format("warm start: inflation {} must be >= 1 (the calibration's sigma only grows)", inflation));
  if (c.sensor_id != st.sensor_id)
    throw Error(
        fmt::format("warm start: the calibration of sensor_id {} given to station {}", c.sensor_id, st.sensor_id));
  StationPrior p;
  p.q_ab = core::Quat(c.c_ab()).normalized();
  p.mount_sigma_b_rad = (inflation * c.zeta_stat_sigma_rad).cwiseMax(units::arcmin(0.1));
  // The lever arm against the installation's nominal one: a drawing change since is not carried over.
  p.lever_arm_a_m = st.lever_arm_a_m + c.lever_arm_err_a_m;
  p.lever_arm_sigma_a_m = (inflation * c.lever_arm_err_sigma_a_m).cwiseMax(0.001);
  p.origin =
      fmt::format("calibration {} (t = {:.1f} s, 1-sigma x{:g})", c.name.empty() ? "" : c.name, c.t_s, inflation);
  return p;
}

}  // namespace tadds::config
