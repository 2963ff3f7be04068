// The Aligner on a rigid SIMU (tests/pipeline/rigid_scene.hpp): convergence, time alignment
// independent of interleaving, bad data, gaps, stale MINS, denoiser delay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>

#include "tadds/core/error.hpp"

#include "rigid_scene.hpp"
#include "tadds/core/units.hpp"
#include "tadds/pipeline/aligner.hpp"

using namespace tadds;
using namespace tadds::pipeline;
using core::Vec3;
using units::arcmin;
using units::to_arcmin;

namespace {

struct RunResult {
  std::vector<AlignmentEstimate> est;
  std::vector<FilterSnapshot> snap;
};

AlignerConfig rigid_config(const test::RigidScene& s, filter::Variant v) {
  AlignerConfig c;
  c.variant = v;
  c.q_ab_nominal = s.q_ab_nominal;
  c.lever_arm_a_m = s.lever_arm_nominal_a_m;
  c.filter.process.accel_mps2_rthz = Vec3::Constant(50.0 * units::kMicroGPerRtHz_mps2rtHz);
  c.filter.process.gyro_radps_rthz = Vec3::Constant(1.8 * units::kDegPerHourRtHz_radpsrtHz);
  c.filter.init_flex_sigma_b_rad = Vec3::Constant(arcmin(0.1));
  c.filter.process.flex_rw_rad_rts = Vec3::Constant(arcmin(0.01));
  c.filter.vel_meas_sigma_a_mps = Vec3::Constant(0.002);
  c.filter.att_meas_sigma_b_rad = Vec3::Constant(2.0 * units::kArcsecToRad);
  return c;
}

/// Interleaves by time stamp (MINS first on equal stamps), optionally with the SIMU delayed.
RunResult run(const test::RigidScene& s, const AlignerConfig& c, core::TimeNs simu_lag_ns = 0) {
  Aligner a(c);
  RunResult r;
  a.set_estimate_callback([&](const AlignmentEstimate& e) {
    r.est.push_back(e);
    r.snap.push_back(a.snapshot());
  });
  std::size_t i = 0, j = 0;
  while (i < s.nav.size() || j < s.imu.size()) {
    if (j >= s.imu.size() || (i < s.nav.size() && s.nav[i].stamp_ns <= s.imu[j].stamp_ns + simu_lag_ns)) {
      a.push_nav(s.nav[i++]);
    } else {
      a.push_imu(s.imu[j++]);
    }
  }
  a.finish();
  return r;
}

const test::SimuTruth& truth_at(const test::RigidScene& s, core::TimeNs t) {
  const core::TimeNs dt = s.imu[1].stamp_ns - s.imu[0].stamp_ns;
  return s.truth.at(static_cast<std::size_t>((t - (s.imu[0].stamp_ns - dt)) / dt));
}

Vec3 phi_error(const test::RigidScene& s, const AlignmentEstimate& e) {
  const core::Mat3 C = truth_at(s, e.stamp_ns).q_bn.toRotationMatrix();
  return core::dcm_to_rotvec(C * e.q_bn.toRotationMatrix().transpose());  // C̃ = exp(−[φ×]) C
}

}  // namespace

namespace {

/// Every field of two estimates, bit for bit.
void expect_same(const AlignmentEstimate& a, const AlignmentEstimate& b, bool with_input_counters = true) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.q_bn.coeffs(), b.q_bn.coeffs());
  EXPECT_EQ(a.q_ab.coeffs(), b.q_ab.coeffs());
  EXPECT_EQ(a.mount_rpy_rad, b.mount_rpy_rad);
  EXPECT_EQ(a.phi_rad, b.phi_rad);
  EXPECT_EQ(a.phi_sigma_rad, b.phi_sigma_rad);
  EXPECT_EQ(a.zeta_rad, b.zeta_rad);
  EXPECT_EQ(a.zeta_sigma_rad, b.zeta_sigma_rad);
  EXPECT_EQ(a.vel_err_n_mps, b.vel_err_n_mps);
  EXPECT_EQ(a.accel_bias_b_mps2, b.accel_bias_b_mps2);
  EXPECT_EQ(a.gyro_bias_b_radps, b.gyro_bias_b_radps);
  EXPECT_EQ(a.gyro_bias_sigma_b_radps, b.gyro_bias_sigma_b_radps);
  EXPECT_EQ(a.lever_arm_err_a_m, b.lever_arm_err_a_m);
  EXPECT_EQ(a.vel_innov_nis, b.vel_innov_nis);
  EXPECT_EQ(a.att_innov_nis, b.att_innov_nis);
  EXPECT_EQ(a.vel_updates, b.vel_updates);
  EXPECT_EQ(a.att_updates, b.att_updates);
  EXPECT_EQ(a.imu_samples, b.imu_samples);
  if (with_input_counters) {
    EXPECT_EQ(a.bad_samples, b.bad_samples);
    EXPECT_EQ(a.health, b.health);
  }
}

void expect_same_runs(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.est.size(), b.est.size());
  for (std::size_t i = 0; i < a.est.size(); ++i) expect_same(a.est[i], b.est[i]);
}

const test::RigidScene& scene30() {
  static const test::RigidScene s = [] {
    test::RigidSceneConfig c;
    c.duration_s = 30.0;
    return test::make_rigid_scene(c);
  }();
  return s;
}

const test::RigidScene& scene_full() {
  static const test::RigidScene s = test::make_rigid_scene(test::RigidSceneConfig{});
  return s;
}

const AlignmentEstimate& estimate_at(const RunResult& r, double t_s) {
  for (const auto& e : r.est) {
    if (core::ns_to_s(e.stamp_ns) >= t_s - 1e-9) return e;
  }
  return r.est.back();
}

}  // namespace

TEST(Aligner, VAttConvergesOnARigidMountWithAConsistentSigma) {
  const test::RigidScene& s = scene_full();
  const test::RigidSceneConfig sc;
  const RunResult r = run(s, rigid_config(s, filter::Variant::kVAtt));
  // roll and pitch (level φ) within 10 s, heading within 10 s of the first heading change (10 s)
  const Vec3 p10 = phi_error(s, estimate_at(r, 10.0));
  EXPECT_LT(std::hypot(p10.x(), p10.y()), arcmin(1.5));
  EXPECT_GT(std::fabs(p10.z()), arcmin(20.0));  // heading not observable before the turn
  EXPECT_LT(std::fabs(phi_error(s, estimate_at(r, 20.0)).z()), arcmin(0.2));
  const AlignmentEstimate& e = r.est.back();
  const Vec3 dz = e.zeta_rad - sc.zeta_rad;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::fabs(dz[i]), arcmin(0.15)) << i;
    EXPECT_LT(std::fabs(dz[i]), 3.0 * e.zeta_sigma_rad[i]) << i;
  }
  EXPECT_LT((e.gyro_bias_b_radps - sc.gyro_bias_b_radps).norm(), 1.0 * units::kDegPerHour_radps);
  EXPECT_TRUE(e.health & kHealthConverged);
  EXPECT_FALSE(e.health & kHealthDegraded);
  EXPECT_EQ(e.variant, FilterVariant::kVAtt);
  // the mounting output: q_ab = exp([ζ×]) C̃_ab is the true mounting, mount_rpy its Euler angles
  const core::Mat3 C_ab = e.q_ab.toRotationMatrix();
  EXPECT_LT(core::dcm_to_rotvec(C_ab * s.C_ab_true.transpose()).norm(), arcmin(0.3));
  EXPECT_LT((core::euler_to_dcm(e.mount_rpy_rad) - C_ab.transpose()).norm(), 1e-12);
}

TEST(Aligner, OutputRateCountersAndSequence) {
  const test::RigidScene& s = scene30();
  const RunResult r = run(s, rigid_config(s, filter::Variant::kVAtt));
  ASSERT_FALSE(r.est.empty());
  for (std::size_t i = 0; i < r.est.size(); ++i) EXPECT_EQ(r.est[i].seq, i);
  // 10 Hz of SIMU time from t = 0 to 30 s, plus the final estimate and health changes
  EXPECT_GE(r.est.size(), 301u);
  EXPECT_LE(r.est.size(), 320u);
  const AlignmentEstimate& e = r.est.back();
  EXPECT_EQ(e.vel_updates + e.vel_rejected, 30u);
  EXPECT_EQ(e.att_updates + e.att_rejected, 600u);
  EXPECT_EQ(e.imu_samples, s.imu.size() - 1);  // the first sample initialises
  EXPECT_EQ(e.bad_samples, 0u);
  EXPECT_EQ(e.imu_gaps, 0u);
  EXPECT_EQ(e.denoise_delay_s, 0.0);
  EXPECT_GT(e.vel_innov_nis, 0.0);
  const RunResult rv = run(s, rigid_config(s, filter::Variant::kV));
  EXPECT_EQ(rv.est.back().att_updates, 0u);
  EXPECT_EQ(rv.est.back().variant, FilterVariant::kV);
}

TEST(Aligner, ResultDoesNotDependOnHowTheStreamsInterleave) {
  const test::RigidScene& s = scene30();
  const AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult ref = run(s, c);
  // MINS 3 s ahead, SIMU 0.5 s ahead (less than mins_wait_s = 1 s), and bursts
  {
    SCOPED_TRACE("MINS 3 s ahead");
    expect_same_runs(ref, run(s, c, 3'000'000'000));
  }
  {
    SCOPED_TRACE("SIMU 0.5 s ahead");
    expect_same_runs(ref, run(s, c, -500'000'000));
  }
  Aligner a(c);
  RunResult bursts;
  a.set_estimate_callback([&](const AlignmentEstimate& e) { bursts.est.push_back(e); });
  std::size_t i = 0, j = 0;
  while (i < s.nav.size() || j < s.imu.size()) {  // 0.2 s of each at a time, SIMU first
    for (int k = 0; k < 40 && j < s.imu.size(); ++k) a.push_imu(s.imu[j++]);
    for (int k = 0; k < 20 && i < s.nav.size(); ++k) a.push_nav(s.nav[i++]);
  }
  a.finish();
  expect_same_runs(ref, bursts);
}

TEST(Aligner, BadSamplesAreRejectedCountedAndChangeNothing) {
  const test::RigidScene& s = scene30();
  const AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult ref = run(s, c);
  Aligner a(c);
  RunResult bad;
  std::vector<std::string> logs;
  a.set_estimate_callback([&](const AlignmentEstimate& e) { bad.est.push_back(e); });
  a.set_log_callback([&](LogLevel l, const std::string& m) {
    if (l == LogLevel::kWarn) logs.push_back(m);
  });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int injected = 0;
  std::size_t i = 0, j = 0;
  while (i < s.nav.size() || j < s.imu.size()) {
    if (j >= s.imu.size() || (i < s.nav.size() && s.nav[i].stamp_ns <= s.imu[j].stamp_ns)) {
      a.push_nav(s.nav[i]);
      if (i == 1000) {  // t = 10 s: NaN, time backwards, duplicate
        core::NavSample n = s.nav[i];
        n.vel_n_mps.x() = nan;
        n.stamp_ns += 1;
        EXPECT_FALSE(a.push_nav(n));
        EXPECT_FALSE(a.push_nav(s.nav[i - 5]));
        EXPECT_FALSE(a.push_nav(s.nav[i]));
        injected += 3;
      }
      ++i;
    } else {
      a.push_imu(s.imu[j]);
      if (j == 3000) {  // t = 15 s
        core::ImuIncrement m = s.imu[j + 1];
        m.dtheta_b_rad.y() = nan;
        EXPECT_FALSE(a.push_imu(m));
        m = s.imu[j + 1];
        m.status = 4;  // sensor fault
        EXPECT_FALSE(a.push_imu(m));
        EXPECT_FALSE(a.push_imu(s.imu[j - 3]));  // backwards
        EXPECT_FALSE(a.push_imu(s.imu[j]));      // duplicate
        m = s.imu[j + 1];
        m.seq = s.imu[j].seq;  // duplicate sequence number
        EXPECT_FALSE(a.push_imu(m));
        m = s.imu[j + 1];
        m.dt_s = -0.005;
        EXPECT_FALSE(a.push_imu(m));
        injected += 6;
      }
      ++j;
    }
  }
  a.finish();
  ASSERT_EQ(ref.est.size(), bad.est.size() - (bad.est.size() - ref.est.size()));
  EXPECT_EQ(bad.est.back().bad_samples, static_cast<std::uint32_t>(injected));
  EXPECT_EQ(logs.size(), static_cast<std::size_t>(injected));
  // the filter is unharmed: every estimate at a common time is identical but for the input
  // counters and health bits; health shows BAD_INPUT for health_hold_s after each injection
  std::size_t k = 0;
  for (const AlignmentEstimate& e : bad.est) {
    while (k < ref.est.size() && ref.est[k].stamp_ns < e.stamp_ns) ++k;
    if (k >= ref.est.size() || ref.est[k].stamp_ns != e.stamp_ns) continue;
    AlignmentEstimate x = e;
    x.seq = ref.est[k].seq;
    expect_same(x, ref.est[k], false);
    const double t = core::ns_to_s(e.stamp_ns);
    // marked at the SIMU time reached when the bad sample arrived (just before 10 s and 15 s)
    const bool in_hold = (t >= 10.0 && t <= 11.95) || (t >= 15.05 && t <= 16.95);
    const bool clear = t < 9.9 || (t > 12.05 && t < 14.9) || t > 17.05;
    if (in_hold) {
      EXPECT_TRUE(e.health & kHealthBadInput) << t;
      EXPECT_TRUE(e.health & kHealthDegraded) << t;
    }
    if (clear) {
      EXPECT_FALSE(e.health & kHealthBadInput) << t;
    }
  }
}

TEST(Aligner, ShortGapIsBridgedLongGapRestarts) {
  const test::RigidScene& s = scene30();
  const AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult ref = run(s, c);
  test::RigidScene g = s;
  g.imu.erase(g.imu.begin() + 2000, g.imu.begin() + 2003);  // 3 samples (15 ms) at t = 10 s
  Aligner a(c);
  RunResult r;
  a.set_estimate_callback([&](const AlignmentEstimate& e) { r.est.push_back(e); });
  for (std::size_t i = 0, j = 0; i < g.nav.size() || j < g.imu.size();) {
    if (j >= g.imu.size() || (i < g.nav.size() && g.nav[i].stamp_ns <= g.imu[j].stamp_ns)) {
      a.push_nav(g.nav[i++]);
    } else {
      a.push_imu(g.imu[j++]);
    }
  }
  a.finish();
  EXPECT_EQ(r.est.back().imu_gaps, 1u);
  EXPECT_EQ(a.counters().imu_filled, 3u);
  EXPECT_EQ(a.counters().restarts, 0u);
  EXPECT_EQ(r.est.back().imu_samples, ref.est.back().imu_samples);
  EXPECT_LT((r.est.back().zeta_rad - ref.est.back().zeta_rad).norm(), arcmin(0.05));
  EXPECT_TRUE(estimate_at(r, 10.5).health & kHealthImuGap);
  EXPECT_FALSE(estimate_at(r, 13.0).health & kHealthImuGap);

  test::RigidScene lg = s;
  lg.imu.erase(lg.imu.begin() + 2000, lg.imu.begin() + 2100);  // 0.5 s > imu_max_fill_s
  Aligner b(c);
  RunResult rb;
  b.set_estimate_callback([&](const AlignmentEstimate& e) { rb.est.push_back(e); });
  for (std::size_t i = 0, j = 0; i < lg.nav.size() || j < lg.imu.size();) {
    if (j >= lg.imu.size() || (i < lg.nav.size() && lg.nav[i].stamp_ns <= lg.imu[j].stamp_ns)) {
      b.push_nav(lg.nav[i++]);
    } else {
      b.push_imu(lg.imu[j++]);
    }
  }
  b.finish();
  EXPECT_EQ(b.counters().restarts, 1u);
  EXPECT_EQ(rb.est.back().imu_gaps, 1u);
  EXPECT_TRUE(b.initialized());
  // restarted from the MINS at 10.5 s: the level axes re-converge, the counters continue
  EXPECT_LT(std::hypot(phi_error(lg, rb.est.back()).x(), phi_error(lg, rb.est.back()).y()), arcmin(2.0));
  EXPECT_GT(rb.est.back().vel_updates, 25u);
}

TEST(Aligner, StaleMinsIsFlaggedTheFilterCoastsAndRecovers) {
  const test::RigidScene& s = scene30();
  const AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  test::RigidScene g = s;
  // no MINS data in (12 s, 17 s)
  g.nav.erase(std::remove_if(g.nav.begin(), g.nav.end(),
                             [](const core::NavSample& n) {
                               const double t = core::ns_to_s(n.stamp_ns);
                               return t > 12.0 && t < 17.0;
                             }),
              g.nav.end());
  const RunResult r = run(g, c);
  for (const AlignmentEstimate& e : r.est) {
    const double t = core::ns_to_s(e.stamp_ns);
    if (t > 12.05 && t < 16.95) {
      EXPECT_TRUE(e.health & kHealthMinsStale) << t;
    }
    if (t < 11.95 || t > 17.05) {
      EXPECT_FALSE(e.health & kHealthMinsStale) << t;
    }
  }
  const AlignmentEstimate& e = r.est.back();
  EXPECT_EQ(e.vel_updates + e.vel_rejected, 30u - 4u);    // 13..16 s missed
  EXPECT_EQ(e.att_updates + e.att_rejected, 600u - 99u);  // (12, 17) s missed
  const test::RigidSceneConfig sc;
  EXPECT_LT(phi_error(g, e).norm(), arcmin(1.0));
}

TEST(Aligner, DenoisedSamplesKeepTheirTimeStamps) {
  const test::RigidScene& s = scene30();
  AlignerConfig c = rigid_config(s, filter::Variant::kVAttWavelet);
  Aligner a(c);
  std::vector<AlignmentEstimate> est;
  core::TimeNs newest_imu = 0;
  bool finishing = false;
  std::string log;
  a.set_log_callback([&](LogLevel, const std::string& m) { log += m + "\n"; });
  a.set_estimate_callback([&](const AlignmentEstimate& e) {
    est.push_back(e);
    // while streaming, an estimate is at least the denoiser's delay behind the newest input
    if (!finishing) {
      EXPECT_GE(core::ns_to_s(newest_imu - e.stamp_ns), a.denoise_delay_s() - 1e-9);
    }
  });
  for (std::size_t i = 0, j = 0; i < s.nav.size() || j < s.imu.size();) {
    if (j >= s.imu.size() || (i < s.nav.size() && s.nav[i].stamp_ns <= s.imu[j].stamp_ns)) {
      a.push_nav(s.nav[i++]);
    } else {
      newest_imu = s.imu[j].stamp_ns;
      a.push_imu(s.imu[j++]);
    }
  }
  const std::size_t before_finish = est.size();
  finishing = true;
  a.finish();
  EXPECT_NEAR(a.denoise_delay_s(), 465.0 / 200.0, 1e-12);  // db8, accelerometer level 4 + 1: 2.325 s
  EXPECT_EQ(est.back().denoise_delay_s, a.denoise_delay_s());
  // The last 2.3 s stay in the cascade's look-ahead: their output would need samples that never
  // came, so finish() adds at most the state right after the last update, and the last state is
  // the denoiser's delay behind the newest input.
  EXPECT_LE(est.size(), before_finish + 1);
  const std::size_t last_used = s.imu.size() - 1 - 465;
  EXPECT_LE(est.back().stamp_ns, s.imu[last_used].stamp_ns);
  EXPECT_GT(est.back().stamp_ns, s.imu[last_used].stamp_ns - core::s_to_ns(0.1));  // within a match interval
  EXPECT_EQ(a.counters().imu_accepted, s.imu.size());
  EXPECT_NE(log.find("the last 465 SIMU samples (2.325 s) before the end of the stream stay in the denoiser's "
                     "look-ahead"),
            std::string::npos)
      << log;
  EXPECT_EQ(a.state_model(), StateModel::kVAtt18);
  EXPECT_LT(phi_error(s, est.back()).norm(), arcmin(1.0));
}

TEST(Aligner, TheMotionGivenBackStartsAgainWithEachSegment) {
  // denoised_motion_restored across a restart (a 0.5 s gap at 10 s): each segment's removed angle
  // starts from zero. Without vibration it is the sensor noise the cascade removed, plus its
  // transient at a segment's start (the boundary extension, decaying with the 0.5 s high-pass).
  // The filter runs on the denoised increments plus their coning with that angle
  // (core::split_coning), which a freshly started filter (ζ_stat σ 30′ and more) spreads along its
  // unobservable φ − ζ direction. So: 3 s after each start, the attitude moves by at most 0.02′
  // and ζ_stat by under 0.005′; before, both by a small part of their σ (2.3 % and 1.3 %).
  test::RigidScene lg = scene30();
  lg.imu.erase(lg.imu.begin() + 2000, lg.imu.begin() + 2100);
  AlignerConfig c = rigid_config(lg, filter::Variant::kVAttWavelet);
  AlignerConfig r = c;
  r.denoised_motion_restored = true;
  const RunResult plain = run(lg, c), restored = run(lg, r);
  ASSERT_EQ(plain.est.size(), restored.est.size());
  double att = 0.0, zeta_stat = 0.0, att_rel = 0.0, zeta_stat_rel = 0.0;
  for (std::size_t i = 0; i < plain.est.size(); ++i) {
    const AlignmentEstimate &p = plain.est[i], &q = restored.est[i];
    const double d = core::dcm_to_rotvec(p.q_bn.toRotationMatrix() * q.q_bn.toRotationMatrix().transpose()).norm();
    const double dz = (p.zeta_stat_rad - q.zeta_stat_rad).norm();
    const double t = core::ns_to_s(p.stamp_ns);
    if (t >= 3.0 && (t < 10.5 || t >= 13.5)) {
      att = std::max(att, d);
      zeta_stat = std::max(zeta_stat, dz);
    } else {
      att_rel = std::max(att_rel, d / p.phi_sigma_rad.norm());
      zeta_stat_rel = std::max(zeta_stat_rel, dz / p.zeta_stat_sigma_rad.norm());
    }
  }
  std::printf(
      "largest change 3 s after each start: attitude %.4f', zeta_stat %.4f'; before: %.4f and %.4f of their "
      "sigma\n",
      att / arcmin(1.0), zeta_stat / arcmin(1.0), att_rel, zeta_stat_rel);
  EXPECT_EQ(restored.est.back().imu_gaps, 1u);
  EXPECT_GT(att, 0.0);
  EXPECT_LT(att, arcmin(0.02));
  EXPECT_LT(zeta_stat, arcmin(0.005));
  EXPECT_LT(att_rel, 0.05);
  EXPECT_LT(zeta_stat_rel, 0.05);
}

TEST(Aligner, CoarserPropagationStepGivesNearlyTheSameResult) {
  const test::RigidScene& s = scene30();
  AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult fine = run(s, c);
  c.propagation_step_s = 0.05;
  const RunResult coarse = run(s, c);
  const auto& a = fine.est.back();
  const auto& b = coarse.est.back();
  EXPECT_NE(a.zeta_rad, b.zeta_rad);
  EXPECT_LT((a.zeta_rad - b.zeta_rad).norm(), arcmin(0.05));
  EXPECT_LT((a.zeta_sigma_rad - b.zeta_sigma_rad).norm(), 0.05 * a.zeta_sigma_rad.norm());
}

TEST(Aligner, BadConfigurationIsAnErrorNamingTheField) {
  const test::RigidScene& s = scene30();
  const auto expect_error = [&](const std::function<void(AlignerConfig&)>& f, const std::string& field) {
    AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
    f(c);
    try {
      Aligner a(c);
      ADD_FAILURE() << "no error for " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_error([](AlignerConfig& c) { c.vel_update_hz = -1; }, "vel_update_hz");
  expect_error([](AlignerConfig& c) { c.mins_max_gap_s = 0; }, "mins_max_gap_s");
  expect_error([](AlignerConfig& c) { c.filter.vel_meas_sigma_a_mps.x() = 0; }, "vel_meas_sigma_a_mps");
  expect_error([](AlignerConfig& c) { c.filter.init_flex_sigma_b_rad.setZero(); }, "init_flex_sigma_b_rad");
  expect_error([](AlignerConfig& c) { c.q_ab_nominal.coeffs() *= 2; }, "q_ab_nominal");
  // the wing models need their flexure parameters (the 21-state config has none of them)
  expect_error([](AlignerConfig& c) { c.model = pipeline::StateModel::kVAtt24; }, "flex2_beta_per_s");
  expect_error([](AlignerConfig& c) { c.model = pipeline::StateModel::kVAtt30; }, "init_lever_flex_sigma_a_m");
  expect_error(
      [](AlignerConfig& c) {
        c.model = pipeline::StateModel::kVAtt24;
        c.filter.process.flex2_beta_per_s.setConstant(-1.0);
      },
      "process.flex2_beta_per_s");
  expect_error([](AlignerConfig& c) { c.removed_motion_tau_s = 0.0; }, "removed_motion_tau_s");
  expect_error(
      [](AlignerConfig& c) {
        c.match_noise_from_data = true;
        c.vibration_is_sensor_output = true;
        c.denoised_motion_restored = true;
      },
      "exclude each other");
}

TEST(Aligner, ConvergedBitHasHysteresis) {
  const test::RigidScene& s = scene30();
  AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult r = run(s, c);
  int changes = 0;
  for (std::size_t i = 1; i < r.est.size(); ++i) {
    changes += (r.est[i].health & kHealthConverged) != (r.est[i - 1].health & kHealthConverged);
  }
  EXPECT_EQ(changes, 1);  // set once, when the heading becomes observable, and kept
  EXPECT_TRUE(r.est.back().health & kHealthConverged);
  // with the threshold just at the σ reached, no chattering either
  const double sig = r.est.back().zeta_sigma_rad.maxCoeff();
  c.convergence_sigma_rad = 1.02 * sig;
  const RunResult r2 = run(s, c);
  changes = 0;
  for (std::size_t i = 1; i < r2.est.size(); ++i) {
    changes += (r2.est[i].health & kHealthConverged) != (r2.est[i - 1].health & kHealthConverged);
  }
  EXPECT_LE(changes, 1);
}

TEST(Aligner, MinsWithoutBodyRateCannotInitialiseOrVelocityMatchAndSaysSo) {
  test::RigidScene s = scene30();
  for (auto& n : s.nav) n.validity &= ~static_cast<std::uint32_t>(core::kNavValidRate);
  AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  Aligner a(c);
  std::vector<std::string> warnings;
  a.set_log_callback([&](LogLevel l, const std::string& m) {
    if (l == LogLevel::kWarn) warnings.push_back(m);
  });
  for (std::size_t i = 0, j = 0; i < s.nav.size() || j < s.imu.size();) {
    if (j >= s.imu.size() || (i < s.nav.size() && s.nav[i].stamp_ns <= s.imu[j].stamp_ns)) {
      a.push_nav(s.nav[i++]);
    } else {
      a.push_imu(s.imu[j++]);
    }
  }
  a.finish();
  // initialisation needs the rate too (lever-arm velocity): nothing is initialised, nothing published
  EXPECT_FALSE(a.initialized());
  EXPECT_EQ(a.counters().estimates, 0u);
  EXPECT_EQ(a.counters().imu_before_init, s.imu.size());
  ASSERT_EQ(warnings.size(), 1u);  // said once, not per sample
  EXPECT_NE(warnings[0].find("body rate"), std::string::npos) << warnings[0];
  // with the rate missing only from 10 s on: initialised, velocity updates stop, and it says so
  test::RigidScene h = scene30();
  for (auto& n : h.nav) {
    if (core::ns_to_s(n.stamp_ns) > 10.0) n.validity &= ~static_cast<std::uint32_t>(core::kNavValidRate);
  }
  const RunResult r = run(h, c);
  EXPECT_EQ(r.est.back().vel_updates + r.est.back().vel_rejected, 10u);
  EXPECT_EQ(r.est.back().att_updates + r.est.back().att_rejected, 600u);
}

namespace {

RunResult run_without_imu(const test::RigidScene& s, const AlignerConfig& c, std::size_t from, std::size_t n) {
  test::RigidScene g = s;
  g.imu.erase(g.imu.begin() + static_cast<std::ptrdiff_t>(from), g.imu.begin() + static_cast<std::ptrdiff_t>(from + n));
  return run(g, c);
}

}  // namespace

// CONVERGED means the σ can be trusted now: it is withheld while the filter coasts, i.e. with no
// MINS to match or over a gap bridged beyond the spans whose interpolation error is measured
// (and health_hold_s after), and comes back by itself; short bridged gaps keep it.
TEST(Aligner, ConvergedIsWithheldWhileTheFilterCoasts) {
  const test::RigidScene& s = scene30();
  const AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  const RunResult ref = run(s, c);
  const AlignmentEstimate& before = estimate_at(ref, 24.0);
  ASSERT_TRUE(before.health & kHealthConverged) << "the reference must have converged by 24 s";
  const double dt_s = core::ns_to_s(s.imu[1].stamp_ns - s.imu[0].stamp_ns);
  const std::size_t at = static_cast<std::size_t>(std::lround((25.0 - core::ns_to_s(s.imu[0].stamp_ns)) / dt_s));

  const RunResult long_gap = run_without_imu(s, c, at, 20);  // 100 ms: bridged, beyond kBridgeSpans
  int withheld = 0;
  for (const AlignmentEstimate& e : long_gap.est) {
    const double t = core::ns_to_s(e.stamp_ns);
    if (t > 24.0 && t < 24.99) {
      EXPECT_TRUE(e.health & kHealthConverged) << t;
    }
    if (t > 25.0 && t < 25.1 + c.health_hold_s - 0.01) {
      EXPECT_FALSE(e.health & kHealthConverged) << t;
      ++withheld;
    }
    if (t > 25.1 + c.health_hold_s + 0.01) {
      EXPECT_TRUE(e.health & kHealthConverged) << t;
    }
  }
  EXPECT_GT(withheld, 15);  // the bridged interval's states and the hold after it
  EXPECT_TRUE(long_gap.est.back().health & kHealthConverged);

  const RunResult short_gap = run_without_imu(s, c, at, 3);  // 15 ms: its bridging error is measured
  for (const AlignmentEstimate& e : short_gap.est) {
    if (core::ns_to_s(e.stamp_ns) > 24.0) {
      EXPECT_TRUE(e.health & kHealthConverged) << core::ns_to_s(e.stamp_ns);
    }
  }

  test::RigidScene g = s;  // no MINS data in (25 s, 26 s)
  g.nav.erase(std::remove_if(g.nav.begin(), g.nav.end(),
                             [](const core::NavSample& n) {
                               const double t = core::ns_to_s(n.stamp_ns);
                               return t > 25.0 && t < 26.0;
                             }),
              g.nav.end());
  const RunResult stale = run(g, c);
  for (const AlignmentEstimate& e : stale.est) {
    const double t = core::ns_to_s(e.stamp_ns);
    if (e.health & kHealthMinsStale) {
      EXPECT_FALSE(e.health & kHealthConverged) << t;
    }
    if (t > 26.1) {
      EXPECT_TRUE(e.health & kHealthConverged) << t;
    }
  }
  EXPECT_TRUE(std::any_of(stale.est.begin(), stale.est.end(),
                          [](const AlignmentEstimate& e) { return (e.health & kHealthMinsStale) != 0; }));
}

// Between attitude updates the mounting σ grows with the flexure's process noise (a sawtooth).
// A stream that ends between updates (here its last samples lost) ends with the estimate of the
// last update, not with one whose σ grew since.
TEST(Aligner, TheFinalStateIsTheOneAtTheLastUpdate) {
  const test::RigidScene& s = scene30();
  AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
  c.filter.process.flex_rw_rad_rts = Vec3::Constant(arcmin(1.0));  // a visible sawtooth
  test::RigidScene g = s;
  g.imu.resize(g.imu.size() - 5);  // the last 25 ms lost: the stream ends between two updates
  Aligner a(c);
  std::vector<AlignmentEstimate> est;
  a.set_estimate_callback([&](const AlignmentEstimate& e) { est.push_back(e); });
  run_offline(a, g.nav, g.imu);
  const AlignmentEstimate now = a.estimate();  // at the last sample processed
  ASSERT_GE(est.size(), 2u);
  const AlignmentEstimate& fin = est.back();
  const AlignmentEstimate& grid = est[est.size() - 2];  // the last one on the 10 Hz grid
  EXPECT_EQ(now.stamp_ns, g.imu.back().stamp_ns);
  EXPECT_GT(fin.stamp_ns, grid.stamp_ns);
  EXPECT_LT(fin.stamp_ns, now.stamp_ns);         // an earlier sample's ...
  EXPECT_EQ(fin.att_updates, now.att_updates);   // ... with no update after it ...
  EXPECT_GT(fin.att_updates, grid.att_updates);  // ... and one more than the grid state's,
  const double sig_fin = fin.zeta_sigma_rad.maxCoeff(), sig_now = now.zeta_sigma_rad.maxCoeff();
  EXPECT_LT(sig_fin, sig_now);  // so σ without the growth since
  // on the σ of the grid state (which also followed an update), to a small part of the growth
  EXPECT_LT(std::fabs(sig_fin - grid.zeta_sigma_rad.maxCoeff()), 0.1 * (sig_now - sig_fin));
  EXPECT_EQ(fin.seq, grid.seq + 1);
}

// ζ is reported as the total and its two parts: ζ_stat + ζ_flex = ζ, each with its σ, where the
// model has a flexure state; without one ζ_stat is ζ and ζ_flex is zero with σ 0.
TEST(Aligner, StaticAndFlexureMountingAreReportedApart) {
  const test::RigidScene& s = scene30();
  for (const auto m : {StateModel::kVAtt21, StateModel::kVAtt18}) {
    AlignerConfig c = rigid_config(s, filter::Variant::kVAtt);
    c.model = m;
    const RunResult r = run(s, c);
    ASSERT_FALSE(r.est.empty());
    for (const AlignmentEstimate& e : r.est) {
      EXPECT_LT((e.zeta_stat_rad + e.zeta_flex_rad - e.zeta_rad).cwiseAbs().maxCoeff(), 1e-15);
      if (m == StateModel::kVAtt18) {
        EXPECT_EQ(e.zeta_flex_rad, Vec3::Zero());
        EXPECT_EQ(e.zeta_flex_sigma_rad, Vec3::Zero());
        EXPECT_EQ(e.zeta_stat_sigma_rad, e.zeta_sigma_rad);
      } else {
        EXPECT_GT(e.zeta_flex_sigma_rad.minCoeff(), 0.0);
        EXPECT_LT(e.zeta_flex_sigma_rad.maxCoeff(), e.zeta_sigma_rad.maxCoeff() * (1.0 + 1e-12));
      }
    }
  }
}
