// `tadds latency` as a user runs it: the tool forks its echo peer and measures each transport
// (UDPv4, SHM, intra-process, data-sharing) and both baselines for a short run; the peer is
// stopped, no process and no shared-memory file is left; a killed peer's files are cleaned.
// No timing assertion: the values must only be sane.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <cstdlib>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dds_test_util.hpp"
#include "tadds/latency/process.hpp"

namespace tadds {
namespace {

namespace fs = std::filesystem;

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

fs::path tmp_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("tadds_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Fast DDS files in /dev/shm that appeared since `before` and that no live process uses.
/// True if a Fast DDS SHM file ("fastrtps_port7411", "sem.fastrtps_port7411_mutex", ...) belongs to
/// this test's domain: SHM ports follow the RTPS port mapping, [7400 + 250 d, 7400 + 250 (d + 1)).
/// Other tests running in parallel (other domains) create and remove their own files meanwhile.
bool in_test_domain(const std::string& file) {
  const auto at = file.find("port");
  if (at == std::string::npos) return true;  // not port-named: count it
  const long port = std::strtol(file.c_str() + at + 4, nullptr, 10);
  const long base = 7400 + 250L * test::test_domain_id();
  return port >= base && port < base + 250;
}

std::set<std::string> leftovers(const std::set<std::string>& before) {
  const auto used = latency::shm_files_in_use();
  std::set<std::string> out;
  for (const auto& f : latency::fastdds_shm_files())
    if (before.count(f) == 0 && used.count(f) == 0 && in_test_domain(f)) out.insert(f);
  return out;
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(LatencyTool, ShortRunOfEveryTransport) {
  const auto dir = tmp_dir("latency_run");
  const auto before = latency::fastdds_shm_files();
  const std::string cmd = fmt::format(
      "'{}' latency run --domain {} --topic-prefix {} --transports udp,shm,intraprocess --types imu,imu_stream,ping:88 "
      "--qos auto,tadds.latency.datasharing --mode fixed --rate-hz 1000 --samples 60 --warmup 10 "
      "--discovery-timeout-ms 15000 --out-dir '{}' --no-plot --quiet > '{}/stdout.txt' 2> '{}/stderr.txt'",
      TADDS_CLI, test::test_domain_id(), test::unique_topic("tadds/latency"), dir.string(), dir.string(), dir.string());
  ASSERT_EQ(run(cmd), 0) << cmd << "\n" << std::ifstream(dir / "stderr.txt").rdbuf();

  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> by;
  for (const auto& c : j["cases"]) by[c["name"]] = c;

  // One case per transport, each measured, and both baselines.
  const std::map<std::string, std::string> expect_transport = {
      {"udp/ImuSample/tadds.imu.low_latency", "UDPv4"},
      {"shm/ImuSample/tadds.imu.low_latency", "SHM"},
      {"intraprocess/ImuSample/tadds.imu.low_latency", "intraprocess"},
      {"shm/ImuStreamSample/tadds.imu.zero_copy", "data-sharing"},
      {"udp/ImuStreamSample/tadds.imu.zero_copy", "data-sharing"},
      {"shm/LatencyPing88/tadds.latency.datasharing", "data-sharing"},
      {"udp/LatencyPing88/tadds.latency.datasharing", "data-sharing"},
      {"shm/LatencyPing88/tadds.latency.best_effort", "SHM"},
      {"shm/LatencyPing88/tadds.latency.reliable", "SHM"},
      {"udp-socket/ipc/88B", "UDP socket (loopback)"},
      {"udp-socket/inproc/88B", "UDP socket (loopback)"}};
  for (const auto& [name, transport] : expect_transport) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(by.count(name)) << "missing case";
    const auto& c = by[name];
    EXPECT_EQ(c["status"], "ok") << c["reason"];
    EXPECT_EQ(c["transport"], transport);
    EXPECT_EQ(c["samples"]["sent"], 60);
    EXPECT_EQ(c["samples"]["warmup_dropped"], 10);
    EXPECT_EQ(c["samples"]["received"].get<int>() + c["samples"]["lost"].get<int>(), 60);
    ASSERT_FALSE(c["latency_ns"].is_null());
    const auto& l = c["latency_ns"];
    EXPECT_GT(l["min"].get<double>(), 0.0);
    EXPECT_LE(l["min"].get<double>(), l["p50"].get<double>());
    EXPECT_LE(l["p50"].get<double>(), l["p99"].get<double>());
    EXPECT_LE(l["p99"].get<double>(), l["p99_9"].get<double>());
    EXPECT_LE(l["p99_9"].get<double>(), l["max"].get<double>());
    EXPECT_EQ(c["samples"]["duplicate_replies"], 0);
  }
  // Reliable cases lose nothing.
  EXPECT_EQ(by["shm/LatencyPing88/tadds.latency.reliable"]["samples"]["lost"], 0);
  EXPECT_EQ(by["shm/LatencyPing88/tadds.latency.datasharing"]["samples"]["lost"], 0);
  // The tadds case is compared with its baselines.
  const auto& imu = by["shm/ImuSample/tadds.imu.low_latency"];
  EXPECT_EQ(imu["role"], "tadds");
  EXPECT_EQ(imu["baseline_dds"], "shm/LatencyPing88/tadds.latency.best_effort");
  EXPECT_TRUE(imu["ratios"]["p50_to_dds"].is_number());
  EXPECT_TRUE(imu["ratios"]["p50_to_udp"].is_number());
  EXPECT_TRUE(imu["within_target"].is_boolean());
  // The zero-copy IMU type is a tadds case too, against the plain type of its size.
  const auto& zc = by["shm/ImuStreamSample/tadds.imu.zero_copy"];
  EXPECT_EQ(zc["role"], "tadds");
  EXPECT_EQ(zc["baseline_dds"], "shm/LatencyPing80/tadds.latency.best_effort");
  EXPECT_EQ(zc["details"]["keyed"], false);
  // Data sharing is measured between processes only.
  EXPECT_EQ(by["intraprocess/ImuStreamSample/tadds.imu.zero_copy"]["status"], "skipped");
  // A keyed type with data-sharing is skipped with the reason, not silently run another way.
  const auto& skipped = by["shm/ImuSample/tadds.latency.datasharing"];
  EXPECT_EQ(skipped["status"], "skipped");
  EXPECT_NE(skipped["reason"].get<std::string>().find("keyed"), std::string::npos);

  // The environment and every QoS value are recorded.
  const auto& env = j["environment"];
  EXPECT_EQ(env["fastdds_version"], "2.9.1");
  EXPECT_EQ(j["settings"]["case_order"], "shuffled anew each round (seed 1)");
  EXPECT_FALSE(env["kernel"].get<std::string>().empty());
  EXPECT_FALSE(env["cpu_model"].get<std::string>().empty());
  EXPECT_EQ(imu["details"]["writer_qos"]["reliability"]["kind"], "BEST_EFFORT");
  EXPECT_EQ(imu["details"]["participant_qos"]["transports"], "SHM");

  // The echo peer was stopped cleanly and is gone; it and this run left nothing in /dev/shm.
  EXPECT_EQ(env["echo_peer"]["ended"], "exited with status 0");
  EXPECT_EQ(env["echo_peer"]["killed"], false);
  EXPECT_FALSE(alive(env["echo_peer"]["pid"].get<pid_t>()));
  EXPECT_TRUE(leftovers(before).empty()) << fmt::format("{}", fmt::join(leftovers(before), " "));

  // Raw data: one row per ping of every case that ran.
  std::ifstream raw(dir / "raw.csv");
  std::string line;
  std::size_t rows = 0, measured = 0;
  std::getline(raw, line);
  while (std::getline(raw, line)) {
    ++rows;
    if (line.find(",measured,") != std::string::npos) ++measured;
  }
  std::size_t ran = 0;
  for (const auto& c : j["cases"]) ran += c["status"] == "ok" ? 1 : 0;
  EXPECT_EQ(measured, 60 * ran);
  EXPECT_GE(rows, 71 * ran);  // + warm-up and at least one handshake each
  EXPECT_TRUE(fs::exists(dir / "histograms.csv"));
  fs::remove_all(dir);
}

TEST(LatencyTool, KilledPeerLeavesNoSharedMemoryBehind) {
  const auto before = latency::fastdds_shm_files();
  latency::ChildProcess peer({TADDS_CLI, "latency", "pong", "--domain", std::to_string(test::test_domain_id()),
                              "--transports", "shm", "--types", "imu", "--baselines", "none", "--topic-prefix",
                              test::unique_topic("tadds/latency"), "--udp-port", "0"},
                             std::chrono::milliseconds(30000));
  std::set<std::string> created;
  for (const auto& f : latency::fastdds_shm_files())
    if (before.count(f) == 0 && in_test_domain(f)) created.insert(f);
  ASSERT_FALSE(created.empty()) << "an SHM participant creates files in /dev/shm";
  const pid_t pid = peer.pid();
  // No grace: SIGKILL right after SIGTERM, before the peer can tear anything down.
  const std::string how = peer.stop(std::chrono::milliseconds(0));
  EXPECT_TRUE(peer.was_killed()) << how;
  EXPECT_FALSE(alive(pid));
  EXPECT_NE(how.find("removed"), std::string::npos) << how;
  const auto used = latency::shm_files_in_use();
  const auto now = latency::fastdds_shm_files();
  for (const auto& f : created) EXPECT_TRUE(now.count(f) == 0 || used.count(f) != 0) << f << " left behind";
}

TEST(LatencyTool, BadOptionsFailWithAClearMessage) {
  const auto dir = tmp_dir("latency_bad");
  const std::string err = (dir / "err.txt").string();
  EXPECT_NE(run(fmt::format("'{}' latency run --types imu,foo --quiet 2> '{}'", TADDS_CLI, err)), 0);
  std::stringstream s1;
  s1 << std::ifstream(err).rdbuf();
  EXPECT_NE(s1.str().find("unknown type 'foo'"), std::string::npos) << s1.str();
  EXPECT_NE(run(fmt::format("'{}' latency run --qos nosuch.set --transports intraprocess --quiet --domain {} 2> '{}'",
                            TADDS_CLI, test::test_domain_id(), err)),
            0);
  std::stringstream s2;
  s2 << std::ifstream(err).rdbuf();
  EXPECT_NE(s2.str().find("nosuch.set.writer"), std::string::npos) << s2.str();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tadds
