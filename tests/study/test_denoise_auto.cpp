// Two cells of the regime map (scripts/regime-map.py, docs/results.md), a disturbance of the SIMU
// outputs above the cascade's edges and inside its passband: `denoise: auto` decides from the data
// alone (on where denoising helps, off where it does not), and then its estimates are those of
// the mode it chose; `match_noise: measured` makes the σ of a cell honest that the installation's
// vibration modes leave overconfident.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "tadds/config/installation.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/study/montecarlo.hpp"

using namespace tadds;
using namespace tadds::study;

namespace {

/// The map's cell "sensor, BAND, 5x, rigid wing" (or the flexing wing, its flexure kept): band
/// noise on the outputs with the rms of the default angular (gyros) and linear (accelerometers)
/// vibration modes, no motion vibration; the MINS attitude exact, or with white noise of that 1σ
/// (the map's --mins-attitude-noise-arcsec).
sim::Scenario sensor_cell(bool above, double amplitude, bool flexing = false, double mins_noise_arcsec = 0.0) {
  const double rate_dps = 2.0 * units::kPi * (above ? 20.0 * 0.1 : 8.0 * 0.2) / 60.0 * amplitude;  // 2π f σ
  const double acc_mps2 = 20e-3 * 9.80665 * amplitude;
  const auto triple = [](double x) {
    return "[" + std::to_string(x) + ", " + std::to_string(x) + ", " + std::to_string(x) + "]";
  };
  const std::string gyro_band = above ? "lo_hz: 16, hi_hz: 24" : "lo_hz: 6.4, hi_hz: 9.6";
  const std::string accel_band = above ? "lo_hz: 20, hi_hz: 30" : "lo_hz: 3.2, hi_hz: 4.8";
  const std::string path =
      ::testing::TempDir() + "/tadds_auto_cell_" + std::to_string(::getpid()) + (above ? "_a" : "_i") + ".yaml";
  const std::string structure = flexing ? "model: flexible, angular_flexure_sigma_arcmin: 3, angular_flexure_tau_s: "
                                          "0.5, linear_flexure_sigma_m: [0.005, 0.005, 0.01], linear_flexure_tau_s: 1.0"
                                        : "model: rigid";
  std::ofstream(path) << "name: cell\ninstallation: " << TADDS_SOURCE_DIR << "/examples/aircraft/"
                      << (flexing ? "paper_pylon.yaml" : "paper_pylon_rigid.yaml") << "\n"
                      << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                      << "    structure: {" << structure << ", vibration: {angular: [], linear: []}}\n"
                      << "    sensor_disturbance:\n"
                      << "      gyro: {bands: [{" << gyro_band << ", rms_dps: " << triple(rate_dps) << "}]}\n"
                      << "      accel: {bands: [{" << accel_band << ", rms_mps2: " << triple(acc_mps2) << "}]}\n";
  if (mins_noise_arcsec > 0.0)
    std::ofstream(path, std::ios::app) << "mins:\n  errors: {attitude_noise_deg: " << mins_noise_arcsec / 3600.0
                                       << "}\n";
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
              std::vector<std::string> variants = {"vatt+denoise=off", "vatt+denoise=on", "vatt+denoise=auto"},
              int runs = 6) {
  MonteCarloConfig c;
  c.scenario = sc;
  c.runs = runs;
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

TEST(DenoiseAuto, ADenoisedRecordEndsOnItsLastFullyDenoisedSample) {
  // The cascade's output for the last 2.3 s of a record needs samples that never come; the batch
  // transform's mirrored boundary used to stand in for them, and at 20× band noise above the
  // edges the last state's φ and total ζ were 5–15× their error at 90 s (RMS/σ up to 20). The
  // record now ends with the last sample whose look-ahead arrived: as accurate as at 90 s.
  const std::string v =
      "vatt30+match_noise=measured+vibration_states=measured+att_rate_hz=100+vibration_source=sensor+denoise=on";
  const Cell cell = run_cell(sensor_cell(true, 20.0, false, 2.0), {"vatt", v}, 6);
  const std::size_t end = cell.r.runs[1][0].t_s.size() - 1, at90 = index_at(cell.r, 1, 90.0);
  EXPECT_NEAR(cell.r.runs[1][0].t_s[end], cell.r.runs[0][0].t_s.back() - 2.325, 1.0);  // 1 s evaluation grid
  EXPECT_EQ(index_at(cell.r, 1, 96.0), end);
  for (Quantity q : {Quantity::kPhi, Quantity::kZeta, Quantity::kZetaStat}) {
    const AxisStats last = stats_at(cell.r, 1, q, end), mid = stats_at(cell.r, 1, q, at90);
    EXPECT_LT(last.rms.norm(), 1.5 * mid.rms.norm()) << static_cast<int>(q);
    for (int a = 0; a < 3; ++a) EXPECT_LT(last.rms[a] / last.sigma[a], 2.0) << static_cast<int>(q) << " axis " << a;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const pipeline::AlignmentEstimate& e = cell.r.runs[1][i].final_estimate;
    const double behind_s = core::ns_to_s(cell.r.runs[0][i].final_estimate.stamp_ns - e.stamp_ns);
    EXPECT_GT(behind_s, e.denoise_delay_s - 1e-9) << i;
    EXPECT_LT(behind_s, e.denoise_delay_s + 0.1) << i;  // the last update before it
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

namespace {

/// The paper's pylon on a rigid structure with `vibration` (a YAML map entry, or "") stated.
void write_rigid_installation(const std::string& path, const std::string& vibration) {
  std::ofstream(path) << "name: rigid_vibrating\nstations:\n  - sensor_id: 1\n    name: wing_pylon\n"
                      << "    rate_hz: 200\n    lever_arm_m: [-2.0, 4.5, 0.5]\n    lever_arm_sigma_m: 0.02\n"
                      << "    mounting_rpy_deg: [0, 0, 0]\n    mounting_sigma_deg: 1.0\n"
                      << "    grade: {accel_bias_ug: 200, accel_noise_ug_rthz: 50, gyro_bias_dph: 1.0, "
                         "gyro_noise_dph_rthz: 1.8}\n"
                      << "    structure: {model: rigid" << (vibration.empty() ? "" : ", " + vibration) << "}\n";
}

/// The rigid wing with angular vibration as motion, inside the cascade's passband (8 Hz, 2′ rms per
/// axis: 10× the default mode), no linear vibration; `declared`: the installation states the mode.
sim::Scenario angular_motion_cell(bool declared) {
  const std::string base =
      ::testing::TempDir() + "/tadds_angvib_" + std::to_string(::getpid()) + (declared ? "_d" : "_u");
  const std::string mode = "{frequency_hz: 8.0, damping: 0.1, sigma_arcmin: 2}";
  write_rigid_installation(base + "_inst.yaml", declared ? "vibration: {angular: [" + mode + "]}" : "");
  std::ofstream(base + ".yaml") << "name: cell\ninstallation: " << base << "_inst.yaml\n"
                                << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                                << "    structure: {model: rigid, vibration: {angular: [" << mode
                                << "], linear: []}}\n";
  sim::Scenario sc = sim::load_scenario(base + ".yaml");
  std::remove((base + ".yaml").c_str());
  std::remove((base + "_inst.yaml").c_str());
  return sc;
}

void expect_honest(const Cell& cell, std::size_t v) {
  const std::size_t end = cell.r.runs[v][0].t_s.size() - 1;
  const AxisStats bg = stats_at(cell.r, v, Quantity::kGyroBias, index_at(cell.r, 10.0));
  const AxisStats zs = stats_at(cell.r, v, Quantity::kZetaStat, end);
  for (int a = 0; a < 3; ++a) {  // 6 runs: an RMS within about ±30 % (1σ)
    EXPECT_LT(bg.rms[a] / bg.sigma[a], 1.8) << cell.r.config.variants[v].name << " gyro bias at 10 s, axis " << a;
    EXPECT_LT(zs.rms[a] / zs.sigma[a], 1.8) << cell.r.config.variants[v].name << " ζ_stat at the end, axis " << a;
  }
}

}  // namespace

TEST(MatchNoise, TheVibrationAtTheStartIsInTheInitialAttitudeUncertainty) {
  // The SIMU's initial attitude takes the vibration angle of t0 with it, an error of no state.
  // Without it in P0 (before): gyro bias RMS/σ 3.8–5.2 at 10 s, ζ_stat 2.2–3.6 at 90 s (10 runs),
  // with the mode declared in the installation (R right from t0).
  expect_honest(run_cell(angular_motion_cell(true), {"vatt"}), 0);
}

TEST(MatchNoise, MeasuredPutsTheVibrationAtTheStartIntoTheInitialUncertaintyToo) {
  // The installation states no vibration; the meter finds it and adds it, propagated from t0.
  expect_honest(run_cell(angular_motion_cell(false), {"vatt+match_noise=measured"}), 0);
}

namespace {

/// The rigid wing with an angular motion mode at the attitude-matching rate (20 Hz, damping 0.05,
/// `sigma_arcmin` per axis), undeclared by the installation.
/// A rigid-wing cell of the map's installation (which states no vibration) whose SIMU vibrates as
/// `vibration` (the scenario's structure.vibration, YAML flow style).
sim::Scenario rigid_motion_cell(const std::string& name, const std::string& vibration) {
  const std::string base = ::testing::TempDir() + "/tadds_" + name + "_" + std::to_string(::getpid());
  std::ofstream(base + ".yaml") << "name: cell\ninstallation: " << TADDS_SOURCE_DIR
                                << "/examples/aircraft/paper_pylon_rigid.yaml\n"
                                << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                                << "    structure: {model: rigid, vibration: " << vibration << "}\n";
  sim::Scenario sc = sim::load_scenario(base + ".yaml");
  std::remove((base + ".yaml").c_str());
  return sc;
}

sim::Scenario match_rate_motion_cell(double sigma_arcmin) {
  return rigid_motion_cell("alias", "{angular: [{frequency_hz: 20.0, damping: 0.05, sigma_arcmin: " +
                                        std::to_string(sigma_arcmin) + "}], linear: []}");
}

}  // namespace

TEST(MatchNoise, TheIntervalMeanMatchDoesNotAliasAVibrationAtTheMatchRate) {
  // Sampled at 20 Hz, a 20 Hz mode's angle is nearly the same at every match instant: a slowly
  // wandering bias that white R cannot describe, so the point match is overconfident in ζ_stat
  // however R is measured. The interval's mean has its zeros at 20 Hz and its multiples.
  const Cell cell = run_cell(match_rate_motion_cell(2.0),
                             {"vatt+match_noise=measured", "vatt+match_noise=measured+att_match=mean"}, 16);
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  const AxisStats point = stats_at(cell.r, 0, Quantity::kZetaStat, end);
  const AxisStats mean = stats_at(cell.r, 1, Quantity::kZetaStat, end);
  double worst_point = 0.0, worst_mean = 0.0;
  for (int a = 0; a < 3; ++a) {
    worst_point = std::max(worst_point, point.rms[a] / point.sigma[a]);
    worst_mean = std::max(worst_mean, mean.rms[a] / mean.sigma[a]);
    std::printf("axis %d: point RMS %.3f' sigma %.3f'   mean RMS %.3f' sigma %.3f'\n", a,
                point.rms[a] / units::arcmin(1), point.sigma[a] / units::arcmin(1), mean.rms[a] / units::arcmin(1),
                mean.sigma[a] / units::arcmin(1));
  }
  // 16 runs: an RMS within about ±18 % (1σ)
  EXPECT_GT(worst_point, 1.5);
  EXPECT_LT(worst_mean, 1.4);
  EXPECT_LT(mean.rms.norm(), 0.6 * point.rms.norm());  // and more accurate
}

namespace {

/// The regime map's rigid-wing cell "motion inside, 10×" (scripts/regime-map.py: angular 8 Hz,
/// ξ = 0.1, 2′; linear 4 Hz, ξ = 0.1, 200 mg); `declared`: both modes stated in the installation
/// (else it states none, as on the map).
sim::Scenario motion_inside_cell(bool declared) {
  const std::string base =
      ::testing::TempDir() + "/tadds_vibstates_" + std::to_string(::getpid()) + (declared ? "_d" : "_u");
  const std::string vib =
      "vibration: {angular: [{frequency_hz: 8.0, damping: 0.1, sigma_arcmin: 2}], linear: [{frequency_hz: 4.0, "
      "damping: 0.1, sigma_mg: 200}]}";
  write_rigid_installation(base + "_inst.yaml", declared ? vib : "");
  std::ofstream(base + ".yaml") << "name: cell\ninstallation: " << base << "_inst.yaml\n"
                                << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                                << "    structure: {model: rigid, " << vib << "}\n";
  sim::Scenario sc = sim::load_scenario(base + ".yaml");
  std::remove((base + ".yaml").c_str());
  std::remove((base + "_inst.yaml").c_str());
  return sc;
}

/// Variant 1 (the mode as states) against variant 0 (white R) at the end: ζ_stat and φ within
/// [0.7, 1.4] per axis and no more than 5 % worse on any axis.
void expect_states_honest_and_no_worse(const Cell& cell) {
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  for (Quantity q : {Quantity::kZetaStat, Quantity::kPhi}) {
    const AxisStats white = stats_at(cell.r, 0, q, end);
    const AxisStats states = stats_at(cell.r, 1, q, end);
    for (int a = 0; a < 3; ++a) {  // 30 runs: an RMS within about ±13 % (1σ)
      EXPECT_GT(states.rms[a] / states.sigma[a], 0.7) << static_cast<int>(q) << " axis " << a;
      EXPECT_LT(states.rms[a] / states.sigma[a], 1.4) << static_cast<int>(q) << " axis " << a;
      EXPECT_LT(states.rms[a], 1.05 * white.rms[a]) << static_cast<int>(q) << " axis " << a;
    }
  }
}

}  // namespace

TEST(VibrationStates, AResonanceCarriedAsStatesGivesTheBoresightAnHonestSigma) {
  // As white attitude-match noise the 8 Hz mode's samples at 20 Hz look more independent than they
  // are, and the slow states' σ comes out too large (ζ_stat RMS/σ 0.52–0.93 at 90 s, 30 runs);
  // carried as the ζ_flex block's resonance the boresight's and φ's σ are within the band, and
  // both are at least as accurate.
  const Cell cell = run_cell(motion_inside_cell(true), {"vatt30", "vatt30+vibration_states=on"}, 30);
  expect_states_honest_and_no_worse(cell);
}

TEST(VibrationStates, AModeTheInstallationDoesNotStateIsReadOffTheDataAndCarriedAsStates) {
  // The same cell, the installation silent on vibration: the meter finds the 8 Hz mode on each
  // axis (VibrationMeter::angular_modes) and the ζ_flex block becomes it. Measured white R
  // (match_noise: measured alone) leaves ζ_stat conservative here (RMS/σ 0.6–0.9 at 90 s).
  const Cell cell =
      run_cell(motion_inside_cell(false),
               {"vatt30+match_noise=measured", "vatt30+match_noise=measured+vibration_states=measured"}, 30);
  expect_states_honest_and_no_worse(cell);
}

TEST(VibrationStates, AResonanceOfTheOutputsIsTrackedAsPartOfTheAttitudeError) {
  // Band noise 16–24 Hz on the gyros (5×, no motion): the attitude match sees it as it would a
  // mounting oscillation. Declared a disturbance of the outputs, the tracked oscillation is taken
  // out of the reported attitude and its σ is φ's: φ is consistent and several times more
  // accurate than with white R (there RMS/σ 3.2–6.8 at 90 s), and ζ_stat is no worse in norm (one
  // axis 12 % worse, another better).
  const Cell cell = run_cell(
      sensor_cell(true, 5.0),
      {"vatt30+match_noise=measured", "vatt30+match_noise=measured+vibration_states=measured+vibration_source=sensor"},
      30);
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  const AxisStats white_phi = stats_at(cell.r, 0, Quantity::kPhi, end);
  for (Quantity q : {Quantity::kZetaStat, Quantity::kPhi, Quantity::kZeta}) {
    const AxisStats white = stats_at(cell.r, 0, q, end);
    const AxisStats states = stats_at(cell.r, 1, q, end);
    for (int a = 0; a < 3; ++a) {  // 30 runs: an RMS within about ±13 % (1σ)
      EXPECT_GT(states.rms[a] / states.sigma[a], 0.7) << static_cast<int>(q) << " axis " << a;
      EXPECT_LT(states.rms[a] / states.sigma[a], 1.4) << static_cast<int>(q) << " axis " << a;
    }
    EXPECT_LT(states.rms.norm(), 1.05 * white.rms.norm()) << static_cast<int>(q);
  }
  EXPECT_LT(stats_at(cell.r, 1, Quantity::kPhi, end).rms.norm(), 0.5 * white_phi.rms.norm());
}

TEST(AttMatchAuto, EveryMinsSolutionWhereTheVibrationFoldsAboutTheMatchRateAndTheMatchRateWhereItIsSampled) {
  // `att_match: auto` on the flexing wing (its flexure in the ζ_flex block, so no vibration
  // states): band noise on the gyros at 16–24 Hz folds about the 20 Hz point match to near zero
  // frequency, where it looks like the flexure — at 10× the point match's total ζ is 2× V&ATT's
  // error and overconfident (the map: RMS/σ 1.07–1.53). The meter's mean-to-point variance ratio
  // (a tone: sinc²(f/20 Hz)) is under sinc²(½), so auto matches on every MINS solution, where
  // that band is sampled: its estimates are those of a point match at 100 Hz, consistent and
  // twice as accurate. At 6.4–9.6 Hz (sampled at 20 Hz: ratio ≈ 0.57) it keeps the 20 Hz match.
  const std::string v = "vatt30+match_noise=measured+vibration_source=sensor+att_match=";
  const Cell folded =
      run_cell(sensor_cell(true, 10.0, true, 2.0), {v + "auto", v + "point", v + "point+att_rate_hz=100"}, 30);
  const Cell sampled = run_cell(sensor_cell(false, 10.0, true, 2.0), {v + "auto", v + "point"}, 4);
  for (std::size_t i = 0; i < 30; ++i) {
    const pipeline::AlignmentEstimate &a = folded.r.runs[0][i].final_estimate, &b = folded.r.runs[2][i].final_estimate;
    EXPECT_EQ(a.stamp_ns, b.stamp_ns) << i;
    EXPECT_NEAR((a.zeta_rad - b.zeta_rad).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((a.zeta_sigma_rad - b.zeta_sigma_rad).norm(), 0.0, 1e-12) << i;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const pipeline::AlignmentEstimate &a = sampled.r.runs[0][i].final_estimate,
                                      &b = sampled.r.runs[1][i].final_estimate;
    EXPECT_NEAR((a.zeta_rad - b.zeta_rad).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((a.zeta_sigma_rad - b.zeta_sigma_rad).norm(), 0.0, 1e-12) << i;
  }
  const std::size_t at90 = index_at(folded.r, 0, 90.0);
  const AxisStats autom = stats_at(folded.r, 0, Quantity::kZeta, at90),
                  point = stats_at(folded.r, 1, Quantity::kZeta, at90);
  EXPECT_LT(autom.rms.norm(), 0.7 * point.rms.norm());  // the map: 0.91′ against 1.78′
  for (int a = 0; a < 3; ++a) {  // 30 runs: an RMS within about ±13 % (1σ); the map 0.78–1.03
    EXPECT_GT(autom.rms[a] / autom.sigma[a], 0.7) << a;
    EXPECT_LT(autom.rms[a] / autom.sigma[a], 1.4) << a;
  }
}

TEST(VibrationAtTheOutputs, AFlatBandOnARigidMountStaysConsistentAtTwentyTimes) {
  // Band noise 6.4–9.6 Hz on all three gyros at 20× (4′ of angle each) and 3.2–4.8 Hz on the
  // accelerometers, with a 1° boresight: the tracked oscillation composes with the boresight next
  // to φ (AttitudeMatch::flex_is_output_rotation), and the random walk the integration makes of
  // it (coning, VibrationMeter::coning_psd_rad2ps) joins the gyro noise. Without either, the same
  // cell read RMS/σ 1.5–1.9 at 90 s on every axis of ζ_stat and φ.
  const Cell cell = run_cell(sensor_cell(false, 20.0),
                             {"vatt30+match_noise=measured+vibration_states=measured+vibration_source=sensor"}, 30);
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  for (Quantity q : {Quantity::kZetaStat, Quantity::kPhi}) {
    const AxisStats st = stats_at(cell.r, 0, q, end);
    for (int a = 0; a < 3; ++a) {  // 30 runs: an RMS within about ±13 % (1σ)
      EXPECT_GT(st.rms[a] / st.sigma[a], 0.7) << static_cast<int>(q) << " axis " << a;
      EXPECT_LT(st.rms[a] / st.sigma[a], 1.4) << static_cast<int>(q) << " axis " << a;
    }
  }
}

TEST(VibrationAtTheOutputs, AFlatBandInsideTheEdgesIsHonestAtThirtySecondsMatchedOnEveryMinsSolution) {
  // The same band at 10× (2′ of angle per gyro), the MINS attitude with the 2″ of noise R assumes:
  // read as one band-pass resonance, the two-state model has to predict the band between attitude
  // matches; at 20 Hz (2.5 samples a cycle) it does so poorly enough that ζ_stat's σ at 30 s is
  // 1.5× its error on y (RMS/σ 0.60–0.65); matched on every MINS solution (100 Hz) the boresight
  // and φ are honest, and more accurate.
  const std::string v = "vatt30+match_noise=measured+vibration_states=measured+vibration_source=sensor";
  const Cell cell = run_cell(sensor_cell(false, 10.0, false, 2.0), {v, v + "+att_rate_hz=100"}, 30);
  const std::vector<double>& t = cell.r.runs[0][0].t_s;
  const std::size_t at30 = static_cast<std::size_t>(
      std::find_if(t.begin(), t.end(), [](double x) { return std::abs(x - 30.0) < 1e-6; }) - t.begin());
  ASSERT_LT(at30, t.size()) << "no estimate at 30 s";
  const std::size_t end = t.size() - 1;
  for (std::size_t k : {at30, end}) {
    for (Quantity q : {Quantity::kZetaStat, Quantity::kPhi}) {
      const AxisStats sparse = stats_at(cell.r, 0, q, k);
      const AxisStats dense = stats_at(cell.r, 1, q, k);
      for (int a = 0; a < 3; ++a) {  // 30 runs: an RMS within about ±13 % (1σ)
        EXPECT_GT(dense.rms[a] / dense.sigma[a], 0.7) << static_cast<int>(q) << " axis " << a << " at " << k;
        EXPECT_LT(dense.rms[a] / dense.sigma[a], 1.4) << static_cast<int>(q) << " axis " << a << " at " << k;
      }
      EXPECT_LT(dense.rms.norm(), sparse.rms.norm()) << static_cast<int>(q) << " at " << k;
    }
  }
}

TEST(VibrationStates, AnUntrackedDisturbanceOfTheOutputsIsCountedInTheAttitudeSigma) {
  // The flexing wing (its ζ_flex block is the flexure), the same 5× band noise: stated as a
  // disturbance of the outputs, the meter's measured excess joins φ's σ (white R: RMS/σ 1.75–2.35
  // at 90 s), and what the integration rectifies of it joins the gyro's noise, which moves the
  // estimates a little.
  const Cell cell = run_cell(sensor_cell(true, 5.0, true),
                             {"vatt30+match_noise=measured+att_match=mean",
                              "vatt30+match_noise=measured+att_match=mean+vibration_source=sensor"},
                             30);
  const std::size_t end = cell.r.runs[0][0].t_s.size() - 1;
  const AxisStats white = stats_at(cell.r, 0, Quantity::kPhi, end);
  const AxisStats sensor = stats_at(cell.r, 1, Quantity::kPhi, end);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(white.rms[a] / white.sigma[a], 1.4) << "axis " << a;
    EXPECT_GT(sensor.rms[a] / sensor.sigma[a], 0.7) << "axis " << a;
    EXPECT_LT(sensor.rms[a] / sensor.sigma[a], 1.4) << "axis " << a;
    EXPECT_LT(sensor.rms[a], 1.1 * white.rms[a]) << "axis " << a;
  }
}

TEST(VibrationStates, RefusedWhereTheBlockIsTheFlexureOrNoModeIsStated) {
  config::StationSpec st = motion_inside_cell(true).installation.stations.front();
  st.filter.model = "vatt30";
  st.filter.vibration_states = config::VibrationStates::kOn;
  EXPECT_NO_THROW(config::check_vibration_states(st));
  const auto refused = [](config::StationSpec s, const std::string& why) {
    try {
      config::check_vibration_states(s);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  config::StationSpec v = st;
  v.filter.model = "vatt";
  refused(v, "vatt24, vatt30");
  config::StationSpec f = st;
  f.flexure.angular_sigma_rad = core::Vec3::Constant(1e-3);
  refused(f, "a rigid structure");
  config::StationSpec n = st;
  n.vibration.angular.clear();
  refused(n, "an angular mode");
  config::StationSpec meas = n;  // measured: no declared mode needed, the meter is
  meas.filter.vibration_states = config::VibrationStates::kMeasured;
  refused(meas, "match_noise: measured");
  meas.filter.match_noise_measured = true;
  EXPECT_NO_THROW(config::check_vibration_states(meas));
  config::StationSpec src = st;  // the source describes a mode carried as states, or a measured one
  src.filter.vibration_states = config::VibrationStates::kOff;
  src.filter.match_noise_measured = false;
  src.filter.vibration_source = config::VibrationSource::kSensor;
  refused(src, "vibration_source: sensor needs vibration_states");
  config::StationSpec m = st;
  m.filter.att_match = config::AttMatch::kMean;
  refused(m, "att_match: point");
  m.filter.att_match = config::AttMatch::kAuto;  // a mode in states wants every MINS solution, not a choice
  refused(m, "att_match: point");
}

TEST(DenoiseRestore, TheMotionDenoisingRemovesIsGivenBackToTheReportedAttitude) {
  // A 20 Hz mode of the SIMU's mounting, 0.5′ (the map's rigid "motion above" at 5×): the cascade
  // takes it out of the increments, so the denoised attitude lacks the SIMU's real vibration.
  // Stated as motion, what it removed is given back to the reported attitude (and to the total
  // mounting, whose ζ_flex block is the vibration): φ and ζ are no worse than on raw data (10
  // runs at 90 s: 0.10′ against 0.22′; denoised without the restore 0.76′), and the boresight
  // keeps denoising's gain — the filter is the same one but for the coning between the kept and
  // the removed motion, which its increments now carry (core::split_coning).
  const std::string base = "vatt30+match_noise=measured+vibration_states=measured";
  const Cell cell = run_cell(match_rate_motion_cell(0.5),
                             {base, base + "+denoise=on", base + "+vibration_source=motion+denoise=on"}, 10);
  const std::size_t end = index_at(cell.r, 90.0);
  for (Quantity q : {Quantity::kPhi, Quantity::kZeta}) {
    const double off = stats_at(cell.r, 0, q, end).rms.norm(), on = stats_at(cell.r, 1, q, end).rms.norm(),
                 restored = stats_at(cell.r, 2, q, end).rms.norm();
    std::printf("quantity %d: off %.3f' on %.3f' restored %.3f'\n", static_cast<int>(q), off / units::arcmin(1),
                on / units::arcmin(1), restored / units::arcmin(1));
    EXPECT_GT(on, 1.5 * off) << static_cast<int>(q);  // what denoising costs without the restore
    EXPECT_LT(restored, 1.05 * off) << static_cast<int>(q);
  }
  EXPECT_LT(cell.rms_zeta_stat(1), 0.7 * cell.rms_zeta_stat(0));
  EXPECT_LT(cell.rms_zeta_stat(2), 1.02 * cell.rms_zeta_stat(1));
  for (std::size_t i = 0; i < 10; ++i) {
    const pipeline::AlignmentEstimate &on = cell.r.runs[1][i].final_estimate,
                                      &restored = cell.r.runs[2][i].final_estimate;
    // a 20 Hz mode lies wholly above the edges: the kept motion has no vibration to cone with
    EXPECT_LT((restored.zeta_stat_rad - on.zeta_stat_rad).norm(), units::arcmin(0.02)) << i;
    EXPECT_LT((restored.zeta_stat_sigma_rad - on.zeta_stat_sigma_rad).norm(), 0.01 * on.zeta_stat_sigma_rad.norm())
        << i;
    EXPECT_GT((restored.q_bn.coeffs() - on.q_bn.coeffs()).norm(), 0.0) << i;
  }
}

TEST(DenoiseRestore, AResonanceAcrossTheEdgeCostsNoAccuracyOnceTheKeptMotionConesWithTheRemoved) {
  // The map's rigid "motion inside" cell at 20× (8 Hz, ξ = 0.1, 4′; 4 Hz, 400 mg): the cascade
  // keeps most of the mode and takes its upper part, so the kept and the removed motion cone with
  // each other. Without that term in the filter's increments denoising was 6–7 % worse than raw
  // data at 90 s on these seeds (1.06–1.08 over seeds 31–130); with it, no worse.
  MonteCarloConfig c;
  c.scenario = rigid_motion_cell("restore_cone",
                                 "{angular: [{frequency_hz: 8.0, damping: 0.1, sigma_arcmin: 4}], linear: "
                                 "[{frequency_hz: 4.0, damping: 0.1, sigma_mg: 400}]}");
  c.runs = 30;
  c.first_seed = 31;
  const std::string best = "vatt30+match_noise=measured+vibration_states=measured+vibration_source=motion";
  c.variants = {variant_spec(best), variant_spec(best + "+denoise=on")};
  const MonteCarloResult r = run_monte_carlo(c);
  const std::size_t at = index_at(r, 90.0);
  for (Quantity q : {Quantity::kPhi, Quantity::kZetaStat}) {
    const double off = stats_at(r, 0, q, at).rms.norm(), on = stats_at(r, 1, q, at).rms.norm();
    std::printf("quantity %d at 90 s: off %.3f' on %.3f' (on / off %.3f)\n", static_cast<int>(q),
                off / units::arcmin(1), on / units::arcmin(1), on / off);
    EXPECT_LT(on, 1.03 * off) << static_cast<int>(q);
  }
}

TEST(DenoiseRestore, WithoutVibrationTheRestoreIsTheSensorNoiseTheCascadeRemoved) {
  // No vibration: what the cascade removes is sensor noise (all of it above its edges, and what
  // its thresholds take below them); given back, high-passed (0.5 s), it is the raw data's noise
  // again — a few thousandths of an arcminute, nothing that grows: no drift through the turns.
  const std::string base = ::testing::TempDir() + "/tadds_restore_still_" + std::to_string(::getpid());
  write_rigid_installation(base + "_inst.yaml", "");
  std::ofstream(base + ".yaml") << "name: cell\ninstallation: " << base << "_inst.yaml\n"
                                << "truth:\n  - sensor_id: 1\n    misalignment_deg: [0.5, 1.0, 1.0]\n"
                                << "    structure: {model: rigid, vibration: {angular: [], linear: []}}\n";
  const sim::Scenario sc = sim::load_scenario(base + ".yaml");
  std::remove((base + ".yaml").c_str());
  std::remove((base + "_inst.yaml").c_str());
  const Cell cell = run_cell(sc, {"vatt30+denoise=on", "vatt30+vibration_source=motion+denoise=on"}, 4);
  double worst = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const RunSeries &on = cell.r.runs[0][i], &restored = cell.r.runs[1][i];
    ASSERT_EQ(on.t_s.size(), restored.t_s.size());
    for (std::size_t k = 0; k < on.t_s.size(); ++k) {
      const double d = (restored.phi_err[k] - on.phi_err[k]).norm();
      worst = std::max(worst, d);
      sum2 += d * d;
      ++n;
    }
  }
  const std::size_t at = index_at(cell.r, 90.0);
  const double phi_on = stats_at(cell.r, 0, Quantity::kPhi, at).rms.norm(),
               phi_restored = stats_at(cell.r, 1, Quantity::kPhi, at).rms.norm();
  std::printf("attitude change: rms %.4f', largest %.4f'; phi at 90 s %.4f' -> %.4f'\n",
              std::sqrt(sum2 / static_cast<double>(n)) / units::arcmin(1), worst / units::arcmin(1),
              phi_on / units::arcmin(1), phi_restored / units::arcmin(1));
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(n)), units::arcmin(0.01));
  EXPECT_LT(worst, units::arcmin(0.03));
  EXPECT_LT(phi_restored, 1.1 * phi_on);
}
