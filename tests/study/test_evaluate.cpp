// study::evaluate and `tadds evaluate` against errors computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/study/evaluate.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::study;
using core::Vec3;

namespace {

const double am = units::kArcminToRad;

sim::SimuTruthSample truth_at(double t_s) {
  sim::SimuTruthSample s;
  s.stamp_ns = core::s_to_ns(t_s);
  s.zeta_stat_rad = Vec3(1, 2, 3) * am;
  s.zeta_flex_rad = Vec3(0.5, 0, 0) * am;
  s.gyro_bias_radps = Vec3(1, 0, 0) * units::kDegPerHour_radps;
  return s;
}

pipeline::AlignmentEstimate state_at(double t_s, const Vec3& zeta_arcmin, double yaw_arcmin) {
  pipeline::AlignmentEstimate e;
  e.stamp_ns = core::s_to_ns(t_s);
  e.zeta_rad = zeta_arcmin * am;
  e.zeta_sigma_rad = Vec3::Constant(0.2 * am);
  e.zeta_stat_rad = Vec3(1, 2, 3) * am;
  e.zeta_stat_sigma_rad = Vec3::Constant(0.1 * am);
  e.q_bn = core::Quat(Eigen::AngleAxisd(yaw_arcmin * am, Vec3::UnitZ()));
  e.phi_sigma_rad = Vec3::Constant(1.0 * am);
  e.gyro_bias_sigma_b_radps = Vec3::Constant(0.5 * units::kDegPerHour_radps);
  return e;
}

const EvalRow& row_of(const std::vector<EvalRow>& rows, Scored q, double t) {
  for (const auto& r : rows)
    if (r.quantity == q && r.t_s == t) return r;
  throw Error("no row");
}

}  // namespace

TEST(Evaluate, ErrorsRmsSigmaAndNeesAsComputedByHand) {
  // two runs; at t = 10 s the total zeta truth is (1.5, 2, 3)', the estimates (1.4, 2, 3)' and (1.8, 2, 3)'
  EvalRun a{"a", {state_at(9.9, {9, 9, 9}, 0), state_at(10.0, {1.4, 2, 3}, 2.0)}, {truth_at(9.9), truth_at(10.0)}};
  EvalRun b{"b", {state_at(10.0, {1.8, 2, 3}, -1.0)}, {truth_at(10.0)}};
  const auto rows = evaluate({a, b}, {10.0});
  ASSERT_EQ(rows.size(), std::size(kAllScored));
  const EvalRow& z = row_of(rows, Scored::kZeta, 10.0);
  EXPECT_EQ(z.runs, 2);
  // errors (truth − estimate) in x: +0.1', −0.3' -> mean −0.1', RMS √((0.01 + 0.09)/2) = √0.05'
  EXPECT_NEAR(z.mean.x() / am, -0.1, 1e-12);
  EXPECT_NEAR(z.rms.x() / am, std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(z.sigma_rms.x() / am, 0.2, 1e-12);
  EXPECT_NEAR(z.rms_over_sigma.x(), std::sqrt(0.05) / 0.2, 1e-12);
  EXPECT_NEAR(z.rms.y(), 0.0, 1e-15);
  // NEES: ((0.1/0.2)² + (0.3/0.2)²) / 2 = (0.25 + 2.25) / 2
  EXPECT_NEAR(z.nees_mean, 1.25, 1e-12);
  // ζ_stat is scored against the static part alone: no error
  EXPECT_NEAR(row_of(rows, Scored::kZetaStat, 10.0).rms.norm(), 0.0, 1e-15);
  // φ: the estimate turned by +2' and −1' about z from the truth: errors −2' and +1' in z
  const EvalRow& phi = row_of(rows, Scored::kPhi, 10.0);
  EXPECT_NEAR(phi.mean.z() / am, -0.5, 1e-9);
  EXPECT_NEAR(phi.rms.z() / am, std::sqrt(2.5), 1e-9);
  EXPECT_NEAR(phi.rms.x(), 0.0, 1e-15);
  // a bias the filter did not estimate: the whole truth is the error
  EXPECT_NEAR(row_of(rows, Scored::kGyroBias, 10.0).mean.x() / units::kDegPerHour_radps, 1.0, 1e-12);
}

TEST(Evaluate, ARunWhoseZetaCarriesTheVibrationIsScoredAgainstTheInstantaneousMounting) {
  // the truth's vibration angle (0.3, 0, −0.2)': with zeta_with_vibration the total ζ's truth is
  // (1.8, 2, 2.8)', so the estimate (1.8, 2, 3)' errs by −0.2' in z only; without, by −0.3' in x
  sim::SimuTruthSample tr = truth_at(10.0);
  tr.zeta_vib_rad = Vec3(0.3, 0, -0.2) * am;
  EvalRun v{"v", {state_at(10.0, {1.8, 2, 3}, 0)}, {tr}};
  v.zeta_with_vibration = true;
  const EvalRow& with = row_of(evaluate({v}, {10.0}), Scored::kZeta, 10.0);
  EXPECT_NEAR(with.mean.x() / am, 0.0, 1e-12);
  EXPECT_NEAR(with.mean.z() / am, -0.2, 1e-12);
  v.zeta_with_vibration = false;
  const EvalRow& without = row_of(evaluate({v}, {10.0}), Scored::kZeta, 10.0);
  EXPECT_NEAR(without.mean.x() / am, -0.3, 1e-12);
  EXPECT_NEAR(without.mean.z() / am, 0.0, 1e-12);
  // ζ_stat is the static part either way
  v.zeta_with_vibration = true;
  EXPECT_NEAR(row_of(evaluate({v}, {10.0}), Scored::kZetaStat, 10.0).rms.norm(), 0.0, 1e-15);
}

TEST(Evaluate, MissingStatesAndTruthAreNamed) {
  EvalRun a{"run_a/align_1.csv", {state_at(10.0, {1, 2, 3}, 0)}, {truth_at(10.0)}};
  std::string msg = test::error_of([&] { evaluate({a}, {20.0}); });
  EXPECT_NE(msg.find("run_a/align_1.csv: no state within 0.5 s of t = 20 s"), std::string::npos) << msg;
  EvalRun b{"run_b", {state_at(10.0, {1, 2, 3}, 0)}, {truth_at(50.0)}};
  msg = test::error_of([&] { evaluate({b}, {10.0}); });
  EXPECT_NE(msg.find("run_b: no truth within 1 ms"), std::string::npos) << msg;
}
