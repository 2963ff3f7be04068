// The three roles on three network-namespace hosts (scripts/lab.sh): in each discovery mode
// (multicast; initial peers and a discovery server with multicast blocked on the bridge), with
// random loss, a partition of the SIMU host and a restarted MINS host. Reliable runs equal the same
// flight aligned offline to 1e-9; lossy ones end converged within 3 sigma. Needs root
// (network namespaces, nftables): skipped, saying why, where they are not available.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "tadds/io/csv.hpp"

namespace fs = std::filesystem;
using tadds::test::Cmd;

namespace {

std::string why_no_lab() {
  if (::geteuid() != 0) return "not root: network namespaces need root";
  if (std::system("command -v nft >/dev/null 2>&1") != 0) return "nft not installed (package nftables)";
  if (std::system("ip netns list >/dev/null 2>&1") != 0) return "ip netns not available";
  return "";
}

/// A lab name of its own per test process and test (namespaces are machine-wide).
std::string lab_name(int k) {
  return "t" + std::to_string(::getpid() % 100000) + std::to_string(k);
}

Cmd lab(const std::string& args) {
  return tadds::test::run_cmd("TADDS=" + std::string(TADDS_CLI) + " CYCLONE_MONITOR=" + TADDS_CYCLONE_MONITOR +
                              " bash " + TADDS_SOURCE_DIR + "/scripts/lab.sh " + args);
}

fs::path offline(const fs::path& d) {
  const Cmd off = tadds::test::run_tadds(
      "align --offline --mins-wait 1000000 --installation " + (d / "sim" / "installation.yaml").string() + " --mins " +
      (d / "sim" / "mins_nav.csv").string() + " --simu " + (d / "sim" / "simu_1_imu.csv").string() + " --out " +
      (d / "offline.csv").string());
  EXPECT_EQ(off.rc, 0) << off.out;
  return d / "offline.csv";
}

void expect_equal_to_offline(const fs::path& d) {
  const auto a = tadds::test::last_row(d / "align" / "align_1.csv");
  const auto b = tadds::test::last_row(offline(d));
  ASSERT_GT(a.size(), 50u);
  for (const auto& [col, v] : b) {
    ASSERT_TRUE(a.count(col)) << col;
    EXPECT_NEAR(a.at(col), v, 1e-9) << col;
  }
}

/// Share of the states after `from_s` whose mounting error is beyond 3 sigma on some axis, and
/// the number of states looked at.
std::pair<double, std::size_t> beyond_3_sigma(const fs::path& d, double from_s) {
  tadds::io::CsvReader truth((d / "sim" / "simu_1_truth.csv").string());
  // What the filter estimates: the static mounting plus the flexure (not the fast vibration).
  std::map<long long, std::array<double, 3>> zeta_true;  // by stamp in ms
  std::array<std::size_t, 3> ts{}, tf{};
  for (int k = 0; k < 3; ++k) {
    const std::string axis(1, "xyz"[k]);
    ts[k] = truth.index("zeta_stat_" + axis + "_rad");
    tf[k] = truth.index("zeta_flex_" + axis + "_rad");
  }
  const std::size_t tt = truth.index("t_s");
  while (truth.next())
    zeta_true[std::llround(truth.get(tt) * 1e3)] = {
        truth.get(ts[0]) + truth.get(tf[0]), truth.get(ts[1]) + truth.get(tf[1]), truth.get(ts[2]) + truth.get(tf[2])};
  tadds::io::CsvReader est((d / "align" / "align_1.csv").string());
  const std::size_t et = est.index("t_s");
  const std::array<std::size_t, 3> ez = {est.index("zeta_x_rad"), est.index("zeta_y_rad"), est.index("zeta_z_rad")};
  const std::array<std::size_t, 3> es = {est.index("zeta_sigma_x_rad"), est.index("zeta_sigma_y_rad"),
                                         est.index("zeta_sigma_z_rad")};
  std::size_t n = 0, out = 0;
  while (est.next()) {
    const double t = est.get(et);
    if (t < from_s) continue;
    const auto it = zeta_true.lower_bound(std::llround(t * 1e3));
    if (it == zeta_true.end()) continue;
    ++n;
    for (int k = 0; k < 3; ++k)
      if (std::abs(est.get(ez[k]) - it->second[k]) > 3.0 * est.get(es[k])) {
        ++out;
        break;
      }
  }
  return {n == 0 ? 1.0 : static_cast<double>(out) / static_cast<double>(n), n};
}

class Lab : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = why_no_lab();
    if (!why.empty()) GTEST_SKIP() << "lab tests skipped: " << why;
  }
  Cmd run(int k, const std::string& opts) {
    dir_ = tadds::test::tmp_dir("lab_" + std::to_string(k));
    return lab("run " + lab_name(k) + " --out " + dir_.string() + " " + opts);
  }
  std::string logs() const {
    std::string s;
    for (const char* f : {"align.log", "mins.log", "simu.log", "monitor.log", "faults.log"})
      if (fs::exists(dir_ / f)) s += std::string("---- ") + f + "\n" + tadds::test::slurp(dir_ / f);
    return s;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(Lab, MulticastReliableEqualsOfflineAndTheCycloneMonitorChecksEveryState) {
  const Cmd r = run(1, "--discovery multicast --reliable --monitor");
  ASSERT_EQ(r.rc, 0) << r.out << logs();
  expect_equal_to_offline(dir_);
  const std::string mon = tadds::test::slurp(dir_ / "monitor.log");
  EXPECT_NE(mon.find("1 sensor(s), 0 failed check(s)"), std::string::npos) << mon;
}

TEST_F(Lab, InitialPeersWithMulticastBlockedEqualsOffline) {
  const Cmd r = run(2, "--discovery peers --reliable");
  ASSERT_EQ(r.rc, 0) << r.out << logs();
  expect_equal_to_offline(dir_);
  EXPECT_NE(tadds::test::slurp(dir_ / "align.log").find("initial peers"), std::string::npos);
}

TEST_F(Lab, DiscoveryServerWithMulticastBlockedEqualsOffline) {
  const Cmd r = run(3, "--discovery server --reliable");
  ASSERT_EQ(r.rc, 0) << r.out << logs();
  expect_equal_to_offline(dir_);
  EXPECT_NE(tadds::test::slurp(dir_ / "align.log").find("discovery-server client"), std::string::npos);
}

TEST_F(Lab, FivePercentLossOnTheAlignerHostEndsWithinThreeSigmaAndCountsTheGaps) {
  // 5 % of the UDP into the aligner host is dropped at random (MINS and SIMU samples alike). One
  // run is one random draw: the share of its states beyond 3 sigma varied from 0 % to 17 % over
  // four runs on a loaded machine (docs/lab.md), so it is recorded, not asserted; what must hold
  // is that the gaps are counted, the filter ends converged and within 3 sigma.
  const Cmd r = run(4, "--loss align:5 --speed 4");
  ASSERT_EQ(r.rc, 0) << r.out << logs();
  const auto [share, n] = beyond_3_sigma(dir_, 30.0);
  EXPECT_GT(n, 500u);
  RecordProperty("share_beyond_3_sigma_after_30s", std::to_string(share));
  const auto last = tadds::test::last_row(dir_ / "align" / "align_1.csv");
  EXPECT_GT(last.at("imu_gaps"), 100.0);
  EXPECT_TRUE(static_cast<int>(last.at("health")) & 1) << "not CONVERGED at the end";
  EXPECT_EQ(beyond_3_sigma(dir_, 95.0).first, 0.0) << "the final states are beyond 3 sigma";
}

TEST_F(Lab, PartitionedSimuHostAndRestartedMinsHostRecover) {
  // At half speed (the flight takes 48 s of wall time after a 4 s lead): the SIMU host is cut off
  // for 5 s at 8 s of the run (SIMU time 8-18 s: a gap the aligner restarts after), the MINS
  // host's process is killed at 22 s and a new one joins the time line 2 s later (MINS missing
  // for SIMU time ~36-40 s: the aligner coasts).
  const Cmd r = run(5, "--speed 2 --partition simu:8:5 --restart mins:22:2");
  ASSERT_EQ(r.rc, 0) << r.out << logs();
  const std::string faults = tadds::test::slurp(dir_ / "faults.log");
  EXPECT_NE(faults.find("partition simu"), std::string::npos) << faults;
  EXPECT_NE(faults.find("killed mins"), std::string::npos) << faults;
  const auto last = tadds::test::last_row(dir_ / "align" / "align_1.csv");
  EXPECT_GT(last.at("t_s"), 90.0);  // followed to the end of the flight
  const auto [share, n] = beyond_3_sigma(dir_, 70.0);
  EXPECT_GT(n, 200u);
  RecordProperty("share_beyond_3_sigma_after_70s", std::to_string(share));
  EXPECT_EQ(beyond_3_sigma(dir_, 95.0).first, 0.0) << "the final states are beyond 3 sigma";
}
