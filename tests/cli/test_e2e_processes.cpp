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
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.hpp"
#include "tadds/io/csv.hpp"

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
  return " --domain " + std::to_string(tadds::test::test_domain_id()) + " --imu-topic e2e/imu_" + tag +
         " --nav-topic e2e/nav_" + tag + " --alignment-topic e2e/alignment_" + tag;
}

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0;
}

}  // namespace

TEST(EndToEnd, RunOverDdsAsProcessesEqualsOfflineTo1e9) {
  const fs::path d = tmp_dir("e2e_run");
  const Cmd sim = run("simulate --seed 5 --out " + (d / "sim").string());
  ASSERT_EQ(sim.rc, 0) << sim.out;
  const Cmd off = run("align --offline --mins-wait 1000000 --installation " +
                      (d / "sim" / "installation.yaml").string() + " --mins " + (d / "sim" / "mins_nav.csv").string() +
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
  // the integrator's outputs: the installation the aligner was given, the calibration it wrote
  EXPECT_TRUE(fs::exists(d / "run" / "installation.yaml"));
  EXPECT_TRUE(fs::exists(d / "run" / "calibration.yaml"));
}

TEST(EndToEnd, RecordedRunAlignedOfflineEqualsTheLiveStates) {
  // `tadds run` with `tadds record` beside it, then `tadds align --offline` on the recording with
  // the same installation: the same states as the live aligner published, to 1e-9.
  const fs::path d = tmp_dir("e2e_record");
  const Cmd live = run("run --reliable --speed max --no-plots --seed 9 --timeout 300 --out " + (d / "run").string() +
                       " --record " + (d / "rec").string() + dds_args());
  ASSERT_EQ(live.rc, 0) << live.out;
  for (const char* f : {"mins_nav.csv", "simu_1_imu.csv", "align_1.csv"}) ASSERT_TRUE(fs::exists(d / "rec" / f)) << f;
  const Cmd off = run("align --offline --mins-wait 1000000 --installation " +
                      (d / "run" / "installation.yaml").string() + " --mins " + (d / "rec" / "mins_nav.csv").string() +
                      " --simu " + (d / "rec" / "simu_1_imu.csv").string() + " --out " + (d / "offline.csv").string());
  ASSERT_EQ(off.rc, 0) << off.out;
  EXPECT_NE(off.out.find("0 rows skipped"), std::string::npos) << off.out;
  // every recorded state equals the offline one of the same seq
  tadds::io::CsvReader rec((d / "rec" / "align_1.csv").string()), offl((d / "offline.csv").string());
  std::map<double, std::vector<double>> by_seq;
  const std::size_t seq_col = offl.index("seq");
  while (offl.next()) {
    std::vector<double> row;
    for (std::size_t i = 0; i < offl.columns().size(); ++i) row.push_back(offl.get(i));
    by_seq[row[seq_col]] = row;
  }
  ASSERT_EQ(rec.columns(), offl.columns());
  std::size_t compared = 0;
  while (rec.next()) {
    const auto it = by_seq.find(rec.get(seq_col));
    ASSERT_NE(it, by_seq.end()) << "recorded seq " << rec.get(seq_col) << " not in the offline states";
    for (std::size_t i = 0; i < rec.columns().size(); ++i)
      ASSERT_NEAR(rec.get(i), it->second[i], 1e-9) << rec.columns()[i] << " at seq " << rec.get(seq_col);
    ++compared;
  }
  EXPECT_NE(live.out.find("started align"), std::string::npos);
  // The state profile keeps the latest state (KEEP_LAST 1): flat out on a loaded machine a reader
  // may miss some, and the recorder says how many. Every state of the 96 s flight (10 Hz) is
  // either recorded, equal to the offline one, or counted lost by the recorder.
  const std::string rec_log = tadds::test::slurp(d / "run" / "record.log");
  EXPECT_NE(rec_log.find("simu_1_imu.csv"), std::string::npos) << rec_log;
  std::size_t lost = 0;
  std::smatch m;
  if (std::regex_search(rec_log, m, std::regex(R"(alignment[^']*': ([0-9]+) samples reported lost by the reader)")))
    lost = std::stoul(m[1].str());
  EXPECT_EQ(compared + lost, by_seq.size()) << rec_log;
  EXPECT_GT(compared, 900u) << rec_log;
}

TEST(EndToEnd, RestartedAlignerResumesFromItsStateFiles) {
  // The three roles as processes at 2x real time on the default (best-effort) IMU profile; the
  // aligner is killed (-9) once it has published t = 40 s and started again on the same
  // --out-dir. It resumes from the last complete row of its file: at t = 60 s its mounting 1σ is
  // within 20 % of an uninterrupted alignment's (here: the same flight aligned offline). The
  // samples published while no aligner runs are lost (the restart and its discovery take 1.5-3 s
  // here, 3-6 s of flight at 2x); measured 1.02 / 1.03 / 1.07 with a 3 s gap (aligned offline
  // with a 5 s gap: 1.04 / 1.05 / 1.10).
  const fs::path d = tmp_dir("e2e_resume");
  ASSERT_EQ(run("simulate --seed 3 --out " + (d / "sim").string()).rc, 0);
  const std::string inst = (d / "sim" / "installation.yaml").string();
  const Cmd off = run("align --offline --installation " + inst + " --mins " + (d / "sim" / "mins_nav.csv").string() +
                      " --simu " + (d / "sim" / "simu_1_imu.csv").string() + " --out " + (d / "offline.csv").string());
  ASSERT_EQ(off.rc, 0) << off.out;

  const std::string exe = TADDS_CLI, args = dds_args();
  const auto spawn = [&](const std::string& a, const fs::path& log) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", ("exec " + exe + " " + a + " > " + log.string() + " 2>&1").c_str(), nullptr);
      ::_exit(127);
    }
    return pid;
  };
  // The aligners on UDP only: a restarted participant gets the killed one's participant id and so
  // its shared-memory port, which the MINS process still has open (fastdds shm clean below cannot
  // remove it), and the reliable MINS data then went to the dead port (CI: 0 MINS samples taken).
  const std::string align = "align --installation " + inst + " --exit-when-done --out-dir " + (d / "states").string() +
                            " --qos-participant tadds.participant.loopback_udp" + args;
  const pid_t a1 = spawn(align, d / "align1.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double start_at =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() + 2.0;
  const std::string pace = " --speed 2 --seed 3 --start-at " + std::to_string(start_at) + args;
  const pid_t mins = spawn("mins" + pace, d / "mins.log");
  const pid_t simu = spawn("simu" + pace, d / "simu.log");
  // Wait for the state file to pass 40 s, then kill -9 the aligner and start it again.
  const fs::path states = d / "states" / "align_1.csv";
  bool reached = false;
  for (int i = 0; i < 1200 && !reached; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(states)) {
      try {
        reached = last_row(states).at("t_s") >= 40.0;
      } catch (const std::exception&) {
      }
    }
  }
  ASSERT_TRUE(reached) << tadds::test::slurp(d / "align1.log");
  ::kill(a1, SIGKILL);
  int st = 0;
  ::waitpid(a1, &st, 0);
  // A killed participant leaves its shared-memory port behind; the new aligner may get the same
  // port, which the publishers then still see as the dead one's: once in a CI run the restarted
  // aligner matched nobody. Fast DDS's own tool removes the ports no live process holds.
  if (std::system("fastdds shm clean > /dev/null 2>&1") != 0) std::fprintf(stderr, "fastdds shm clean failed\n");
  const double killed_at = last_row(states).at("t_s");
  const pid_t a2 = spawn(align, d / "align2.log");
  for (pid_t p : {mins, simu, a2}) {
    ASSERT_EQ(::waitpid(p, &st, 0), p);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << p << "\n" << tadds::test::slurp(d / "align2.log");
  }
  const std::string log2 = tadds::test::slurp(d / "align2.log");
  EXPECT_NE(log2.find("alignment resumed from"), std::string::npos) << log2;
  // The file goes on where the killed aligner left it: seq continues, the rows after carry WARM_START.
  tadds::io::CsvReader r(states.string());
  const std::size_t c_t = r.index("t_s"), c_seq = r.index("seq"), c_h = r.index("health");
  const std::size_t c_sig[3] = {r.index("zeta_stat_sigma_x_rad"), r.index("zeta_stat_sigma_y_rad"),
                                r.index("zeta_stat_sigma_z_rad")};
  double last_seq = -1, sig60[3] = {0, 0, 0};
  bool resumed_rows = false;
  while (r.next()) {
    EXPECT_GT(r.get(c_seq), last_seq);
    last_seq = r.get(c_seq);
    const double t = r.get(c_t);
    if (t > killed_at + 1e-6) resumed_rows = resumed_rows || (static_cast<std::uint32_t>(r.get(c_h)) & 256u);
    if (std::fabs(t - 60.0) < 1e-6)
      for (int a = 0; a < 3; ++a) sig60[a] = r.get(c_sig[a]);
  }
  EXPECT_TRUE(resumed_rows);
  tadds::io::CsvReader ref((d / "offline.csv").string());
  double ref60[3] = {0, 0, 0};
  while (ref.next())
    if (std::fabs(ref.get(ref.index("t_s")) - 60.0) < 1e-6)
      for (int a = 0; a < 3; ++a) ref60[a] = ref.get(ref.index(r.columns()[c_sig[a]]));
  for (int a = 0; a < 3; ++a) {
    ASSERT_GT(ref60[a], 0.0);
    ASSERT_GT(sig60[a], 0.0) << "no state at t = 60 s after the restart";
    EXPECT_LT(std::fabs(sig60[a] / ref60[a] - 1.0), 0.2) << "axis " << a << ": " << sig60[a] << " vs " << ref60[a];
  }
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

TEST(EndToEnd, RunWithTheZeroCopyImuProfiles) {
  // Data sharing: `tadds simu` writes ImuStreamSample from loans on <imu topic>/1, `tadds align`
  // reads that topic; every other topic as usual.
  const fs::path d = tmp_dir("e2e_zero_copy");
  const Cmd live =
      run("run --speed 16 --no-plots --seed 5 --timeout 120 --qos-imu-writer tadds.imu.zero_copy.writer "
          "--qos-imu-reader tadds.imu.zero_copy.reader --out " +
          (d / "run").string() + dds_args());
  ASSERT_EQ(live.rc, 0) << live.out;
  EXPECT_NE(live.out.find("converged"), std::string::npos) << live.out;
  std::ifstream simu_log(d / "run" / "simu.log");
  const std::string simu((std::istreambuf_iterator<char>(simu_log)), std::istreambuf_iterator<char>());
  EXPECT_NE(simu.find("'e2e/imu_" + std::to_string(getpid()) +
                      "/1' (ImuStreamSample, one topic per sensor, written "
                      "from loaned shared memory"),
            std::string::npos)
      << simu;
  EXPECT_GT(last_row(d / "run" / "align_1.csv").at("vel_updates"), 90.0);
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
    // The aligner's final estimate, published because it was told to stop, is counted apart.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        c.out, m, std::regex(R"(states (\d+) \(measured (\d+), unmatched 0, published on the stop request (\d+)\))")))
        << c.out;
    EXPECT_LE(std::stoul(m[2]) + std::stoul(m[3]), std::stoul(m[1])) << c.out;
    EXPECT_LE(std::stoul(m[3]), 1u) << c.out;
  }
  // The zero-copy IMU profiles (data sharing, one topic per sensor) in the same harness.
  const Cmd zc =
      run("latency pipeline --duration 5 --warmup 2 --qos-imu-writer tadds.imu.zero_copy.writer --qos-imu-reader "
          "tadds.imu.zero_copy.reader" +
          dds_args());
  ASSERT_EQ(zc.rc, 0) << zc.out;
  EXPECT_NE(zc.out.find("p50"), std::string::npos) << zc.out;
  EXPECT_NE(zc.out.find("unmatched 0"), std::string::npos) << zc.out;
}

// --breakdown: every state measured is split into stages from the two processes' stage times
// (one steady clock), which are never negative and add up to the state's latency.
TEST(EndToEnd, PipelineLatencyBreakdownAddsUpToTheTotal) {
  for (const char* placement : {"ipc", "inproc"}) {
    const fs::path out = tmp_dir(std::string("pipeline_breakdown_") + placement);
    const Cmd c = run(std::string("latency pipeline --duration 5 --warmup 2 --breakdown --placement ") + placement +
                      " --out " + out.string() + dds_args());
    ASSERT_EQ(c.rc, 0) << c.out;
    EXPECT_NE(c.out.find("breakdown over"), std::string::npos) << c.out;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "pipeline_summary.json"));
    const auto& b = j.at("breakdown");
    const std::size_t measured = j.at("latency_ns").at("count");
    EXPECT_GT(measured, 20u) << placement;
    EXPECT_EQ(b.at("states_joined").get<std::size_t>(), measured) << placement;
    double sum_of_means = 0.0, release_mean = 0.0;
    std::vector<std::string> names;
    for (const auto& st : b.at("stages")) {
      const std::string name = st.at("stage");
      names.push_back(name);
      EXPECT_EQ(st.at("ns").at("count").get<std::size_t>(), measured) << name;
      EXPECT_GE(st.at("ns").at("min").get<double>(), 0.0) << placement << " " << name;
      if (name[0] != '(') sum_of_means += st.at("ns").at("mean").get<double>();  // "(...)": within another
      if (name == "release") release_mean = st.at("ns").at("mean").get<double>();
    }
    EXPECT_EQ(names, (std::vector<std::string>{"release", "imu_trip", "queue", "mins_wait", "filter", "state_trip",
                                               "(write call)"}));
    EXPECT_NEAR(sum_of_means, j.at("latency_ns").at("mean").get<double>(), 1.0) << placement;
    // The figure from the publish call is the same states without the publisher's release.
    const auto& from_call = j.at("latency_from_publish_call_ns");
    EXPECT_EQ(from_call.at("count").get<std::size_t>(), measured) << placement;
    EXPECT_NEAR(from_call.at("mean").get<double>(), j.at("latency_ns").at("mean").get<double>() - release_mean, 1.0)
        << placement;
  }
}
