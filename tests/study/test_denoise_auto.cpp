// Two cells of the regime map (scripts/regime-map.py, docs/results.md), a disturbance of the SIMU
// outputs above the cascade's edges and inside its passband: `denoise: auto` decides from the data
// alone (on where denoising helps, off where it does not), and then its estimates are those of
// the mode it chose; `match_noise: measured` makes the σ of a cell honest that the installation's
// vibration modes leave overconfident.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <fstream>
#include <string>

#include "tadds/core/units.hpp"
#include "tadds/study/montecarlo.hpp"

using namespace tadds;
using namespace tadds::study;

namespace {

/// The map's cell "sensor, BAND, 5x, rigid wing": band noise on the outputs with the rms of the
/// default angular (gyros) and linear (accelerometers) vibration modes, no motion vibration.
sim::Scenario sensor_cell(bool above, double amplitude) {
  const double rate_dps = 2.0 * units::kPi * (above ? 20.0 * 0.1 : 8.0 * 0.2) / 60.0 * amplitude;  // 2π f σ
  const double acc_mps2 = 20e-3 * 9.80665 * amplitude;
  const auto triple = [](double x) {
    return "[" + std::to_string(x) + ", " + std::to_string(x) + ", " + std::to_string(x) + "]";
  };
  const std::string gyro_band = above ? "lo_hz: 16, hi_hz: 24" : "lo_hz: 6.4, hi_hz: 9.6";
  const std::string accel_band = above ? "lo_hz: 20, hi_hz: 30" : "lo_hz: 3.2, hi_hz: 4.8";
  const std::string path =
      ::testing::TempDir() + "/tadds_auto_cell_" + std::to_string(::getpid()) + (above ? "_a" : "_i") + ".yaml";
  std::ofstream(path) << "name: cell\ninstallation: " << TADDS_SOURCE_DIR
                      << "/examples/aircraft/paper_pylon_rigid.yaml\n"
                      << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                      << "    structure: {model: rigid, vibration: {angular: [], linear: []}}\n"
                      << "    sensor_disturbance:\n"
                      << "      gyro: {bands: [{" << gyro_band << ", rms_dps: " << triple(rate_dps) << "}]}\n"
                      << "      accel: {bands: [{" << accel_band << ", rms_mps2: " << triple(acc_mps2) << "}]}\n";
  sim::Scenario sc = sim::load_scenario(path);
  std::remove(path.c_str());
  return sc;
}

struct Cell {
  MonteCarloResult r;
  double rms_zeta_stat(std::size_t v) const {  // RSS over the axes of the RMS over the runs, at the end
    return stats_at(r, v, Quantity::kZetaStat, r.runs[v][0].t_s.size() - 1).rms.norm();
  }
};

Cell run_cell(const sim::Scenario& sc,
              std::vector<std::string> variants = {"vatt+denoise=off", "vatt+denoise=on", "vatt+denoise=auto"}) {
  MonteCarloConfig c;
  c.scenario = sc;
  c.runs = 6;
  for (const std::string& v : variants) c.variants.push_back(variant_spec(v));
  return {run_monte_carlo(c)};
}

}  // namespace

TEST(DenoiseAuto, OnWhereTheDisturbanceIsAboveTheEdgesAndTheEstimatesOfOn) {
  const Cell cell = run_cell(sensor_cell(true, 5.0));
  const double off = cell.rms_zeta_stat(0), on = cell.rms_zeta_stat(1), autom = cell.rms_zeta_stat(2);
  EXPECT_LT(on, 0.5 * off);  // the map: 0.17 at 30 runs
  EXPECT_DOUBLE_EQ(autom, on);
  for (std::size_t i = 0; i < 6; ++i) {
    const pipeline::AlignmentEstimate &a = cell.r.runs[2][i].final_estimate, &b = cell.r.runs[1][i].final_estimate;
    EXPECT_GT(a.denoise_delay_s, 2.0) << i;  // denoising is on
    EXPECT_EQ(a.stamp_ns, b.stamp_ns) << i;
    EXPECT_NEAR((a.zeta_stat_rad - b.zeta_stat_rad).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((a.zeta_stat_sigma_rad - b.zeta_stat_sigma_rad).norm(), 0.0, 1e-12) << i;
  }
}

TEST(DenoiseAuto, OffWhereTheDisturbanceIsInsideThePassbandAndTheEstimatesOfOff) {
  const Cell cell = run_cell(sensor_cell(false, 10.0));
  EXPECT_DOUBLE_EQ(cell.rms_zeta_stat(2), cell.rms_zeta_stat(0));
  for (std::size_t i = 0; i < 6; ++i) {
    const pipeline::AlignmentEstimate &a = cell.r.runs[2][i].final_estimate, &b = cell.r.runs[0][i].final_estimate;
    EXPECT_EQ(a.denoise_delay_s, 0.0) << i;  // denoising is off
    EXPECT_EQ(a.stamp_ns, b.stamp_ns) << i;
    EXPECT_NEAR((a.zeta_stat_rad - b.zeta_stat_rad).norm(), 0.0, 1e-12) << i;
  }
}

TEST(MatchNoise, MeasuredMakesTheBoresightSigmaHonestWhereTheInstallationHasNoVibration) {
  // the rigid wing's installation states no vibration; its SIMU outputs carry 2× the default's
  // below the cascade's edges (the map at 90 s: RMS/σ 5.6–6.2 with the installation's R, 0.7–1.0 measured)
  const Cell cell = run_cell(sensor_cell(false, 2.0), {"vatt", "vatt+match_noise=measured"});
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  const AxisStats inst = stats_at(cell.r, 0, Quantity::kZetaStat, end);
  const AxisStats meas = stats_at(cell.r, 1, Quantity::kZetaStat, end);
  for (int a = 0; a < 3; ++a) {  // 6 runs: an RMS within about ±30 % (1σ)
    EXPECT_GT(inst.rms[a] / inst.sigma[a], 2.5) << a;
    EXPECT_LT(meas.rms[a] / meas.sigma[a], 1.8) << a;
  }
  EXPECT_LT(meas.rms.norm(), inst.rms.norm());  // and more accurate: 0.16′ against 0.65′ at 30 runs
}
