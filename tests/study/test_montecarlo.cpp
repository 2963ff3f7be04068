// The Monte Carlo study: consistency with the true model (NEES, whiteness), the paper's
// convergence claims without flexure, the figures reached with flexure, determinism.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/study/montecarlo.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::study;
using units::arcmin;
using units::to_arcmin;

namespace {

/// A rigid mount, known as such: no flexure and no vibration in the truth and in the installation.
void no_flexure_no_vibration(sim::Scenario& sc) {
  for (auto& s : sc.simu) {
    s.flexure = config::FlexureSpec::none();
    s.vibration = {};
  }
  for (auto& s : sc.installation.stations) {
    s.flexure = config::FlexureSpec::none();
    s.vibration = {};
  }
}

/// The true model: every error source is one the filter models, with the statistics it assumes
/// (misalignment and lever-arm error drawn from the installation's tolerances, the filter's prior;
/// white MINS velocity and attitude noise of the accuracy the installation states, into R).
sim::Scenario true_model_scenario() {
  sim::Scenario sc = sim::default_scenario();
  no_flexure_no_vibration(sc);
  sc.simu[0] = sim::resolve_station(sc.installation.stations[0], nullptr);  // nothing fixed: all drawn
  sc.mins.errors.velocity_noise_mps = 0.01;
  sc.mins.errors.attitude_noise_rad = arcmin(0.5);
  sc.installation.mins.velocity_noise_mps = 0.01;
  sc.installation.mins.attitude_noise_rad = arcmin(0.5);
  return sc;
}

const MonteCarloResult& true_model_30() {
  static const MonteCarloResult r = [] {
    MonteCarloConfig c;
    c.scenario = true_model_scenario();
    c.runs = 30;
    c.variants = {variant_spec("v"), variant_spec("vatt")};
    c.record_innovations = true;
    return run_monte_carlo(c);
  }();
  return r;
}

/// The default scenario without flexure and vibration (the paper's initial misalignment).
const MonteCarloResult& no_flexure_10() {
  static const MonteCarloResult r = [] {
    MonteCarloConfig c;
    c.scenario = sim::default_scenario();
    no_flexure_no_vibration(c.scenario);
    c.runs = 10;
    c.variants = {variant_spec("v"), variant_spec("vatt")};
    return run_monte_carlo(c);
  }();
  return r;
}

/// The paper's conditions: default scenario (flexure σ = 3′, τ = 0.5 s; vibration), 10 runs.
const MonteCarloResult& default_10() {
  static const MonteCarloResult r = [] {
    MonteCarloConfig c;
    c.scenario = sim::default_scenario();
    c.runs = 10;
    c.variants = {variant_spec("v"), variant_spec("vatt"), variant_spec("vatt-wavelet")};
    return run_monte_carlo(c);
  }();
  return r;
}

double max_axis(const Eigen::Vector3d& v) {
  return v.cwiseAbs().maxCoeff();
}

}  // namespace

TEST(MonteCarlo, TrueModelNeesInsideThe95PercentBandAndWhiteInnovations) {
  const MonteCarloResult& r = true_model_30();
  ASSERT_EQ(r.runs[0].size(), 30u);
  for (std::size_t v = 0; v < 2; ++v) {
    const std::size_t n = r.runs[v][0].t_s.size();
    ASSERT_GT(n, 900u);
    std::size_t inside = 0;
    double mean = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const NeesStats s = nees_at(r, v, k);
      inside += s.mean >= s.lo && s.mean <= s.hi;
      mean += s.mean / static_cast<double>(n);
    }
    const double frac = static_cast<double>(inside) / static_cast<double>(n);
    const int dof = r.runs[v][0].nees_dof;
    // measured: V 91 % of the instants (mean 15.6 for 15 dof), V&ATT 97 % (18.0 for 18 dof)
    EXPECT_GE(frac, v == 0 ? 0.85 : 0.93) << r.config.variants[v].name;
    EXPECT_NEAR(mean / dof, 1.0, 0.08) << r.config.variants[v].name;
  }

  // Whiteness test: the innovations whitened by their predicted covariance, w = L⁻¹ν (S = L Lᵀ), pooled over
  // the runs after the first 5 s, have a normalised autocorrelation ρ(k) = Σ wᵢ·wᵢ₊ₖ / Σ |wᵢ|² at
  // lags 1..3 inside ±2.58/√(3M) (99 % under whiteness), and a mean NIS within 10 % of 3
  // (measured: |ρ| <= 0.004 against bounds of 0.028 (velocity) and 0.006 (attitude); NIS 2.93/3.00).
  for (std::size_t v = 0; v < 2; ++v) {
    for (auto kind : {pipeline::InnovationRecord::Kind::kVelocity, pipeline::InnovationRecord::Kind::kAttitude}) {
      double num[4] = {0, 0, 0, 0}, den = 0, nis = 0;
      std::size_t m = 0;
      for (const RunSeries& run : r.runs[v]) {
        std::vector<Eigen::Vector3d> w;
        for (const auto& rec : run.innovations) {
          if (rec.kind != kind || rec.stamp_ns < 5'000'000'000LL) continue;
          const Eigen::Matrix3d L = rec.S.llt().matrixL();
          w.push_back(L.triangularView<Eigen::Lower>().solve(rec.nu));
          nis += rec.nis;
        }
        for (std::size_t i = 0; i < w.size(); ++i) {
          den += w[i].squaredNorm();
          for (std::size_t k = 1; k <= 3; ++k) {
            if (i + k < w.size()) num[k] += w[i].dot(w[i + k]);
          }
        }
        m += w.size();
      }
      if (v == 0 && kind == pipeline::InnovationRecord::Kind::kAttitude) {
        EXPECT_EQ(m, 0u);  // V has no attitude match
        continue;
      }
      ASSERT_GT(m, 2000u);
      const double bound = 2.58 / std::sqrt(3.0 * static_cast<double>(m));
      for (int k = 1; k <= 3; ++k) EXPECT_LT(std::fabs(num[k] / den), bound) << v << " lag " << k;
      EXPECT_NEAR(nis / static_cast<double>(m), 3.0, 0.3);
    }
  }
}

TEST(MonteCarlo, WithoutFlexureVAttConvergesFasterThanV) {
  const MonteCarloResult& r = no_flexure_10();
  // roll and pitch within 10 s (measured RMS 0.66′ / 0.75′), heading within 10 s of the first
  // heading change at 10 s (0.06′ at 20 s)
  const AxisStats p10 = stats_at(r, 1, Quantity::kPhi, index_at(r, 10.0));
  EXPECT_LT(std::max(p10.rms.x(), p10.rms.y()), arcmin(1.0));
  EXPECT_GT(p10.rms.z(), arcmin(20.0));  // heading not observable before the turn
  const AxisStats p20 = stats_at(r, 1, Quantity::kPhi, index_at(r, 20.0));
  EXPECT_LT(p20.rms.z(), arcmin(0.2));
  EXPECT_LT(max_axis(p20.rms), arcmin(0.3));
  // V reaches 0.3-0.4′ at 20 s
  const AxisStats v20 = stats_at(r, 0, Quantity::kPhi, index_at(r, 20.0));
  EXPECT_GT(v20.rms.norm(), 2.0 * p20.rms.norm());
  // gyro drift at 30 s: V&ATT about half of V's on every axis
  const AxisStats gv = stats_at(r, 0, Quantity::kGyroBias, index_at(r, 30.0));
  const AxisStats ga = stats_at(r, 1, Quantity::kGyroBias, index_at(r, 30.0));
  for (int i = 0; i < 3; ++i) EXPECT_LT(ga.rms[i], 0.7 * gv.rms[i]) << i;
  // mounting at 90 s
  EXPECT_LT(max_axis(stats_at(r, 1, Quantity::kZeta, index_at(r, 90.0)).rms), arcmin(0.1));
}

TEST(MonteCarlo, WithFlexureFiguresReachedAndSigmaConsistent) {
  // The 30-run figures are in docs/results.md (V&ATT mounting ζ RMS at 90 s 0.31/0.41/0.30′, at
  // 30 s 0.37/0.45/0.60′; the SIMU attitude 0.23/0.29/0.24′ at 90 s); these 10 runs are bounded
  // with the margin of their larger sampling spread.
  const MonteCarloResult& r = default_10();
  const AxisStats z90 = stats_at(r, 1, Quantity::kZeta, index_at(r, 90.0));
  const AxisStats z30 = stats_at(r, 1, Quantity::kZeta, index_at(r, 30.0));
  const AxisStats p90 = stats_at(r, 1, Quantity::kPhi, index_at(r, 90.0));
  EXPECT_LT(max_axis(z90.rms), arcmin(0.5));
  EXPECT_LT(max_axis(z30.rms), arcmin(0.9));
  EXPECT_LT(max_axis(p90.rms), arcmin(0.45));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(z90.rms[i], 1.4 * z90.sigma[i]) << i;  // not overconfident
    EXPECT_LT(p90.rms[i], 1.4 * p90.sigma[i]) << i;
  }
  // the 18-state wavelet variant estimates the static part, not the flexure
  const AxisStats zs = stats_at(r, 2, Quantity::kZetaStat, index_at(r, 90.0));
  EXPECT_LT(max_axis(zs.rms), arcmin(0.6));
  EXPECT_GT(stats_at(r, 2, Quantity::kZeta, index_at(r, 90.0)).rms.minCoeff(), arcmin(1.5));
}

TEST(MonteCarlo, AccuracyTargetMetByTheWingModelWithFiveHertzVelocityMatching) {
  // The accuracy condition (examples/scenarios/accuracy_target.yaml), 30 runs, V&ATT with
  // both flexures as states (30 states) and velocity matching at 5 Hz (docs/results.md).
  // Measured: ζ RMS 0.28/0.24/0.39′ at 30 s and 0.18/0.19/0.19′ at 90 s; σ 0.25/0.26/0.42′ and
  // 0.19/0.24/0.20′. The target is ≤ 0.5′ and ≤ 0.3′; the bounds below are the measured
  // figures with a margin, and RMS/σ stays below 1.3 (the RMS of 30 runs has a ±13 % 1σ spread).
  MonteCarloConfig c;
  c.scenario = sim::load_scenario(std::string(TADDS_SOURCE_DIR) + "/examples/scenarios/accuracy_target.yaml");
  c.runs = 30;
  c.variants = {variant_spec("vatt30")};
  c.customize = [](pipeline::AlignerConfig& a) { a.vel_update_hz = 5.0; };
  const MonteCarloResult r = run_monte_carlo(c);
  const AxisStats z30 = stats_at(r, 0, Quantity::kZeta, index_at(r, 30.0));
  const AxisStats z90 = stats_at(r, 0, Quantity::kZeta, index_at(r, 90.0));
  EXPECT_LT(max_axis(z30.rms), arcmin(0.45));
  EXPECT_LT(max_axis(z90.rms), arcmin(0.25));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(z30.rms[i], 1.3 * z30.sigma[i]) << i;
    EXPECT_LT(z90.rms[i], 1.3 * z90.sigma[i]) << i;
  }
}

TEST(MonteCarlo, WarmStartFromAnEarlierFlightConvergesFasterToTheSameAccuracy) {
  // The same 10 aircraft and flights, cold (installation tolerances: 1° mounting, 2 cm lever arm)
  // and warm (each aircraft's calibration from an earlier flight, 1σ × 2).
  MonteCarloConfig c;
  c.scenario = sim::default_scenario();
  c.scenario.simu[0] = sim::resolve_station(c.scenario.installation.stations[0], nullptr);  // ζ_stat drawn
  c.runs = 10;
  c.variants = {variant_spec("vatt30")};
  c.settings = [](config::FilterSettings&) {};  // the installation's own filter settings
  const MonteCarloResult cold = run_monte_carlo(c);
  c.warm_start = true;
  const MonteCarloResult warm = run_monte_carlo(c);
  for (double t : {5.0, 10.0}) {
    const AxisStats a = stats_at(cold, 0, Quantity::kZetaStat, index_at(cold, t));
    const AxisStats b = stats_at(warm, 0, Quantity::kZetaStat, index_at(warm, t));
    EXPECT_LT(max_axis(b.rms), 0.5 * max_axis(a.rms)) << t;  // faster
    EXPECT_LT(max_axis(b.sigma), 0.5 * max_axis(a.sigma)) << t;
  }
  const AxisStats a = stats_at(cold, 0, Quantity::kZetaStat, index_at(cold, 90.0));
  const AxisStats b = stats_at(warm, 0, Quantity::kZetaStat, index_at(warm, 90.0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(b.rms[i], 1.15 * a.rms[i]) << i;   // at least as accurate (10 runs: RMS ±22 % 1σ)
    EXPECT_LT(b.rms[i], 1.4 * b.sigma[i]) << i;  // and honest
  }
  EXPECT_TRUE(warm.runs[0][0].final_estimate.health & pipeline::kHealthWarmStart);
  EXPECT_FALSE(cold.runs[0][0].final_estimate.health & pipeline::kHealthWarmStart);
}

TEST(MonteCarlo, SameSeedsSameNumbersWhateverTheThreadCount) {
  MonteCarloConfig c;
  c.scenario = sim::default_scenario();
  c.scenario.flight.segments.resize(2);  // 43 s
  c.runs = 3;
  c.variants = {variant_spec("vatt"), variant_spec("vatt-wavelet")};
  c.threads = 1;
  const MonteCarloResult a = run_monte_carlo(c);
  c.threads = 3;
  const MonteCarloResult b = run_monte_carlo(c);
  for (std::size_t v = 0; v < 2; ++v) {
    for (std::size_t i = 0; i < 3; ++i) {
      const RunSeries &x = a.runs[v][i], &y = b.runs[v][i];
      ASSERT_EQ(x.t_s, y.t_s);
      EXPECT_EQ(x.phi_err, y.phi_err);
      EXPECT_EQ(x.zeta_err, y.zeta_err);
      EXPECT_EQ(x.gyro_sig, y.gyro_sig);
      EXPECT_EQ(x.nees, y.nees);
      EXPECT_EQ(x.final_estimate.q_ab.coeffs(), y.final_estimate.q_ab.coeffs());
    }
  }
  // and different seeds give different numbers
  EXPECT_NE(a.runs[0][0].phi_err.back(), a.runs[0][1].phi_err.back());
}

TEST(MonteCarlo, BadConfigurationIsAnError) {
  MonteCarloConfig c;
  c.scenario = sim::default_scenario();
  EXPECT_THROW(run_monte_carlo(c), Error);  // no variants
  c.variants = {variant_spec("vatt")};
  c.station = 2;
  EXPECT_THROW(run_monte_carlo(c), Error);
  EXPECT_THROW(variant_spec("vat"), Error);
  // MODEL+denoise=off|on|auto: the model and the denoising apart, the whole name the label
  const VariantSpec v = variant_spec("vatt+denoise=auto");
  EXPECT_EQ(v.model, "vatt");
  EXPECT_EQ(v.name, "vatt+denoise=auto");
  EXPECT_EQ(v.denoise, config::DenoiseSetting::kAuto);
  EXPECT_FALSE(variant_spec("vatt-wavelet").denoise);
  EXPECT_THROW(variant_spec("vatt+denoise=maybe"), Error);
  EXPECT_THROW(variant_spec("vatt+fast"), Error);
  EXPECT_THROW(variant_spec("vat+denoise=on"), Error);
  const VariantSpec m = variant_spec("vatt30+denoise=on+match_noise=measured");
  EXPECT_EQ(m.model, "vatt30");
  EXPECT_EQ(m.denoise, config::DenoiseSetting::kOn);
  EXPECT_EQ(m.match_noise_measured, true);
  EXPECT_THROW(variant_spec("vatt+match_noise=guessed"), Error);
  EXPECT_FALSE(m.att_match.has_value());
  EXPECT_EQ(variant_spec("vatt+att_match=mean").att_match, config::AttMatch::kMean);
  EXPECT_EQ(variant_spec("vatt+att_match=point").att_match, config::AttMatch::kPoint);
  EXPECT_EQ(variant_spec("vatt+att_match=auto").att_match, config::AttMatch::kAuto);
  EXPECT_NE(tadds::test::error_of([] { variant_spec("vatt+att_match=average"); }).find("+att_match=point|mean|auto"),
            std::string::npos);
  // +att_rate_hz=HZ: the variant's own attitude-match rate, over the study's
  EXPECT_FALSE(m.att_rate_hz.has_value());
  EXPECT_EQ(variant_spec("vatt30+att_rate_hz=100").att_rate_hz, 100.0);
  for (const char* bad : {"vatt+att_rate_hz=0", "vatt+att_rate_hz=-5", "vatt+att_rate_hz=fast",
                          "vatt+att_rate_hz=", "vatt+att_rate_hz=20x", "vatt+att_rate_hz=nan"})
    EXPECT_NE(tadds::test::error_of([bad] { variant_spec(bad); }).find("att_rate_hz"), std::string::npos) << bad;
  // a variant's settings are checked against the station as the installation file's are: the
  // default scenario's SIMU runs at 200 Hz
  c.station = 0;
  c.runs = 1;
  c.variants = {variant_spec("vatt"), variant_spec("vatt30+att_rate_hz=400")};
  const std::string e = tadds::test::error_of([&] { run_monte_carlo(c); });
  EXPECT_NE(e.find("variant 'vatt30+att_rate_hz=400'"), std::string::npos) << e;
  EXPECT_NE(e.find("filter.att_rate_hz = 400 must be in [0, 200]"), std::string::npos) << e;
  c.variants = {variant_spec("vatt+vibration_states=measured")};
  EXPECT_NE(tadds::test::error_of([&] { run_monte_carlo(c); }).find("vibration_states"), std::string::npos);
}
