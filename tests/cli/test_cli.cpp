// The tadds command line as a user meets it: help lists every subcommand, bad arguments get a
// clear error, and (with DDS) the MINS role's samples reach `tadds echo`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.hpp"

namespace {

struct Result {
  int status;
  std::string out;
};

Result run(const std::string& args) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = ::popen((std::string(TADDS_CLI) + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return {-1, ""};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

[[maybe_unused]] std::string tmp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tadds_test_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST(Cli, HelpListsEverySubcommand) {
  const auto r = run("--help");
  EXPECT_EQ(r.status, 0) << r.out;
  for (const char* cmd : {"simulate", "navigate", "denoise", "mins", "simu", "align", "run", "montecarlo", "evaluate",
                          "latency", "echo", "selftest"})
    EXPECT_NE(r.out.find(std::string("  ") + cmd + " "), std::string::npos) << cmd << "\n" << r.out;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* cmd : {"simulate", "navigate", "denoise", "mins", "simu", "align", "run", "montecarlo", "latency",
                          "echo", "selftest"}) {
    const auto r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << cmd << "\n" << r.out;
  }
}

TEST(Cli, UnknownSubcommandAndBadOptionFail) {
  auto r = run("frobnicate");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
  r = run("--log-level loud selftest");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("loud"), std::string::npos) << r.out;
}

#ifdef TADDS_TEST_WITH_DDS
TEST(Cli, MinsReplayReachesEcho) {
  const std::string nav = tmp_path("nav.csv");
  {
    std::ofstream f(nav);
    f << "t_s,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,roll_rad,pitch_rad,yaw_rad\n";
    for (int i = 0; i < 20; ++i) f << i * 0.01 << ",0.7,0.1,1000,200,0,0,0,0," << 0.01 * i << "\n";
  }
  const std::string domain = std::to_string(tadds::test::test_domain_id());
  const std::string topic = "tadds/nav/cli_test_" + std::to_string(::getpid());
  const std::string echo_out = tmp_path("echo.txt");
  // echo in the background, the MINS role waits for it, then publishes all 20 (lossless profiles).
  const std::string cmd =
      std::string(TADDS_CLI) + " echo " + topic + " --type nav --format json --count 20 --timeout 20" +
      " --qos-reader tadds.nav.lossless.reader --domain " + domain + " > " + echo_out + " 2>/dev/null & " + TADDS_CLI +
      " mins --replay " + nav + " --speed max --wait-readers 1 --nav-topic " + topic +
      " --qos-nav-writer tadds.nav.lossless.writer --domain " + domain + " && wait $!";
  const int st = std::system(("bash -c '" + cmd + "'").c_str());
  ASSERT_EQ(WEXITSTATUS(st), 0);
  std::ifstream in(echo_out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    EXPECT_NE(line.find("\"type\":\"NavSolution\""), std::string::npos) << line;
    EXPECT_NE(line.find("\"seq\":" + std::to_string(n)), std::string::npos) << line;
    ++n;
  }
  EXPECT_EQ(n, 20);
}

TEST(Cli, BadReplayFileIsNamedWithLine) {
  const std::string nav = tmp_path("bad_nav.csv");
  std::ofstream(nav) << "t_s,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,roll_rad,pitch_rad,yaw_rad\n"
                     << "0,0.7,0.1,1000,200,0,0,0,0,0\n0.01,0.7,0.1,1000,x,0,0,0,0,0\n";
  const auto r = run("mins --replay " + nav + " --speed max --domain " + std::to_string(tadds::test::test_domain_id()));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find(nav + ":3: column 'vn_mps'"), std::string::npos) << r.out;
}
#endif
