// The batch cascade: DC gain, stage-1 edge, integral, increments vs rates, the two stage-2
// readings, configuration, and the six-channel form with its input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numeric>

#include "denoise_measures.hpp"
#include "tadds/core/error.hpp"
#include "tadds/denoise/cascade.hpp"
#include "test_signals.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::denoise;
using core::ImuIncrement;

namespace {

using tadds::test::error_of;
using tadds::test::max_abs_diff;
using tadds::test::rms;
using tadds::test::stage1;
using tadds::test::tone_gain;

}  // namespace

TEST(Cascade, UnitDcGain) {
  const Wavelet& w = daubechies(8);
  const std::vector<double> x(2000, 0.0490332);  // 1 g over 5 ms
  for (Boundary b : {Boundary::kSymmetric, Boundary::kPeriodization}) {
    for (int level = 1; level <= 5; ++level) {
      for (int d : {0, 1}) {
        ChannelCascade c;
        c.level = level;
        c.threshold_levels = d;
        const auto y = cascade_denoise(x, w, c, b);
        EXPECT_LE(max_abs_diff(y, x), 1e-12 * x[0]) << to_string(b) << " L " << level << " d " << d;
      }
    }
  }
  EXPECT_NEAR(std::abs(tone_gain(stage1(4), 1e-4)), 1.0, 1e-9);
}

TEST(Cascade, Stage1EdgeIsWithin5PercentOfFsOver2PowLPlus1) {
  for (const tadds::test::Stage1Edge& e : tadds::test::stage1_edges()) {
    // The bisection's bracket: above -6 dB at 0.7 of the edge, below at 1.3.
    ASSERT_GT(e.gain_below, 0.5) << "L = " << e.level;
    ASSERT_LT(e.gain_above, 0.5) << "L = " << e.level;
    EXPECT_NEAR(e.measured / e.nominal, 1.0, 0.05) << "L = " << e.level;
  }
}

TEST(Cascade, IntegralIsPreserved) {
  const Wavelet& w = daubechies(8);
  // Periodization is orthogonal and the constant is in every approximation space: the sum of
  // the output equals the sum of the input, whatever the thresholding does.
  const auto imu = test::imu_like(4096, 200.0, 21);
  for (int ch = 0; ch < 6; ++ch) {
    const auto x = test::channel(imu, ch);
    ChannelCascade c;
    c.level = ch < 3 ? 3 : 4;
    const auto y = cascade_denoise(x, w, c, Boundary::kPeriodization);
    const double sx = std::accumulate(x.begin(), x.end(), 0.0), sy = std::accumulate(y.begin(), y.end(), 0.0);
    double scale = 0.0;
    for (double v : x) scale += std::abs(v);
    EXPECT_LE(std::abs(sy - sx), 1e-13 * scale) << "channel " << ch;
    EXPECT_GT(rms(x) - rms(y), 0.0);  // and it did remove something
  }
  // Symmetric: the running integral of the removed part, sum(x - y) up to n, is the integral of
  // the removed band near n (here mostly the 59 Hz vibration's velocity), not a drift: over 5 min
  // of a 1 g channel its largest value and its mean do not grow. (A DC gain off by 1e-9 would move
  // the mean by 1e-9 * 0.049 m/s * 30000 = 1.5e-6 m/s from one half to the other.)
  const tadds::test::RemovedIntegral r = tadds::test::removed_integral_5min();
  EXPECT_LT(r.max2, 1.5 * r.max1);
  EXPECT_LT(std::abs(r.mean2 - r.mean1), 1e-6);
}

TEST(Cascade, RatesAndIncrementsGiveTheSame) {
  const Wavelet& w = daubechies(8);
  const auto imu = test::imu_like(3000, 200.0, 23);
  for (SigmaSource s : {SigmaSource::kRecord, SigmaSource::kWindow}) {
    ChannelCascade c;
    c.sigma = s;
    const auto dv = test::channel(imu, 3);
    std::vector<double> rate(dv.size());
    for (std::size_t i = 0; i < dv.size(); ++i) rate[i] = dv[i] / 0.005;
    const auto y_inc = cascade_denoise(dv, w, c);
    auto y_rate = cascade_denoise(rate, w, c);
    for (double& v : y_rate) v *= 0.005;
    EXPECT_LE(max_abs_diff(y_inc, y_rate), 1e-12 * rms(dv)) << to_string(s);
  }
}

TEST(Cascade, PaperTextReadingIsAlmostANoOpAndTheOverlapBandReadingIsNot) {
  for (const tadds::test::Stage2Change& r : tadds::test::stage2_changes()) {
    EXPECT_LT(r.paper, 1e-6);
    EXPECT_GT(r.overlap, 1e-2);
    // The literal reading's sigma comes from stage 1's own d_1: rounding noise next to the raw one.
    EXPECT_LT(r.literal_sigma, 1e-6 * r.raw_sigma);
  }
}

TEST(Cascade, ThresholdFunctionsArePyWavelets) {
  EXPECT_DOUBLE_EQ(threshold(3.0, 2.0, ThresholdMode::kSoft), 1.0);
  EXPECT_DOUBLE_EQ(threshold(-3.0, 2.0, ThresholdMode::kSoft), -1.0);
  EXPECT_EQ(threshold(1.5, 2.0, ThresholdMode::kSoft), 0.0);
  EXPECT_EQ(threshold(0.0, 0.0, ThresholdMode::kSoft), 0.0);  // no 0/0
  EXPECT_EQ(threshold(2.0, 2.0, ThresholdMode::kHard), 2.0);  // |c| >= t is kept
  EXPECT_EQ(threshold(-1.9, 2.0, ThresholdMode::kHard), 0.0);
  EXPECT_EQ(threshold(-2.5, 2.0, ThresholdMode::kHard), -2.5);
  std::vector<double> scratch;
  const std::vector<double> odd = {3.0, -1.0, 2.0}, even = {4.0, -1.0, 2.0, -3.0};
  EXPECT_DOUBLE_EQ(mad_sigma(odd.data(), odd.size(), scratch), 2.0 / 0.6745);
  EXPECT_DOUBLE_EQ(mad_sigma(even.data(), even.size(), scratch), 2.5 / 0.6745);
  EXPECT_DOUBLE_EQ(universal_threshold(2.0, 1000), 2.0 * std::sqrt(2.0 * std::log(1000.0)));
  EXPECT_EQ(universal_threshold(2.0, 1), 0.0);
}

TEST(Cascade, LevelTooDeepForTheRecordIsAnError) {
  const Wavelet& w = daubechies(8);
  ChannelCascade c;  // L = 4, d = 1: (16 - 1) 2^5 = 480 samples at least
  EXPECT_EQ(c.min_samples(w.length()), 480u);
  const std::vector<double> ok(480, 1.0), short_(479, 1.0);
  EXPECT_NO_THROW(cascade_denoise(ok, w, c));
  const std::string msg = error_of([&] { cascade_denoise(short_, w, c); });
  EXPECT_NE(msg.find("479 samples is too short"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at least 480"), std::string::npos) << msg;
  ShrinkSpec s;
  s.levels = 6;
  EXPECT_NE(error_of([&] { wavelet_shrink(ok.data(), ok.size(), w, s, Boundary::kSymmetric); }).find("too deep"),
            std::string::npos);
  std::vector<double> bad(500, 1.0);
  bad[77] = std::nan("");
  EXPECT_NE(error_of([&] { cascade_denoise(bad, w, c); }).find("sample 77 is not finite"), std::string::npos);
}

TEST(Cascade, ConfigurationErrors) {
  ChannelCascade c;
  c.level = -1;
  EXPECT_NE(error_of([&] { c.validate(); }).find("level = -1"), std::string::npos);
  c = ChannelCascade{};
  c.level = 0;
  c.threshold_levels = 0;
  EXPECT_NE(error_of([&] { c.validate(); }).find(">= 1"), std::string::npos);
  c = ChannelCascade{};
  c.sigma = SigmaSource::kWindow;
  c.sigma_window_samples = 7;
  EXPECT_NE(error_of([&] { c.validate(); }).find("even"), std::string::npos);
  c = ChannelCascade{};
  c.sigma = SigmaSource::kFixed;
  c.fixed_sigma = std::nan("");
  EXPECT_NE(error_of([&] { c.validate(); }).find("fixed_sigma"), std::string::npos);
  CascadeConfig cc;
  cc.fs_hz = 0.0;
  EXPECT_NE(error_of([&] { cc.validate(); }).find("fs_hz"), std::string::npos);
  EXPECT_NE(error_of([] { threshold_mode_from_string("garrote"); }).find("soft, hard"), std::string::npos);
  EXPECT_NE(error_of([] { stage2_reading_from_string("x"); }).find("overlap-band, paper-text"), std::string::npos);
}

TEST(Cascade, ForRateIsPaperTable3) {
  const CascadeConfig c200 = CascadeConfig::for_rate(200.0), c100 = CascadeConfig::for_rate(100.0);
  EXPECT_EQ(c200.accel_level, 4);
  EXPECT_EQ(c200.gyro_level, 3);
  EXPECT_EQ(c100.accel_level, 3);
  EXPECT_EQ(c100.gyro_level, 2);
  EXPECT_EQ(c200.threshold_levels, 1);
  EXPECT_EQ(c200.wavelet, "db8");
  EXPECT_EQ(c200.threshold, ThresholdMode::kSoft);
  EXPECT_EQ(c200.stage2, Stage2Reading::kOverlapBand);
  EXPECT_EQ(c200.step_ns(), 5'000'000);
  EXPECT_EQ(CascadeConfig::for_rate(400.0).accel_level, 5);
  EXPECT_EQ(CascadeConfig::for_rate(400.0).gyro_level, 4);
  EXPECT_EQ(CascadeConfig::for_rate(250.0).accel_level, 4);  // edge 7.8 Hz >= 5 Hz
  EXPECT_NE(error_of([] { CascadeConfig::for_rate(30.0); }).find("40 Hz"), std::string::npos);
  EXPECT_EQ(c200.sigma_window_samples(), 1000u);
}

TEST(Cascade, SixChannelsAreTheSingleChannelCascades) {
  const auto in = test::imu_like(2000, 200.0, 25);
  const CascadeConfig cfg = CascadeConfig::for_rate(200.0);
  const auto out = cascade_denoise(in, cfg);
  ASSERT_EQ(out.size(), in.size());
  const Wavelet& w = daubechies(8);
  for (int ch = 0; ch < 6; ++ch) {
    const auto want = cascade_denoise(test::channel(in, ch), w, ch < 3 ? cfg.gyro() : cfg.accel());
    EXPECT_EQ(test::channel(out, ch), want) << ch;
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(out[i].stamp_ns, in[i].stamp_ns);
    ASSERT_EQ(out[i].seq, in[i].seq);
    ASSERT_EQ(out[i].dt_s, in[i].dt_s);
    ASSERT_EQ(out[i].status, in[i].status);
  }
  // The Eigen form is the same function.
  const auto x = test::channel(in, 4);
  const Eigen::VectorXd ex = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  const Eigen::VectorXd ey = cascade_denoise(ex, w, cfg.accel());
  EXPECT_EQ(std::vector<double>(ey.data(), ey.data() + ey.size()), cascade_denoise(x, w, cfg.accel()));
}

TEST(Cascade, SixChannelInputErrorsNameTheSample) {
  const CascadeConfig cfg = CascadeConfig::for_rate(200.0);
  auto in = test::imu_like(1000, 200.0, 26);
  auto bad = in;
  bad[300].dv_b_mps.x() = std::nan("");
  EXPECT_NE(error_of([&] { cascade_denoise(bad, cfg); }).find("seq=400 t=2.500000000 s: dv_x_mps is not finite"),
            std::string::npos);
  bad = in;
  bad[300].stamp_ns = bad[299].stamp_ns;
  EXPECT_NE(error_of([&] { cascade_denoise(bad, cfg); }).find("zero time step"), std::string::npos);
  bad = in;
  for (std::size_t i = 600; i < bad.size(); ++i) bad[i].stamp_ns += 10'000'000;
  const std::string gap = error_of([&] { cascade_denoise(bad, cfg); });
  EXPECT_NE(gap.find("seq=700"), std::string::npos) << gap;
  EXPECT_NE(gap.find("gap"), std::string::npos) << gap;
  const std::vector<ImuIncrement> few(in.begin(), in.begin() + 400);
  EXPECT_NE(error_of([&] { cascade_denoise(few, cfg); }).find("400 samples, too few"), std::string::npos);
  EXPECT_NE(error_of([&] { cascade_denoise(std::vector<ImuIncrement>{}, cfg); }).find("no samples"), std::string::npos);
}
