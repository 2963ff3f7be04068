// The calibration file: from an estimate, the YAML round trip, the atomic write, the warm start.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tadds/config/calibration.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"

using namespace tadds;
using namespace tadds::config;

namespace {

pipeline::AlignmentEstimate estimate() {
  pipeline::AlignmentEstimate e;
  e.sensor_id = 1;
  e.seq = 1099;
  e.stamp_ns = 110'000'000'000;
  e.zeta_rad = core::Vec3(1e-3, -2e-3, 3e-3);
  e.zeta_stat_rad = core::Vec3(1.1e-3, -1.9e-3, 2.9e-3);
  e.zeta_stat_sigma_rad = core::Vec3(units::arcmin(0.2), units::arcmin(0.3), units::arcmin(0.25));
  e.lever_arm_err_a_m = core::Vec3(0.01, -0.02, 0.005);
  e.lever_arm_err_sigma_a_m = core::Vec3(0.003, 0.004, 0.005);
  e.gyro_bias_b_radps = core::Vec3(0.5, -0.3, 0.1) * units::kDegPerHour_radps;
  e.gyro_bias_sigma_b_radps = core::Vec3::Constant(0.05 * units::kDegPerHour_radps);
  e.accel_bias_b_mps2 = core::Vec3(100, -50, 20) * units::kMicroG_mps2;
  e.accel_bias_sigma_b_mps2 = core::Vec3::Constant(10 * units::kMicroG_mps2);
  e.health = 1;
  return e;
}

std::filesystem::path tmp_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("tadds-calibration-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST(Calibration, StaticMountingAgainstTheNominalOne) {
  StationSpec st = default_station();
  st.mounting_rpy_rad = core::Vec3(units::deg(180), units::deg(2), units::deg(-90));
  const StationCalibration c = calibration_of(estimate(), st, "vatt30", 109.5);
  // the calibrated mounting is exp([ζ_stat×]) C̃_ab, and its ζ against the nominal is ζ_stat
  const core::Mat3 C = core::rotvec_to_dcm(estimate().zeta_stat_rad) * st.c_ab_nominal();
  EXPECT_LT((c.c_ab() - C).norm(), 1e-12);
  EXPECT_EQ(c.zeta_stat_rad, estimate().zeta_stat_rad);
  EXPECT_EQ(c.lever_arm_a_m, st.lever_arm_a_m + estimate().lever_arm_err_a_m);
  EXPECT_EQ(c.t_s, 110.0);
  EXPECT_EQ(c.seq, 1099u);
}

TEST(Calibration, YamlRoundTripAndAtomicWrite) {
  Calibration cal;
  cal.installation = "paper_pylon";
  cal.written_utc = "2026-12-18T00:00:00Z";
  cal.stations.push_back(calibration_of(estimate(), default_station(), "vatt30", 109.5));
  const auto dir = tmp_dir();
  const std::string path = (dir / "calibration.yaml").string();
  write_calibration(path, cal);
  const Calibration back = load_calibration(path);
  EXPECT_EQ(calibration_to_yaml(back), calibration_to_yaml(cal));
  ASSERT_NE(back.find(1), nullptr);
  EXPECT_EQ(back.find(1)->zeta_stat_sigma_rad, cal.stations[0].zeta_stat_sigma_rad);  // 17 digits: exact
  EXPECT_EQ(back.find(2), nullptr);
  // no temporary file is left behind; a write that cannot happen names the file and the OS error
  std::size_t files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) files += f.is_regular_file();
  EXPECT_EQ(files, 1u);
  try {
    write_calibration((dir / "no/such/dir/calibration.yaml").string(), cal);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write calibration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  std::filesystem::remove_all(dir);
}

TEST(Calibration, BadFileNamesLineAndKey) {
  const auto err = [](const std::string& text) {
    try {
      parse_calibration(text, "cal.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(err("stations:\n  - {sensor_id: 1}\n"), "cal.yaml:2:5: stations[0]: missing key 'mounting_rpy_deg'");
  EXPECT_EQ(err("stations: 3\n"), "cal.yaml:1:1: stations: expected a list of calibrated stations");
  EXPECT_NE(err("stationz: []\n").find("unknown key 'stationz'"), std::string::npos);
}

TEST(Calibration, WarmStartInflatesTheSigmaAndKeepsTheMounting) {
  const StationSpec st = default_station();
  const StationCalibration c = calibration_of(estimate(), st, "vatt30", 100);
  const StationPrior p = warm_start_prior(c, st, 2.0);
  EXPECT_LT((p.q_ab.toRotationMatrix() - c.c_ab()).norm(), 1e-12);
  EXPECT_NEAR(p.mount_sigma_b_rad.y(), 2.0 * units::arcmin(0.3), 1e-15);
  EXPECT_EQ(p.lever_arm_a_m, st.lever_arm_a_m + c.lever_arm_err_a_m);
  EXPECT_NEAR(p.lever_arm_sigma_a_m.z(), 0.01, 1e-15);
  EXPECT_FALSE(p.gyro_bias_b_radps);  // turn-on biases are not carried between flights
  // floors: a calibration sigma of 0 still leaves a positive-definite prior
  StationCalibration z = c;
  z.zeta_stat_sigma_rad.setZero();
  z.lever_arm_err_sigma_a_m.setZero();
  const StationPrior pz = warm_start_prior(z, st, 1.0);
  EXPECT_NEAR(pz.mount_sigma_b_rad.x(), units::arcmin(0.1), 1e-15);
  EXPECT_NEAR(pz.lever_arm_sigma_a_m.x(), 0.001, 1e-15);
  EXPECT_THROW(warm_start_prior(c, st, 0.5), Error);
  StationSpec other = st;
  other.sensor_id = 9;
  EXPECT_THROW(warm_start_prior(c, other, 2.0), Error);
}
