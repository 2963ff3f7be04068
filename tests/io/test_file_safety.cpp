// Files in and out of tadds under hostile conditions: values no sensor can produce, torn last
// lines, outputs that would overwrite an input, writers that fail half-way.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/limits.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace tadds;
using tadds::test::error_of;

namespace {

std::string tmp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_test_file_safety_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}
void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kImuHeader = "t_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n";
const std::string kImuRow = "0.005,0.005,1e-5,0,0,0,0,-0.049\n";

std::vector<std::string> g_warnings;
void capture(const std::string& m) {
  g_warnings.push_back(m);
}

struct CaptureWarnings {
  CaptureWarnings() {
    g_warnings.clear();
    set_warning_handler(&capture);
  }
  ~CaptureWarnings() { set_warning_handler(nullptr); }
};

}  // namespace

TEST(Limits, ImpossibleValuesAreNamedWithTheirRange) {
  core::ImuIncrement s;
  s.stamp_ns = 5'000'000;
  s.dt_s = 0.005;
  EXPECT_FALSE(core::limits::check(s));
  s.dtheta_b_rad.y() = 1e308;
  const auto why = core::limits::check(s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("dtheta_y_rad = 1e+308 outside [-0.5, 0.5] rad"), std::string::npos) << *why;
  s.dtheta_b_rad.y() = 0.0;
  s.dv_b_mps.x() = std::nan("");
  ASSERT_TRUE(core::limits::check(s));
  EXPECT_NE(core::limits::check(s)->find("dv_x_mps = nan is not finite"), std::string::npos);
  s.dv_b_mps.x() = 0.0;
  s.dt_s = 5.0;
  ASSERT_TRUE(core::limits::check(s));
  EXPECT_NE(core::limits::check(s)->find("dt_s"), std::string::npos);

  core::NavSample n;
  n.lat_rad = 0.7;
  EXPECT_FALSE(core::limits::check(n));
  n.h_m = 1e7;
  ASSERT_TRUE(core::limits::check(n));
  EXPECT_NE(core::limits::check(n)->find("h_m = 10000000 outside [-2000, 100000] m"), std::string::npos);
  n.h_m = 0.0;
  n.validity = core::kNavValidAll & ~core::kNavValidRate;
  n.omega_ia_a_radps.x() = 1e6;  // not flagged valid: not used, so not checked against the range
  EXPECT_FALSE(core::limits::check(n));
  n.omega_ia_a_radps.x() = std::numeric_limits<double>::infinity();  // but never let through when not finite
  EXPECT_TRUE(core::limits::check(n));
}

TEST(CsvReader, AFiniteButImpossibleCellIsAnErrorNamingTheCellAndTheRange) {
  const auto path = tmp_file("huge.csv");
  write_text(path, kImuHeader + kImuRow + "0.010,0.005,0,1e308,0,0,0,0\n");
  std::string msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(path + ":3: column 'dtheta_y_rad': 1e+308 outside [-0.5, 0.5] rad"), std::string::npos) << msg;

  write_text(path, kImuHeader + "1e300,0.005,0,0,0,0,0,0\n");  // would overflow the ns time stamp
  msg = error_of([&] { io::read_imu_csv(path); });
  EXPECT_NE(msg.find(":2: column 't_s'"), std::string::npos) << msg;

  const std::string nav_header = "t_s,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,roll_rad,pitch_rad,yaw_rad\n";
  write_text(path, nav_header + "0,0.7,0.1,1000,200,0,0,0,0,0\n0.01,0.7,0.1,1000,2e5,0,0,0,0,0\n");
  msg = error_of([&] { io::read_nav_csv(path); });
  EXPECT_NE(msg.find(":3: column 'vn_mps': 200000 outside [-3000, 3000] m/s"), std::string::npos) << msg;
  write_text(path, nav_header + "0,0.7,0.1,1000,200,0,0,0,45,0\n");  // degrees for radians
  msg = error_of([&] { io::read_nav_csv(path); });
  EXPECT_NE(msg.find(":2: column 'pitch_rad'"), std::string::npos) << msg;
}

TEST(CsvReader, ATornLastLineEndsTheDataWithAWarning) {
  const CaptureWarnings w;
  const auto path = tmp_file("torn.csv");
  write_text(path, kImuHeader + kImuRow + "0.010,0.005,1e-5,0,0,0,0,-0.0");  // cut in the last number
  const auto rows = io::read_imu_csv(path);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].stamp_ns, 5'000'000);
  ASSERT_EQ(g_warnings.size(), 1U);
  EXPECT_NE(g_warnings[0].find(path + ":3: the last line has no line end"), std::string::npos) << g_warnings[0];
}

TEST(CsvAppender, CutsATornLastRowBeforeAppending) {
  const CaptureWarnings w;
  const auto path = tmp_file("appended.csv");
  fs::remove(path);
  {
    io::CsvAppender a(path, {"t_s", "x"});
    a.row({1.0, 2.0});
    a.close();
  }
  {
    std::ofstream(path, std::ios::app) << "2,3.1";  // a writer killed in the middle of its row
  }
  {
    io::CsvAppender a(path, {"t_s", "x"});
    EXPECT_TRUE(a.appended());
    a.row({3.0, 4.0});
    a.close();
  }
  EXPECT_EQ(read_text(path), "t_s,x\n1,2\n3,4\n");
  ASSERT_EQ(g_warnings.size(), 1U);
  EXPECT_NE(g_warnings[0].find("removed the torn last line (5 bytes"), std::string::npos) << g_warnings[0];
}

TEST(CsvWriter, AFileAppearsOnlyWhenComplete) {
  const auto path = tmp_file("atomic.csv");
  write_text(path, "t_s,x\n0,1\n");  // an older complete output
  {
    io::CsvWriter w(path, {"t_s", "x"});
    w.row({1.0, 2.0});
    EXPECT_EQ(read_text(path), "t_s,x\n0,1\n");  // not yet replaced
    // destroyed without close(): the run failed
  }
  EXPECT_EQ(read_text(path), "t_s,x\n0,1\n");
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find("atomic.csv.tmp"), std::string::npos) << e.path();
  {
    io::CsvWriter w(path, {"t_s", "x"});
    w.row({1.0, 2.0});
    w.close();
  }
  EXPECT_EQ(read_text(path), "t_s,x\n1,2\n");
}

TEST(CsvWriter, RefusesToOverwriteAnInputOfThisProcess) {
  const auto in = tmp_file("input_imu.csv");
  write_text(in, kImuHeader + kImuRow);
  const auto rows = io::read_imu_csv(in);
  const std::string msg = error_of([&] { io::write_imu_csv(in, rows); });
  EXPECT_NE(msg.find("refusing to write CSV over an input of this run"), std::string::npos) << msg;
  EXPECT_EQ(read_text(in), kImuHeader + kImuRow);
  // by another name for the same file too
  const auto link = tmp_file("input_link.csv");
  fs::remove(link);
  fs::create_hard_link(in, link);
  EXPECT_NE(error_of([&] { io::write_imu_csv(link, rows); }).find("same file"), std::string::npos);
  EXPECT_EQ(read_text(in), kImuHeader + kImuRow);
}

TEST(CsvWriter, AWriteErrorNamesTheFileAndTheOsErrorAndLeavesNothing) {
  // /proc/self is not writable: creating the temporary fails with the OS's words
  std::string msg = error_of([&] { io::CsvWriter w("/proc/self/tadds_out.csv", {"t_s"}); });
  EXPECT_NE(msg.find("/proc/self/tadds_out.csv: cannot write CSV"), std::string::npos) << msg;
  EXPECT_TRUE(msg.find("No such file") != std::string::npos || msg.find("denied") != std::string::npos ||
              msg.find("not permitted") != std::string::npos)
      << msg;
}

TEST(CsvReader, AReadErrorIsFatalAndNamesTheOsError) {
  const auto dir = tmp_file("a_directory");
  fs::create_directories(dir);
  const std::string msg = error_of([&] { io::CsvReader r(dir); });
  EXPECT_NE(msg.find(dir + ":1: read error: Is a directory"), std::string::npos) << msg;
  bool is_read_error = false;
  try {
    io::CsvReader r(dir);
  } catch (const ReadError&) {
    is_read_error = true;
  } catch (const Error&) {
  }
  EXPECT_TRUE(is_read_error);
}
