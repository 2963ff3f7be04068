// tadds align --offline and tadds montecarlo, run as the user runs them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "cli_test_util.hpp"
#include "tadds/config/calibration.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/sim_csv.hpp"
#include "tadds/io/state_csv.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/study/evaluate.hpp"

using namespace tadds;
namespace fs = std::filesystem;

namespace {

using test::Cmd;
using test::last_row;
using test::tmp_dir;

Cmd run(const std::string& args) {
  return test::run_tadds(args);
}

using test::slurp;

/// A 43 s flight (straight leg and the first turn) of the default scenario, as files.
struct Files {
  sim::Scenario scenario;
  sim::SimResult sim;
  fs::path dir, nav, imu, scenario_file, installation_file;
};

const Files& files() {
  static const Files f = [] {
    Files x;
    x.scenario = sim::default_scenario();
    x.scenario.flight.segments.resize(2);
    x.sim = sim::simulate(x.scenario, 7);
    x.dir = tmp_dir("cli_align");
    x.nav = x.dir / "nav.csv";
    x.imu = x.dir / "imu.csv";
    x.scenario_file = x.dir / "scenario.yaml";
    x.installation_file = x.dir / "installation.yaml";
    std::ofstream(x.installation_file) << config::installation_to_yaml(x.scenario.installation);
    io::write_nav_csv(x.nav.string(), x.sim.mins);
    io::write_imu_csv(x.imu.string(), x.sim.simu[0].imu);
    std::ofstream(x.scenario_file) << sim::scenario_to_yaml(x.scenario);
    return x;
  }();
  return f;
}

/// The same alignment in process, from the samples written to the files.
pipeline::AlignmentEstimate in_process(const std::string& variant) {
  const Files& f = files();
  config::Installation inst = f.scenario.installation;
  inst.stations[0].filter.model = variant;
  pipeline::Aligner a(config::aligner_config(inst, 1));
  const auto nav = io::read_nav_csv(f.nav.string());
  const auto imu = io::read_imu_csv(f.imu.string());
  pipeline::AlignmentEstimate last;
  a.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) { last = e; });
  pipeline::run_offline(a, nav, imu);
  return last;
}

}  // namespace

TEST(CliAlign, OfflineEqualsTheInProcessAlignerToTheLastBit) {
  const Files& f = files();
  for (const std::string v : {"v", "vatt", "vatt-wavelet"}) {
    const fs::path out = f.dir / ("state_" + v + ".csv");
    const Cmd c = run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                      out.string() + " --variant " + v + " --scenario " + f.scenario_file.string());
    ASSERT_EQ(c.rc, 0) << c.out;
    EXPECT_NE(c.out.find("0 rows skipped"), std::string::npos) << c.out;
    const auto row = last_row(out);
    const pipeline::AlignmentEstimate e = in_process(v);
    EXPECT_EQ(row.at("t_s"), core::ns_to_s(e.stamp_ns));
    EXPECT_EQ(row.at("zeta_x_rad"), e.zeta_rad.x());
    EXPECT_EQ(row.at("zeta_z_rad"), e.zeta_rad.z());
    EXPECT_EQ(row.at("zeta_sigma_y_rad"), e.zeta_sigma_rad.y());
    EXPECT_EQ(row.at("qw_bn"), e.q_bn.w());
    EXPECT_EQ(row.at("gyro_bias_y_radps"), e.gyro_bias_b_radps.y());
    EXPECT_EQ(row.at("att_updates"), e.att_updates);
    EXPECT_EQ(row.at("health"), e.health);
    EXPECT_EQ(row.at("denoise_delay_s"), v == "vatt-wavelet" ? 2.325 : 0.0);
    // one row per state: time stamps and sequence numbers strictly increase, to the last row
    const auto states = io::read_state_csv(out.string(), 1);
    ASSERT_GT(states.size(), 400u) << v;
    for (std::size_t i = 1; i < states.size(); ++i) {
      ASSERT_GT(states[i].stamp_ns, states[i - 1].stamp_ns) << v << " row " << i;
      ASSERT_EQ(states[i].seq, states[i - 1].seq + 1) << v << " row " << i;
    }
    // and the estimate is the truth to a fraction of an arcminute (43 s, one turn)
    const core::Vec3 zeta_true = f.sim.simu[0].truth.back().zeta_stat_rad + f.sim.simu[0].truth.back().zeta_flex_rad;
    if (v != "vatt-wavelet") {
      EXPECT_LT((e.zeta_rad - zeta_true).norm(), 4.0 * e.zeta_sigma_rad.norm()) << v;
    }
  }
}

TEST(CliAlign, WingFlexureModelsRunOffline) {
  const Files& f = files();
  for (const std::string model : {"vatt24", "vatt30"}) {
    const fs::path out = f.dir / ("state_" + model + ".csv");
    const Cmd c =
        run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " + out.string() +
            " --variant " + model + " --vel-rate 5 --installation " + f.installation_file.string());
    ASSERT_EQ(c.rc, 0) << c.out;
    const auto row = last_row(out);
    const core::Vec3 zeta_true = f.sim.simu[0].truth.back().zeta_stat_rad + f.sim.simu[0].truth.back().zeta_flex_rad;
    const core::Vec3 zeta(row.at("zeta_x_rad"), row.at("zeta_y_rad"), row.at("zeta_z_rad"));
    const core::Vec3 sig(row.at("zeta_sigma_x_rad"), row.at("zeta_sigma_y_rad"), row.at("zeta_sigma_z_rad"));
    EXPECT_LT((zeta - zeta_true).norm(), 4.0 * sig.norm()) << model;
    EXPECT_LT(sig.maxCoeff(), units::arcmin(1.0)) << model;  // converged after one turn
    EXPECT_GT(row.at("vel_updates"), 5.0 * 40) << model;     // the 5 Hz velocity match ran
    // the static part (the boresight) is reported apart, with a σ of its own
    const core::Vec3 stat(row.at("zeta_stat_x_rad"), row.at("zeta_stat_y_rad"), row.at("zeta_stat_z_rad"));
    EXPECT_LT((stat - f.sim.simu[0].zeta_stat_rad).norm(), 4.0 * sig.norm()) << model;
  }
  const Cmd bad = run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                      (f.dir / "x.csv").string() + " --variant wing --installation " + f.installation_file.string());
  EXPECT_NE(bad.rc, 0);
  EXPECT_NE(bad.out.find("--variant"), std::string::npos) << bad.out;
}

TEST(CliAlign, CalibrationIsWrittenAndWarmStartsTheNextAlignment) {
  const Files& f = files();
  const fs::path d = tmp_dir("cli_align_cal");
  const std::string common = "align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() +
                             " --installation " + f.installation_file.string();
  const Cmd a = run(common + " --out " + (d / "cold.csv").string());
  ASSERT_EQ(a.rc, 0) << a.out;
  ASSERT_TRUE(fs::exists(d / "calibration.yaml")) << a.out;  // next to --out
  const config::Calibration cal = config::load_calibration((d / "calibration.yaml").string());
  ASSERT_EQ(cal.stations.size(), 1u);
  const auto cold = last_row(d / "cold.csv");
  EXPECT_EQ(cal.stations[0].zeta_stat_rad.x(), cold.at("zeta_stat_x_rad"));
  EXPECT_EQ(cal.stations[0].zeta_stat_sigma_rad.z(), cold.at("zeta_stat_sigma_z_rad"));
  EXPECT_NEAR(cal.stations[0].aligned_s, 43.0, 0.1);

  const Cmd b = run(common + " --out " + (d / "warm.csv").string() + " --warm-start " +
                    (d / "calibration.yaml").string() + " --calibration " + (d / "cal2.yaml").string());
  ASSERT_EQ(b.rc, 0) << b.out;
  const auto warm = last_row(d / "warm.csv");
  EXPECT_TRUE(static_cast<std::uint32_t>(warm.at("health")) & pipeline::kHealthWarmStart);
  EXPECT_FALSE(static_cast<std::uint32_t>(cold.at("health")) & pipeline::kHealthWarmStart);
  // the same data again with the first result as the prior: at least as sure, and the same answer
  for (const char* ax : {"x", "y", "z"}) {
    const std::string sk = std::string("zeta_stat_sigma_") + ax + "_rad", zk = std::string("zeta_stat_") + ax + "_rad";
    EXPECT_LE(warm.at(sk), cold.at(sk) * 1.001) << ax;
    EXPECT_LT(std::fabs(warm.at(zk) - cold.at(zk)), 3.0 * cold.at(sk)) << ax;
  }
  EXPECT_TRUE(fs::exists(d / "cal2.yaml"));
  // a calibration of a station the installation does not have is named
  std::ofstream(d / "other.yaml") << "stations:\n  - {sensor_id: 9, mounting_rpy_deg: 0, zeta_arcmin: 0, "
                                     "zeta_sigma_arcmin: 1, lever_arm_m: 0, lever_arm_error_m: 0, "
                                     "lever_arm_error_sigma_m: 0.01}\n";
  const Cmd c = run(common + " --out " + (d / "x.csv").string() + " --warm-start " + (d / "other.yaml").string());
  EXPECT_EQ(c.rc, 1);
  EXPECT_NE(c.out.find("calibrates sensor_id 9"), std::string::npos) << c.out;
}

TEST(CliAlign, AFlightTheProjectDidNotGenerateAlignsWithOnlyAnInstallationFile) {
  // A newcomer's own data: a turntable flight written by an independent numpy script (closed-form
  // increments), and an installation file written by hand. Nothing else is given to tadds.
  const fs::path d = tmp_dir("cli_align_own_data");
  const std::string py =
      "/usr/bin/python3 " + std::string(TADDS_SOURCE_DIR) + "/tests/cli/turntable_flight.py " + d.string() + " 2>&1";
  ASSERT_EQ(std::system(py.c_str()), 0) << "needs /usr/bin/python3 with numpy (Debian: python3-numpy)";
  std::ofstream(d / "aircraft.yaml") << R"(name: turntable
mins: {rate_hz: 100}
stations:
  - sensor_id: 5
    name: pod
    rate_hz: 200
    lever_arm_m: [0, 0, 0]
    lever_arm_sigma_m: 0.01
    mounting_rpy_deg: [0, 0, 90]
    mounting_sigma_deg: 1
    grade: {accel_bias_ug: 100, accel_noise_ug_rthz: 50, gyro_bias_dph: 0.5, gyro_noise_dph_rthz: 1.8}
    structure: {model: rigid}
)";
  const Cmd c =
      run("align --offline --installation " + (d / "aircraft.yaml").string() + " --mins " + (d / "mins.csv").string() +
          " --simu " + (d / "simu.csv").string() + " --out " + (d / "state.csv").string());
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find("0 rows skipped"), std::string::npos) << c.out;
  std::ifstream t(d / "truth.txt");
  core::Vec3 zeta;
  t >> zeta.x() >> zeta.y() >> zeta.z();
  const auto row = last_row(d / "state.csv");
  EXPECT_TRUE(static_cast<std::uint32_t>(row.at("health")) & pipeline::kHealthConverged) << row.at("health");
  for (const char* a : {"x", "y", "z"}) {
    const double est = row.at(std::string("zeta_stat_") + a + "_rad"),
                 sig = row.at(std::string("zeta_stat_sigma_") + a + "_rad");
    const double truth = zeta[a[0] - 'x'];
    EXPECT_LT(sig, units::arcmin(1.0)) << a;
    EXPECT_LT(std::fabs(est - truth), 3.0 * sig)
        << a << ": " << units::to_arcmin(est) << "' vs the true " << units::to_arcmin(truth) << "' (1 sigma "
        << units::to_arcmin(sig) << "')";
  }
  EXPECT_TRUE(fs::exists(d / "calibration.yaml"));
}

TEST(CliAlign, BadRowsAreSkippedWithAMessageAndChangeNothing) {
  const Files& f = files();
  // copies of the files with a NaN row and a row going back in time inserted (not replacing any)
  const auto insert_bad = [](const fs::path& in, const fs::path& out, std::size_t at) {
    std::ifstream is(in);
    std::ofstream os(out);
    std::string line, prev;
    std::size_t n = 0;
    while (std::getline(is, line)) {
      os << line << "\n";
      if (!line.empty() && line[0] != '#' && n > 0 && n == at) {
        std::string nan_row = line;
        nan_row.replace(nan_row.rfind(',') - 1, 1, "nan");  // a non-finite value
        os << nan_row << "\n" << prev << "\n";              // and the previous row again (time backwards)
      }
      if (!line.empty() && line[0] != '#') {
        prev = line;
        ++n;
      }
    }
  };
  const fs::path nav = f.dir / "nav_bad.csv", imu = f.dir / "imu_bad.csv";
  insert_bad(f.nav, nav, 1500);
  insert_bad(f.imu, imu, 4000);
  const fs::path out_clean = f.dir / "state_clean.csv", out_bad = f.dir / "state_bad.csv";
  ASSERT_EQ(run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                out_clean.string() + " --scenario " + f.scenario_file.string())
                .rc,
            0);
  const Cmd c = run("align --offline --mins " + nav.string() + " --simu " + imu.string() + " --out " +
                    out_bad.string() + " --scenario " + f.scenario_file.string());
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find("4 rows skipped"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("nav_bad.csv:"), std::string::npos) << c.out;  // messages name the file and line
  EXPECT_NE(c.out.find("imu_bad.csv:"), std::string::npos) << c.out;
  EXPECT_EQ(slurp(out_clean).substr(slurp(out_clean).find('\n', 200)),
            slurp(out_bad).substr(slurp(out_bad).find('\n', 200)));
  // --strict stops at the first one, naming it
  const Cmd s = run("align --offline --strict --mins " + nav.string() + " --simu " + imu.string() + " --out " +
                    (f.dir / "state_strict.csv").string() + " --scenario " + f.scenario_file.string());
  EXPECT_EQ(s.rc, 1);
  EXPECT_NE(s.out.find("nav_bad.csv:"), std::string::npos) << s.out;
}

TEST(CliAlign, BadArgumentsAndMissingFilesAreNamed) {
  const std::string inst = " --installation " + files().installation_file.string();
  // Without an installation it refuses, saying what to pass (live and offline).
  for (const std::string mode : {"--duration 0.1", "--offline --mins a --simu b --out c"}) {
    const Cmd n = run("align " + mode);
    EXPECT_EQ(n.rc, 1) << n.out;
    EXPECT_NE(n.out.find("tadds align needs the installation: --installation FILE"), std::string::npos) << n.out;
  }
  // A station id the installation does not have is named, with the ids it has.
  for (const std::string mode : {"--duration 0.1", "--offline --mins a --simu b --out c"}) {
    const Cmd c = run("align --sensor-id 42 " + mode + inst);
    EXPECT_EQ(c.rc, 1) << c.out;
    EXPECT_NE(c.out.find("no station with sensor_id 42 (it has sensor_id 1)"), std::string::npos) << c.out;
  }
  const Cmd m = run("align --offline --mins a.csv" + inst);
  EXPECT_NE(m.rc, 0);
  const Cmd e =
      run("align --offline --mins /nonexistent.csv --simu b --out " + (files().dir / "x.csv").string() + inst);
  EXPECT_EQ(e.rc, 1);
  EXPECT_NE(e.out.find("/nonexistent.csv"), std::string::npos) << e.out;
  const Cmd d = run("align --imu-deadline-periods -1 --duration 0.1" + inst);
  EXPECT_NE(d.rc, 0);
  EXPECT_NE(d.out.find("--imu-deadline-periods"), std::string::npos) << d.out;
  const Cmd both = run("align --duration 0.1 --scenario " + files().scenario_file.string() + inst);
  EXPECT_EQ(both.rc, 1);
  EXPECT_NE(both.out.find("not both"), std::string::npos) << both.out;
  const Cmd typo = run("align --duration 0.1 --installation " + (files().dir / "nope.yaml").string());
  EXPECT_EQ(typo.rc, 1);
  EXPECT_NE(typo.out.find("nope.yaml: cannot open installation file"), std::string::npos) << typo.out;
  // Sensor id ranges: each id is checked against the installation; a bad range is named.
  const Cmd range = run("align --sensor-id 1-3 --duration 0.1" + inst);
  EXPECT_EQ(range.rc, 1) << range.out;
  EXPECT_NE(range.out.find("no station with sensor_id 2"), std::string::npos) << range.out;
  for (const std::string bad : {"3-1", "x", "1-", "-2"}) {
    const Cmd r = run("align --sensor-id " + bad + " --duration 0.1" + inst);
    EXPECT_NE(r.rc, 0) << bad;
    EXPECT_NE(r.out.find("--sensor-id"), std::string::npos) << bad << ": " << r.out;
  }
  // --reliable is for the live mode, and chooses the reader profiles itself.
  const Cmd rel = run("align --reliable --offline --mins a --simu b --out c" + inst);
  EXPECT_NE(rel.rc, 0);
  EXPECT_NE(rel.out.find("--reliable"), std::string::npos) << rel.out;
  const Cmd rel2 = run("align --reliable --qos-imu-reader tadds.imu.reader --duration 0.1" + inst);
  EXPECT_NE(rel2.rc, 0);
  EXPECT_NE(rel2.out.find("not both"), std::string::npos) << rel2.out;
}

TEST(CliMonteCarlo, SameBytesWhateverTheThreadCountAndPlotsDrawn) {
  const Files& f = files();
  const fs::path a = tmp_dir("cli_mc_a"), b = tmp_dir("cli_mc_b");
  const std::string common =
      "montecarlo --runs 3 --variants v,vatt,vatt-wavelet --scenario " + f.scenario_file.string() + " --seed 5";
  const Cmd ca = run(common + " --threads 1 --out " + a.string());
  ASSERT_EQ(ca.rc, 0) << ca.out;
  const Cmd cb = run(common + " --threads 2 --no-plots --out " + b.string());
  ASSERT_EQ(cb.rc, 0) << cb.out;
  for (const char* name :
       {"table5.csv", "series_v.csv", "series_vatt.csv", "series_vatt-wavelet.csv", "runs_vatt.csv"}) {
    EXPECT_FALSE(slurp(a / name).empty()) << name;
    EXPECT_EQ(slurp(a / name), slurp(b / name)) << name;
  }
  EXPECT_NE(ca.out.find("| vatt | 43 "), std::string::npos) << ca.out;  // the Table-5 summary
  for (const char* png : {"fig5_attitude_error.png", "fig6_gyro_drift.png", "mounting_error.png", "nees.png"}) {
    EXPECT_GT(fs::file_size(a / png), 10000u) << png;
    EXPECT_EQ(slurp(a / png).substr(1, 3), "PNG");
  }
  EXPECT_FALSE(fs::exists(b / "nees.png"));
}

TEST(CliEvaluate, ScoresAStateFileAsTheLibraryDoes) {
  const Files& f = files();
  const fs::path truth = f.dir / "simu_1_truth.csv", states = f.dir / "state_eval.csv";
  io::write_simu_truth_csv(truth.string(), f.sim.simu[0].initial, f.sim.simu[0].truth);
  ASSERT_EQ(run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " + states.string() +
                " --installation " + f.installation_file.string())
                .rc,
            0);
  const Cmd c = run("evaluate --states " + states.string() + " --truth " + truth.string() + " --at 20,40 --format csv");
  ASSERT_EQ(c.rc, 0) << c.out;
  study::EvalRun r{states.string(), io::read_state_csv(states.string(), 1), io::read_simu_truth_csv(truth.string())};
  const auto rows = study::evaluate({r}, {20.0, 40.0});
  // every row of the library's result is a line of the command's CSV (errors in arcmin here)
  for (const auto& row : rows) {
    if (row.quantity != study::Scored::kZetaStat) continue;
    const std::string start =
        fmt::format("zeta_stat,{},1,arcmin,{},", row.t_s, row.mean.x() * (1.0 / units::kArcminToRad));
    EXPECT_NE(c.out.find(start), std::string::npos) << start << "\n" << c.out;
  }
  const Cmd text = run("evaluate --states " + states.string() + " --truth " + truth.string() + " --at 40");
  ASSERT_EQ(text.rc, 0) << text.out;
  EXPECT_NE(text.out.find("zeta_stat"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("NEES"), std::string::npos) << text.out;
  const Cmd late = run("evaluate --states " + states.string() + " --truth " + truth.string() + " --at 400");
  EXPECT_EQ(late.rc, 1);
  EXPECT_NE(late.out.find("no state within 0.5 s of t = 400 s"), std::string::npos) << late.out;
}

// A directory of runs is the same as naming their files; the series holds every state's error as
// the library computes it, and the plot is drawn.
TEST(CliEvaluate, ADirectoryOfRunsTheSeriesAndThePlot) {
  const Files& f = files();
  const fs::path runs = tmp_dir("cli_evaluate_runs");
  fs::remove_all(runs);
  std::vector<std::string> states, truths;
  for (const std::string v : {"vatt", "v"}) {
    const fs::path d = runs / ("run_" + v);
    fs::create_directories(d);
    io::write_simu_truth_csv((d / "simu_1_truth.csv").string(), f.sim.simu[0].initial, f.sim.simu[0].truth);
    ASSERT_EQ(run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                  (d / "align_1.csv").string() + " --variant " + v + " --installation " + f.installation_file.string())
                  .rc,
              0);
    states.push_back((d / "align_1.csv").string());
    truths.push_back((d / "simu_1_truth.csv").string());
  }
  fs::create_directories(runs / "notes");  // neither file: skipped, and said
  const Cmd named = run("evaluate --states " + states[0] + " " + states[1] + " --truth " + truths[0] + " " + truths[1] +
                        " --at 20,40 --format csv");
  const fs::path series = runs / "series.csv", png = runs / "errors.png";
  const Cmd dir = run("evaluate --runs " + runs.string() + " --at 20,40 --format csv --series " + series.string() +
                      " --plot " + png.string());
  ASSERT_EQ(named.rc, 0) << named.out;
  ASSERT_EQ(dir.rc, 0) << dir.out;
  EXPECT_NE(dir.out.find("1 subdirectories without both files skipped: notes"), std::string::npos) << dir.out;
  EXPECT_NE(dir.out.find(named.out.substr(0, named.out.size() - 1)), std::string::npos) << dir.out;  // same table
  EXPECT_GT(fs::file_size(png), 10000u);
  // the series: run 0 (run_v, the first in name order), ζ at each state, as error_series gives it
  study::EvalRun r{states[1], io::read_state_csv(states[1], 1), io::read_simu_truth_csv(truths[1])};
  const auto want = study::error_series(r, study::Scored::kZeta);
  ASSERT_GT(want.size(), 400u);
  std::ifstream in(series);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "run,quantity,unit,t_s,err_x,err_y,err_z,sigma_x,sigma_y,sigma_z");
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (line.rfind("0,zeta,arcmin,", 0) != 0) continue;
    ASSERT_LT(n, want.size());
    const double k = 1.0 / units::kArcminToRad;
    EXPECT_EQ(line, fmt::format("0,zeta,arcmin,{},{},{},{},{},{},{}", want[n].t_s, want[n].error.err.x() * k,
                                want[n].error.err.y() * k, want[n].error.err.z() * k, want[n].error.sigma.x() * k,
                                want[n].error.sigma.y() * k, want[n].error.sigma.z() * k));
    ++n;
  }
  EXPECT_EQ(n, want.size());
  const Cmd both =
      run("evaluate --runs " + runs.string() + " --states " + states[0] + " --truth " + truths[0] + " --at 20");
  EXPECT_EQ(both.rc, 1);
  EXPECT_NE(both.out.find("--runs DIR or --states/--truth, not both"), std::string::npos) << both.out;
}

TEST(CliAlign, DenoiseAutoDecidesFromTheDataAndSaysWhy) {
  const Files& f = files();
  const fs::path out = f.dir / "state_auto.csv";
  const std::string base = "align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                           out.string() + " --variant vatt --scenario " + f.scenario_file.string();
  // the default flight's wing vibrates at 20 and 25 Hz, above the cascade's edges: on
  const Cmd c = run(base + " --denoise auto");
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find("denoise auto: power above the cascade's edges over 512 samples"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find(": on"), std::string::npos) << c.out;
  EXPECT_EQ(last_row(out).at("denoise_delay_s"), 2.325);
  const Cmd bad = run(base + " --denoise maybe");
  EXPECT_NE(bad.rc, 0);
  EXPECT_NE(bad.out.find("--denoise"), std::string::npos) << bad.out;
}
