#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/state_csv.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace tadds;

namespace {
std::string tmp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_test_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}
void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

using tadds::test::error_of;

}  // namespace

TEST(ImuCsv, RoundTripIsExact) {
  std::vector<core::ImuIncrement> in;
  for (int i = 0; i < 500; ++i) {
    core::ImuIncrement s;
    s.stamp_ns = 1'000'000'000LL + 5'000'000LL * i + 3;  // odd ns survive the t_s column
    s.dt_s = 0.005;
    s.dtheta_b_rad = core::Vec3(1e-5 * i, -std::sqrt(2.0) * 1e-7, 1.0 / 3.0);
    s.dv_b_mps = core::Vec3(1e-3 * i, 9.80665 * 0.005, -1e-300);  // up to 100 m/s² over 5 ms
    s.seq = static_cast<std::uint64_t>(i);
    s.status = i % 3 == 0 ? 256U : 0U;
    in.push_back(s);
  }
  const auto path = tmp_file("imu.csv");
  io::write_imu_csv(path, in, {"test data"});
  const auto out = io::read_imu_csv(path);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].stamp_ns, in[i].stamp_ns);
    EXPECT_EQ(out[i].dt_s, in[i].dt_s);
    EXPECT_EQ(out[i].dtheta_b_rad, in[i].dtheta_b_rad);
    EXPECT_EQ(out[i].dv_b_mps, in[i].dv_b_mps);
    EXPECT_EQ(out[i].seq, in[i].seq);
    EXPECT_EQ(out[i].status, in[i].status);
  }
}

TEST(NavCsv, RoundTripIsExact) {
  std::vector<core::NavSample> in;
  for (int i = 0; i < 100; ++i) {
    core::NavSample s;
    s.stamp_ns = 10'000'000LL * i;
    s.lat_rad = 0.6 + 1e-7 * i;
    s.lon_rad = -2.1;
    s.h_m = 5000.25;
    s.vel_n_mps = core::Vec3(200.0, 0.1 * i, -0.5);
    s.q_an = core::euler_to_quat(core::Vec3(0.1, 0.02 * i, -3.0));
    s.omega_ia_a_radps = core::Vec3(1e-3, 2e-3, 3e-3);
    s.f_a_mps2 = core::Vec3(0.1, 0.2, -9.8);
    s.seq = static_cast<std::uint64_t>(i);
    in.push_back(s);
  }
  const auto path = tmp_file("nav.csv");
  io::write_nav_csv(path, in);
  const auto out = io::read_nav_csv(path);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].stamp_ns, in[i].stamp_ns);
    EXPECT_EQ(out[i].lat_rad, in[i].lat_rad);
    EXPECT_EQ(out[i].vel_n_mps, in[i].vel_n_mps);
    EXPECT_LT(out[i].q_an.angularDistance(in[i].q_an), 1e-15);
    EXPECT_EQ(out[i].f_a_mps2, in[i].f_a_mps2);
    EXPECT_EQ(out[i].validity, in[i].validity);
  }
}

TEST(NavCsv, EulerOnlyFileIsAccepted) {
  const auto path = tmp_file("nav_euler.csv");
  write_text(path,
             "t_s,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,roll_rad,pitch_rad,yaw_rad\n"
             "0.0,0.7,0.1,100,1,2,3,0.1,0.2,0.3\n");
  const auto out = io::read_nav_csv(path);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_LT((core::quat_to_euler(out[0].q_an) - core::Vec3(0.1, 0.2, 0.3)).norm(), 1e-14);
  EXPECT_EQ(out[0].validity & core::kNavValidRate, 0U);  // no rate columns: flagged invalid
}

TEST(ImuCsv, BadInputNamesFileLineAndColumn) {
  const std::string header = "t_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n";
  const auto path = tmp_file("bad.csv");

  write_text(path, header + "0.005,0.005,0,0,0,0,0,0\n0.010,0.005,0,abc,0,0,0,0\n");
  std::string msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(path + ":3: column 'dtheta_y_rad'"), std::string::npos) << msg;

  write_text(path, header + "0.005,0.005,0,0,nan,0,0,0\n");
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(":2: column 'dtheta_z_rad'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;

  write_text(path, header + "0.010,0.005,0,0,0,0,0,0\n0.010,0.005,0,0,0,0,0,0\n");
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(":3: column 't_s'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not increase"), std::string::npos) << msg;

  write_text(path, header + "0.005,0,0,0,0,0,0,0\n");
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(":2: column 'dt_s'"), std::string::npos) << msg;

  write_text(path, header + "0.005,0.005,0,0,0,0,0\n");
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(":2: 7 fields, the header has 8"), std::string::npos) << msg;

  write_text(path, "t_s,dt_s\n0,1\n");
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find("missing column 'dtheta_x_rad'"), std::string::npos) << msg;

  msg = error_of([&] { io::read_imu_csv(tmp_file("does_not_exist.csv")); });
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(ImuCsv, CommentsAndBlankLinesAreSkipped) {
  const auto path = tmp_file("comments.csv");
  write_text(path,
             "# produced by hand\n\nt_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\r\n"
             "# a comment\n0.005, 0.005, 1e-6, 0, 0, 0, 0, -0.049\r\n\n");
  const auto out = io::read_imu_csv(path);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].stamp_ns, 5'000'000);
  EXPECT_EQ(out[0].dtheta_b_rad.x(), 1e-6);
  EXPECT_EQ(out[0].dv_b_mps.z(), -0.049);
  EXPECT_EQ(out[0].seq, 0U);
}

// The state file carries ζ, ζ_stat and ζ_flex with their σ exactly; a file written before ζ_flex
// had columns reads with ζ_flex = ζ − ζ_stat and its σ 0.
TEST(StateCsv, FlexurePartRoundTripsAndOlderFilesWithoutItRead) {
  pipeline::AlignmentEstimate e;
  e.sensor_id = 3;
  e.seq = 7;
  e.stamp_ns = 30'000'000'000;
  e.zeta_rad = core::Vec3(1e-3, -2e-3, 3e-3);
  e.zeta_stat_rad = core::Vec3(0.9e-3, -2.2e-3, 2.5e-3);
  e.zeta_flex_rad = e.zeta_rad - e.zeta_stat_rad;
  e.zeta_flex_sigma_rad = core::Vec3(1e-5, 2e-5, 3e-5);
  const std::string path = tmp_file("state_flex.csv");
  {
    io::StateCsvWriter w(path, {});
    w.write(e);
    w.close();  // committed under its name only when closed
  }
  const auto back = io::read_state_csv(path, 3);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].zeta_flex_rad, e.zeta_flex_rad);
  EXPECT_EQ(back[0].zeta_flex_sigma_rad, e.zeta_flex_sigma_rad);
  EXPECT_EQ(back[0].zeta_stat_rad, e.zeta_stat_rad);

  // The same file without the six zeta_flex columns, as tadds wrote it before.
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  in.close();
  std::vector<std::size_t> drop;
  std::string old;
  for (const std::string& l : lines) {
    if (l.empty() || l[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (drop.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i].rfind("zeta_flex", 0) == 0) drop.push_back(i);
      ASSERT_EQ(drop.size(), 6u);
    }
    std::string row;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::find(drop.begin(), drop.end(), i) != drop.end()) continue;
      row += (row.empty() ? "" : ",") + f[i];
    }
    old += row + "\n";
  }
  const std::string old_path = tmp_file("state_before_flex.csv");
  write_text(old_path, old);
  const auto o = io::read_state_csv(old_path, 3);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].zeta_rad, e.zeta_rad);
  EXPECT_EQ(o[0].zeta_flex_rad, core::Vec3(e.zeta_rad - e.zeta_stat_rad));
  EXPECT_EQ(o[0].zeta_flex_sigma_rad, core::Vec3::Zero());
  EXPECT_EQ(o[0].seq, 7u);
}
