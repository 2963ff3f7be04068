// End to end over DDS with every role a process: `tadds run` (align, mins, simu as children of
// it) on loopback, reliable QoS, flat out, against `tadds align --offline` on the same flight
// written by `tadds simulate`; and Ctrl-C stopping every child.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;

namespace {

using tadds::test::Cmd;
using tadds::test::last_row;
using tadds::test::tmp_dir;

Cmd run(const std::string& args) {
  return tadds::test::run_tadds(args);
}

std::string dds_args() {
  const std::string tag = std::to_string(getpid());
  return " --domain " + std::to_string(100 + getpid() % 100) + " --imu-topic e2e/imu_" + tag + " --nav-topic e2e/nav_" +
         tag + " --alignment-topic e2e/alignment_" + tag;
}

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0;
}

}  // namespace

TEST(EndToEnd, RunOverDdsAsProcessesEqualsOfflineTo1e9) {
  const fs::path d = tmp_dir("e2e_run");
  const Cmd sim = run("simulate --seed 5 --out " + (d / "sim").string());
  ASSERT_EQ(sim.rc, 0) << sim.out;
  const Cmd off = run("align --offline --mins-wait 1000000 --mins " + (d / "sim" / "mins_nav.csv").string() +
                      " --simu " + (d / "sim" / "simu_1_imu.csv").string() + " --out " + (d / "offline.csv").string());
  ASSERT_EQ(off.rc, 0) << off.out;
  const Cmd live =
      run("run --reliable --speed max --no-plots --seed 5 --timeout 300 --out " + (d / "run").string() + dds_args());
  ASSERT_EQ(live.rc, 0) << live.out;
  EXPECT_NE(live.out.find("Summary"), std::string::npos) << live.out;
  EXPECT_NE(live.out.find("converged"), std::string::npos) << live.out;

  const auto a = last_row(d / "run" / "align_1.csv");
  const auto b = last_row(d / "offline.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  for (const auto& [col, v] : b) {
    ASSERT_TRUE(a.count(col)) << col;
    EXPECT_NEAR(a.at(col), v, 1e-9) << col;
  }
  EXPECT_GT(a.at("vel_updates"), 90.0);
}

TEST(EndToEnd, RunWithTheDdsDeadlineImuProfiles) {
  // The default IMU link has no QoS deadline (the node keeps it); tadds.imu carries the DDS one.
  const fs::path d = tmp_dir("e2e_dds_deadline");
  const Cmd live =
      run("run --speed 16 --no-plots --seed 5 --timeout 120 --qos-imu-writer tadds.imu.writer "
          "--qos-imu-reader tadds.imu.reader --out " +
          (d / "run").string() + dds_args());
  ASSERT_EQ(live.rc, 0) << live.out;
  EXPECT_NE(live.out.find("converged"), std::string::npos) << live.out;
  EXPECT_GT(last_row(d / "run" / "align_1.csv").at("vel_updates"), 90.0);
  // --reliable picks its own IMU profiles: an explicit one with it is an error, not silently dropped.
  const Cmd both = run("run --reliable --qos-imu-writer tadds.imu.writer --out " + (d / "x").string());
  EXPECT_NE(both.rc, 0);
  EXPECT_NE(both.out.find("--qos-imu-writer"), std::string::npos) << both.out;
  EXPECT_NE(both.out.find("--reliable"), std::string::npos) << both.out;
}

TEST(EndToEnd, CtrlCStopsEveryChild) {
  const fs::path d = tmp_dir("e2e_sigint");
  const fs::path out = d / "stdout.txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string args =
        "run --speed 1 --no-plots --out " + (d / "run").string() + dds_args() + " > " + out.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", ("exec " + std::string(TADDS_CLI) + " " + args).c_str(), nullptr);
    ::_exit(127);
  }
  // Wait for the children to be started (their pids are printed), then Ctrl-C.
  std::vector<pid_t> kids;
  const std::regex re(R"(started align \(pid (\d+)\), mins \(pid (\d+)\), simu \(pid (\d+)\))");
  for (int i = 0; i < 200 && kids.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream f(out);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::smatch m;
    if (std::regex_search(text, m, re)) kids = {std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3])};
  }
  ASSERT_EQ(kids.size(), 3u);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ::kill(pid, SIGINT);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  for (pid_t k : kids) EXPECT_FALSE(alive(k)) << "child " << k << " still running";
}

TEST(EndToEnd, PipelineLatencyShortRunReportsPercentiles) {
  for (const char* placement : {"ipc", "inproc"}) {
    const Cmd c = run(std::string("latency pipeline --duration 5 --warmup 2 --placement ") + placement + dds_args());
    ASSERT_EQ(c.rc, 0) << c.out;
    EXPECT_NE(c.out.find("p50"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("unmatched 0"), std::string::npos) << c.out;
  }
}
