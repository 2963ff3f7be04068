// Chaos soak: the three roles as processes on the default (best-effort) profiles at 2x real time,
// with kill -9 and restart of the SIMU publisher, of the MINS publisher and of the aligner at
// random instants (seed TADDS_SOAK_SEED, else time; recorded). Checks that no process hangs,
// every output file parses, the states resume within a stated time after each fault, the health
// or the log reports each fault, and the final mounting estimate is within 3 sigma of the truth.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/sim_csv.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

constexpr double kSpeed = 2.0;     // flight seconds per wall second
constexpr double kRecoverS = 8.0;  // wall seconds from a restart to the next state (discovery ~1.5-3 s)

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

pid_t spawn(const std::string& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string line = "exec " + std::string(TADDS_CLI) + " " + args + " >> " + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Waits for `pid` at most `timeout`; kills it and returns -1 if it hangs, else its exit status.
int wait_bounded(pid_t pid, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (::waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(50ms);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &st, 0);
  return -1;
}

void kill9(pid_t pid) {
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
}

struct Fault {
  std::string role;
  double killed_wall_s = 0, restarted_wall_s = 0;
};

}  // namespace

TEST(Soak, RandomKillsOfEveryRoleRecoverAndEndWithin3Sigma) {
  const char* env = std::getenv("TADDS_SOAK_SEED");
  const unsigned seed =
      env ? static_cast<unsigned>(std::strtoul(env, nullptr, 10)) : static_cast<unsigned>(::time(nullptr));
  RecordProperty("seed", std::to_string(seed));
  std::printf("soak seed %u (rerun: TADDS_SOAK_SEED=%u)\n", seed, seed);
  std::mt19937 rng(seed);
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };

  const fs::path d = tadds::test::tmp_dir("soak");
  ASSERT_EQ(tadds::test::run_tadds("simulate --seed 3 --out " + (d / "sim").string()).rc, 0);
  const std::string tag = std::to_string(::getpid());
  const std::string dds = " --domain " + std::to_string(tadds::test::test_domain_id()) + " --imu-topic soak/imu_" +
                          tag + " --nav-topic soak/nav_" + tag + " --alignment-topic soak/alignment_" + tag;
  const std::string align = "align --installation " + (d / "sim" / "installation.yaml").string() +
                            " --exit-when-done --out-dir " + (d / "states").string() + dds;
  const double start_at = now_s() + 3.0;
  const std::string pace = " --speed 2 --seed 3 --skip-past --start-at " + std::to_string(start_at) + dds;
  pid_t aligner = spawn(align, d / "align.log");
  pid_t mins = spawn("mins" + pace, d / "mins.log");
  pid_t simu = spawn("simu" + pace, d / "simu.log");

  // One fault per role, in random order, each at a random instant of the flight's middle part
  // (96 s of flight = 48 s of wall time), down for 1-3 s.
  std::vector<std::string> order = {"simu", "mins", "align"};
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Fault> faults;
  double t = start_at + uniform(8.0, 11.0);
  for (const std::string& role : order) {
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, t - now_s())));
    Fault f{role, now_s(), 0};
    pid_t& p = role == "simu" ? simu : role == "mins" ? mins : aligner;
    kill9(p);
    std::this_thread::sleep_for(std::chrono::duration<double>(uniform(1.0, 3.0)));
    p = spawn(role == "align" ? align : role + pace, d / (role + ".log"));
    f.restarted_wall_s = now_s();
    faults.push_back(f);
    t = f.restarted_wall_s + uniform(6.0, 9.0);
  }
  for (pid_t p : {mins, simu}) EXPECT_EQ(wait_bounded(p, 90s), 0) << tadds::test::slurp(d / "simu.log");
  EXPECT_EQ(wait_bounded(aligner, 60s), 0) << tadds::test::slurp(d / "align.log");

  // Every output parses to its end.
  const fs::path states = d / "states" / "align_1.csv";
  ASSERT_TRUE(fs::exists(states));
  tadds::io::CsvReader r(states.string());
  const std::size_t c_t = r.index("t_s"), c_h = r.index("health");
  std::vector<double> ts;
  std::vector<std::uint32_t> health;
  while (r.next()) {
    for (std::size_t i = 0; i < r.columns().size(); ++i) ASSERT_TRUE(std::isfinite(r.get(i))) << r.where(i);
    ts.push_back(r.get(c_t));
    health.push_back(static_cast<std::uint32_t>(r.get(c_h)));
  }
  EXPECT_FALSE(r.torn());
  ASSERT_GT(ts.size(), 200u);
  const std::string align_log = tadds::test::slurp(d / "align.log");
  const auto flight_s = [&](double wall_s) { return (wall_s - start_at) * kSpeed; };
  const auto any_state = [&](double from_s, double to_s, std::uint32_t bits) {
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (ts[i] >= from_s && ts[i] <= to_s && (bits == 0 || (health[i] & bits))) return true;
    return false;
  };
  for (const Fault& f : faults) {
    const double back = flight_s(f.restarted_wall_s);
    SCOPED_TRACE(f.role + " killed at flight " + std::to_string(flight_s(f.killed_wall_s)) + " s, restarted at " +
                 std::to_string(back) + " s");
    // states come again within kRecoverS of wall time after the restart
    EXPECT_TRUE(any_state(back, back + kRecoverS * kSpeed, 0));
    if (f.role == "mins") {  // the SIMU went on without MINS data: coasting, said in the health
      EXPECT_TRUE(any_state(flight_s(f.killed_wall_s), back + kRecoverS * kSpeed, 4u /* MINS_STALE */));
    } else if (f.role == "align") {  // resumed from its file: WARM_START on the rows after
      EXPECT_TRUE(any_state(back, 1e9, 256u /* WARM_START */));
      EXPECT_NE(align_log.find("alignment resumed from"), std::string::npos);
    } else {  // a new SIMU writer: the alignment of that sensor restarts, said in the log
      EXPECT_NE(align_log.find("new publisher"), std::string::npos);
    }
  }
  // The end: within 3 sigma of the truth on every axis.
  const auto last = tadds::test::last_row(states);
  const auto truth = tadds::io::read_simu_truth_csv((d / "sim" / "simu_1_truth.csv").string());
  ASSERT_FALSE(truth.empty());
  const auto at = std::min_element(truth.begin(), truth.end(), [&](const auto& a, const auto& b) {
    return std::fabs(tadds::core::ns_to_s(a.stamp_ns) - last.at("t_s")) <
           std::fabs(tadds::core::ns_to_s(b.stamp_ns) - last.at("t_s"));
  });
  const char* ax[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const double err = last.at(std::string("zeta_") + ax[a] + "_rad") - (at->zeta_stat_rad[a] + at->zeta_flex_rad[a]);
    EXPECT_LT(std::fabs(err), 3.0 * last.at(std::string("zeta_sigma_") + ax[a] + "_rad")) << "axis " << ax[a];
  }
}
