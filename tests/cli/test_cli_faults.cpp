// The file commands under hostile input and faults, run as a user runs them: impossible values,
// bad option values, an output naming an input, read errors, a full disk, a killed writer, a
// scenario too large to simulate. Each gets a clear error and loses nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "cli_test_util.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/sim/simulate.hpp"

using namespace tadds;
namespace fs = std::filesystem;
using test::Cmd;

namespace {

Cmd run(const std::string& args) {
  return test::run_tadds(args);
}

/// The first straight leg of the default scenario, as files.
struct Files {
  fs::path dir, nav, imu, installation;
};

const Files& files() {
  static const Files f = [] {
    Files x;
    sim::Scenario sc = sim::default_scenario();
    sc.flight.segments.resize(1);
    const sim::SimResult r = sim::simulate(sc, 3);
    x.dir = test::tmp_dir("cli_faults");
    x.nav = x.dir / "nav.csv";
    x.imu = x.dir / "imu.csv";
    x.installation = x.dir / "installation.yaml";
    std::ofstream(x.installation) << config::installation_to_yaml(sc.installation);
    io::write_nav_csv(x.nav.string(), r.mins);
    io::write_imu_csv(x.imu.string(), r.simu[0].imu);
    return x;
  }();
  return f;
}

std::string align_args(const fs::path& imu, const fs::path& out) {
  const Files& f = files();
  return "align --offline --mins " + f.nav.string() + " --simu " + imu.string() + " --out " + out.string() +
         " --installation " + f.installation.string();
}

/// Every data row of a CSV file parses and is finite, and its last line is complete.
void expect_clean_csv(const fs::path& p) {
  io::CsvReader r(p.string());
  std::size_t rows = 0;
  while (r.next()) {
    for (std::size_t i = 0; i < r.columns().size(); ++i) ASSERT_TRUE(std::isfinite(r.get(i))) << r.where(i);
    ++rows;
  }
  EXPECT_FALSE(r.torn()) << p;
  EXPECT_GT(rows, 0U) << p;
}

std::size_t temporaries_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

}  // namespace

TEST(CliFaults, NumericOptionsTakeOnlyWhatTheySay) {
  Cmd c = run("montecarlo --runs 0");
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("--runs"), std::string::npos) << c.out;
  c = run("montecarlo --runs -1");  // would wrap to 2^64-1
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("'-1' is not a whole number >= 0"), std::string::npos) << c.out;
  c = run("montecarlo --runs 0x10");  // base 0 would read hex (and 010 as octal)
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("decimal digits only"), std::string::npos) << c.out;
  const fs::path out = test::tmp_dir("cli_faults_opts");
  c = run("simulate --truth-rate-hz nan --out " + out.string());
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("'nan' is not a finite number"), std::string::npos) << c.out;
  c = run("simulate --truth-rate-hz 1e999 --out " + out.string());
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("not a finite number"), std::string::npos) << c.out;
}

TEST(CliFaults, AnImpossibleCellIsSkippedByNameOrStopsTheRunWithStrict) {
  const Files& f = files();
  const fs::path bad = f.dir / "imu_huge.csv";
  {
    std::ifstream in(f.imu);
    std::ofstream out(bad);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 500) {  // dtheta_y_rad of one row: finite, impossible
        std::size_t c = 0;
        for (int k = 0; k < 4; ++k) c = line.find(',', c) + 1;
        line = line.substr(0, c) + "1e308" + line.substr(line.find(',', c));
      }
      out << line << "\n";
    }
  }
  const fs::path state = f.dir / "state_huge.csv";
  Cmd c = run(align_args(bad, state));
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find(bad.string() + ":500: column 'dtheta_y_rad': 1e+308 outside"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("1 rows skipped"), std::string::npos) << c.out;
  expect_clean_csv(state);  // no NaN reached the filter

  c = run(align_args(bad, f.dir / "state_strict.csv") + " --strict");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find(":500: column 'dtheta_y_rad'"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(f.dir / "state_strict.csv"));  // a failed run leaves no output

  c = run("navigate --imu " + bad.string() + " --init-from " + f.nav.string() + " --out " +
          (f.dir / "nav_out.csv").string());
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find(":500: column 'dtheta_y_rad'"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(f.dir / "nav_out.csv"));
}

TEST(CliFaults, AnOutputThatIsAnInputIsRefused) {
  const Files& f = files();
  const std::string before = test::slurp(f.imu);
  Cmd c = run(align_args(f.imu, f.imu));
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("refusing to write"), std::string::npos) << c.out;
  EXPECT_EQ(test::slurp(f.imu), before);
  c = run("navigate --imu " + f.imu.string() + " --init-from " + f.nav.string() + " --out " + f.nav.string());
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("refusing to write"), std::string::npos) << c.out;
  expect_clean_csv(f.nav);
}

TEST(CliFaults, AReadErrorIsFatalWithTheOsErrorNotRetried) {
  const Files& f = files();
  const fs::path out = f.dir / "state_eio.csv";
  const Cmd c = test::run_cmd(std::string("LD_PRELOAD=") + TADDS_FAULT_SHIM + " TADDS_FAULT_EIO_PATH=/imu.csv" +
                              " TADDS_FAULT_EIO_AFTER=40000 timeout 60 " + TADDS_CLI + " " + align_args(f.imu, out));
  EXPECT_EQ(c.rc, 1) << c.out.substr(0, 2000);  // 124 would be the timeout: a loop
  EXPECT_NE(c.out.find(f.imu.string() + ":"), std::string::npos) << c.out.substr(0, 2000);
  EXPECT_NE(c.out.find("read error: Input/output error"), std::string::npos) << c.out.substr(0, 2000);
  EXPECT_LT(c.out.size(), 20000U);  // one message, not a log of retries
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliFaults, AFullDiskLeavesNoPartialFileAndSaysWhy) {
  const fs::path out = test::tmp_dir("cli_faults_full");
  // A file size limit of 256 kB: write(2) fails with EFBIG as it fails with ENOSPC on a full disk.
  const Cmd c = test::run_cmd("bash -c 'ulimit -f 256; trap \"\" XFSZ; exec " + std::string(TADDS_CLI) +
                              " simulate --out " + out.string() + "'");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("cannot write CSV (write): File too large"), std::string::npos) << c.out;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".csv") expect_clean_csv(e.path());  // what is there is complete
  EXPECT_FALSE(fs::exists(out / "simu_1_truth.csv"));
  EXPECT_EQ(temporaries_in(out), 0U);
}

TEST(CliFaults, AKilledWriterLeavesOnlyCompleteFilesUnderTheirNames) {
  const fs::path out = test::tmp_dir("cli_faults_killed");
  const std::string exe = TADDS_CLI;
  for (int delay_ms : {150, 400, 900}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string o = out.string();
      ::execl(exe.c_str(), exe.c_str(), "--log-level", "off", "simulate", "--quiet", "--out", o.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    for (const auto& e : fs::directory_iterator(out))
      if (e.path().extension() == ".csv") expect_clean_csv(e.path());
  }
  // a complete run afterwards takes the killed runs' temporaries away
  const Cmd c = run("simulate --quiet --out " + out.string());
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_EQ(temporaries_in(out), 0U);
  EXPECT_NE(c.out.find("MB of files to write into"), std::string::npos) << c.out;  // the size, said up front
}

TEST(CliFaults, AScenarioTooLargeToSimulateIsRefusedByItsField) {
  const fs::path dir = test::tmp_dir("cli_faults_large");
  std::ofstream(dir / "long.yaml") << "flight:\n  segments:\n    - {type: straight, duration_s: 100000}\n";
  const Cmd c = run("simulate --scenario " + (dir / "long.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("flight.segments[0] (duration_s 100000)"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("kMaxSimulatedSamples"), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("bad_alloc"), std::string::npos) << c.out;
}
