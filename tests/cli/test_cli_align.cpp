// tadds align --offline and tadds montecarlo, run as the user runs them.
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
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/study/tuning.hpp"

using namespace tadds;
namespace fs = std::filesystem;

namespace {

using test::Cmd;
using test::last_row;
using test::tmp_dir;

Cmd run(const std::string& args) {
  return test::run_tadds(args);
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A 43 s flight (straight leg and the first turn) of the default scenario, as files.
struct Files {
  sim::Scenario scenario;
  sim::SimResult sim;
  fs::path dir, nav, imu, scenario_file;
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
  pipeline::Aligner a(study::aligner_config_for(f.scenario, 0, filter::parse_variant(variant.c_str())));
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
    // and the estimate is the truth to a fraction of an arcminute (43 s, one turn)
    const core::Vec3 zeta_true = f.sim.simu[0].truth.back().zeta_stat_rad + f.sim.simu[0].truth.back().zeta_flex_rad;
    if (v != "vatt-wavelet") {
      EXPECT_LT((e.zeta_rad - zeta_true).norm(), 4.0 * e.zeta_sigma_rad.norm()) << v;
    }
  }
}

TEST(CliAlign, WingFlexureModelsRunOfflineAndAreVAttOnly) {
  const Files& f = files();
  for (const std::string flex : {"gm2", "wing"}) {
    const fs::path out = f.dir / ("state_" + flex + ".csv");
    const Cmd c =
        run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " + out.string() +
            " --variant vatt --flex " + flex + " --vel-rate 5 --scenario " + f.scenario_file.string());
    ASSERT_EQ(c.rc, 0) << c.out;
    const auto row = last_row(out);
    const core::Vec3 zeta_true = f.sim.simu[0].truth.back().zeta_stat_rad + f.sim.simu[0].truth.back().zeta_flex_rad;
    const core::Vec3 zeta(row.at("zeta_x_rad"), row.at("zeta_y_rad"), row.at("zeta_z_rad"));
    const core::Vec3 sig(row.at("zeta_sigma_x_rad"), row.at("zeta_sigma_y_rad"), row.at("zeta_sigma_z_rad"));
    EXPECT_LT((zeta - zeta_true).norm(), 4.0 * sig.norm()) << flex;
    EXPECT_LT(sig.maxCoeff(), units::arcmin(1.0)) << flex;  // converged after one turn
    EXPECT_GT(row.at("vel_updates"), 5.0 * 40) << flex;     // the 5 Hz velocity match ran
  }
  const Cmd bad = run("align --offline --mins " + f.nav.string() + " --simu " + f.imu.string() + " --out " +
                      (f.dir / "x.csv").string() + " --variant v --flex wing --scenario " + f.scenario_file.string());
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.out.find("--flex wing"), std::string::npos) << bad.out;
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
  // Live mode: an id that is not a station of the scenario is named (without DDS: says so).
  const Cmd c = run("align --sensor-id 42 --duration 0.1");
  EXPECT_NE(c.rc, 0);
  EXPECT_TRUE(c.out.find("sensor_id 42") != std::string::npos || c.out.find("TADDS_WITH_DDS=OFF") != std::string::npos)
      << c.out;
  const Cmd m = run("align --offline --mins a.csv");
  EXPECT_NE(m.rc, 0);
  const Cmd e = run("align --offline --mins /nonexistent.csv --simu b --out " + (files().dir / "x.csv").string());
  EXPECT_EQ(e.rc, 1);
  EXPECT_NE(e.out.find("/nonexistent.csv"), std::string::npos) << e.out;
  const Cmd d = run("align --imu-deadline-periods -1 --duration 0.1");
  EXPECT_NE(d.rc, 0);
  EXPECT_NE(d.out.find("--imu-deadline-periods"), std::string::npos) << d.out;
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
