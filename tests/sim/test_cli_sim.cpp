// tadds simulate and tadds navigate end to end: files written, read back bit-exact, navigation of
// the written increments reproduces the written truth, and bad input fails with file and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tadds/core/earth.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/sim_csv.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

namespace fs = std::filesystem;
using namespace tadds;

namespace {

const std::string kExamples = std::string(TADDS_SOURCE_DIR) + "/examples/scenarios/";

fs::path tmp_dir() {
  const fs::path d = fs::temp_directory_path() / ("tadds_test_cli_sim_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Removes the test's files (tens of MB) when the test ends.
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(tmp_dir(), ec);
  }
};

struct CliRun {
  int code;
  std::string err;
};

CliRun run_cli(const std::string& args) {
  const fs::path err = tmp_dir() / "stderr.txt";
  const std::string cmd = std::string(TADDS_CLI) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

}  // namespace

TEST(CliSimulate, WritesFilesThatReadBackExactly) {
  const Cleanup cleanup;
  const fs::path out = tmp_dir() / "sim";
  const CliRun r = run_cli("simulate --scenario " + kExamples + "c_manoeuvre_rigid.yaml --out " + out.string() +
                           " --seed 3 --ideal --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"scenario.yaml", "truth.csv", "mins_nav.csv", "simu_1_imu.csv", "simu_1_imu_ideal.csv", "simu_1_truth.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const sim::SimResult ref = sim::simulate(sim::load_scenario(kExamples + "c_manoeuvre_rigid.yaml"), 3);
  const auto imu = io::read_imu_csv((out / "simu_1_imu.csv").string());
  ASSERT_EQ(imu.size(), ref.simu[0].imu.size());
  for (std::size_t k = 0; k < imu.size(); ++k) {
    ASSERT_EQ(imu[k].stamp_ns, ref.simu[0].imu[k].stamp_ns);
    ASSERT_EQ(imu[k].dtheta_b_rad, ref.simu[0].imu[k].dtheta_b_rad);
    ASSERT_EQ(imu[k].dv_b_mps, ref.simu[0].imu[k].dv_b_mps);
  }
  const auto nav = io::read_nav_csv((out / "mins_nav.csv").string());
  ASSERT_EQ(nav.size(), ref.mins.size());
  EXPECT_EQ(nav[500].q_an.coeffs(), ref.mins[500].q_an.coeffs());
  EXPECT_EQ(nav[500].omega_ia_a_radps, ref.mins[500].omega_ia_a_radps);
  const auto truth = io::read_simu_truth_csv((out / "simu_1_truth.csv").string());
  ASSERT_EQ(truth.size(), ref.simu[0].truth.size() + 1);
  EXPECT_EQ(truth[0].stamp_ns, ref.simu[0].initial.stamp_ns);
  EXPECT_EQ(truth[1000].zeta_rad, ref.simu[0].truth[999].zeta_rad);
  EXPECT_EQ(truth[1000].gyro_bias_radps, ref.simu[0].gyro_bias_radps);
  // The scenario written is the scenario run.
  const sim::Scenario again = sim::load_scenario((out / "scenario.yaml").string());
  EXPECT_EQ(again.simu[0].flexure.angular_sigma_rad.norm(), 0.0);
  EXPECT_EQ(again.name, "c_manoeuvre_rigid");
}

TEST(CliNavigate, ReproducesTheSimulatedTruth) {
  const Cleanup cleanup;
  const fs::path out = tmp_dir() / "nav";
  ASSERT_EQ(run_cli("simulate --out " + out.string() + " --ideal --quiet --simu-truth-rate-hz 200").code, 0);
  const fs::path nav = out / "nav.csv";
  const CliRun r = run_cli("navigate --imu " + (out / "simu_1_imu_ideal.csv").string() + " --init-from " +
                           (out / "simu_1_truth.csv").string() + " --out " + nav.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto est = io::read_nav_csv(nav.string());
  const auto truth = io::read_simu_truth_csv((out / "simu_1_truth.csv").string());
  ASSERT_EQ(est.size(), truth.size());
  double att = 0, vel = 0, pos = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    ASSERT_EQ(est[k].stamp_ns, truth[k].stamp_ns);
    att = std::max(att, core::quat_to_rotvec(est[k].q_an * truth[k].q_bn.conjugate()).norm());
    vel = std::max(vel, (est[k].vel_n_mps - truth[k].vel_n_mps).norm());
    const core::EarthRadii er = core::earth_radii(truth[k].lat_rad);
    pos = std::max(pos, core::Vec3((est[k].lat_rad - truth[k].lat_rad) * er.rm_m,
                                   (est[k].lon_rad - truth[k].lon_rad) * er.rn_m * std::cos(truth[k].lat_rad),
                                   est[k].h_m - truth[k].h_m)
                            .norm());
  }
  EXPECT_LT(att, 1e-6);
  EXPECT_LT(vel, 1e-3);
  EXPECT_LT(pos, 0.1);
  // Rows after the first carry the mean rate and specific force of the sample interval.
  EXPECT_EQ(est[0].validity & core::kNavValidRate, 0u);
  EXPECT_EQ(est[1].validity, static_cast<std::uint32_t>(core::kNavValidAll));

  // --init with the same start state in degrees: the same solution to rounding.
  const core::Vec3 rpy = core::quat_to_euler(truth[0].q_bn) * units::kRadToDeg;
  char init[512];
  std::snprintf(init, sizeof init,
                "lat_deg=%.17g,lon_deg=%.17g,h_m=%.17g,vn_mps=%.17g,ve_mps=%.17g,vd_mps=%.17g,roll_deg=%.17g,"
                "pitch_deg=%.17g,yaw_deg=%.17g",
                truth[0].lat_rad * units::kRadToDeg, truth[0].lon_rad * units::kRadToDeg, truth[0].h_m,
                truth[0].vel_n_mps.x(), truth[0].vel_n_mps.y(), truth[0].vel_n_mps.z(), rpy.x(), rpy.y(), rpy.z());
  const fs::path nav2 = out / "nav2.csv";
  ASSERT_EQ(run_cli("navigate --imu " + (out / "simu_1_imu_ideal.csv").string() + " --init \"" + init + "\" --out " +
                    nav2.string() + " --every 100 --quiet")
                .code,
            0);
  const auto est2 = io::read_nav_csv(nav2.string());
  ASSERT_EQ(est2.size(), 1 + est.size() / 100);
  EXPECT_LT(core::quat_to_rotvec(est2.back().q_an * est.back().q_an.conjugate()).norm(), 1e-9);
  EXPECT_NEAR(est2.back().h_m, est.back().h_m, 1e-6);
}

TEST(CliSimNav, BadInputFailsWithFileAndLine) {
  const Cleanup cleanup;
  const fs::path d = tmp_dir();
  { std::ofstream(d / "bad.yaml") << "name: x\ntruth:\n  - sensor_id: 1\n    gyro_bias_dph: 1\n"; }
  CliRun r = run_cli("simulate --scenario " + (d / "bad.yaml").string() + " --out " + (d / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.yaml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truth[0].gyro_bias_dph"), std::string::npos) << r.err;
  {
    std::ofstream(d / "bad_imu.csv") << "t_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n"
                                     << "0.01,0.01,0,0,0,0,0,-0.098\n0.02,0.01,0,abc,0,0,0,-0.098\n";
  }
  r = run_cli("navigate --imu " + (d / "bad_imu.csv").string() + " --init lat_deg=45,lon_deg=10,h_m=0 --out " +
              (d / "n.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad_imu.csv:3"), std::string::npos) << r.err;
  r = run_cli("navigate --imu " + (d / "bad_imu.csv").string() + " --init lat_deg=45,lon=10,h_m=0 --out " +
              (d / "n.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("'lon=10'"), std::string::npos) << r.err;
  r = run_cli("navigate --imu " + (d / "bad_imu.csv").string() + " --out " + (d / "n.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("exactly one of --init and --init-from"), std::string::npos) << r.err;
}
