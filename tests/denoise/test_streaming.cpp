// The streaming denoiser against the batch cascade, its delay, start-up, flush, gaps and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "denoise_measures.hpp"
#include "tadds/core/error.hpp"
#include "tadds/denoise/cascade.hpp"
#include "tadds/denoise/streaming.hpp"
#include "test_signals.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::denoise;
using core::ImuIncrement;

namespace {

using tadds::test::batch_of;
using tadds::test::error_of;
using tadds::test::max_diff;
using tadds::test::run_stream;

void expect_same_meta(const std::vector<ImuIncrement>& out, const std::vector<ImuIncrement>& in) {
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(out[i].stamp_ns, in[i].stamp_ns) << i;
    ASSERT_EQ(out[i].seq, in[i].seq) << i;
    ASSERT_EQ(out[i].dt_s, in[i].dt_s) << i;
    ASSERT_EQ(out[i].status, in[i].status) << i;
  }
}

StreamingConfig config_200hz() {
  return StreamingConfig::for_rate(200.0);
}

}  // namespace

TEST(Streaming, ExactDelayIsTheFilterBankLatency) {
  // One pass of depth J with an F-tap filter needs (2^J - 1)(F - 1) samples of look-ahead.
  StreamingDenoiser d(config_200hz());
  EXPECT_EQ(d.exact_delay_samples(), (32u - 1u) * 15u);  // accelerometers: L + d = 5
  EXPECT_EQ(d.delay_samples(), 465u);
  EXPECT_DOUBLE_EQ(d.delay_s(), 465.0 / 200.0);
  EXPECT_EQ(d.min_samples(), 15u * 32u);

  StreamingConfig gyro_only = config_200hz();
  gyro_only.cascade.accel_level = 3;  // both J = 4
  EXPECT_EQ(StreamingDenoiser(gyro_only).exact_delay_samples(), 15u * 15u);

  StreamingConfig stage1 = config_200hz();
  stage1.cascade.threshold_levels = 0;  // J = L
  EXPECT_EQ(StreamingDenoiser(stage1).exact_delay_samples(), 15u * 15u);

  // Passes in series: at most the sum, (2^4 - 1) 15 + (2^1 - 1) 15; one less here because the
  // slowest phases of the two passes do not line up.
  StreamingConfig paper = config_200hz();
  paper.cascade.stage2 = Stage2Reading::kPaperText;
  const std::size_t paper_delay = StreamingDenoiser(paper).exact_delay_samples();
  EXPECT_LE(paper_delay, 15u * 15u + 15u);
  EXPECT_GE(paper_delay, 15u * 15u + 15u - 1u);

  StreamingConfig db4 = StreamingConfig::for_rate(100.0);  // J = 3 + 1
  db4.cascade.wavelet = "db4";
  EXPECT_EQ(StreamingDenoiser(db4).exact_delay_samples(), 15u * 7u);
}

TEST(Streaming, EqualsBatchForChunkSizes1And7And1000) {
  const tadds::test::StreamVsBatch r = tadds::test::stream_vs_batch();
  ASSERT_EQ(r.runs.size(), 3u);
  for (const auto& run : r.runs) {
    expect_same_meta(run.out, r.in);
    // The requirement is 1e-9 away from the record ends; the stream is the batch transform
    // itself, so it holds everywhere, ends included.
    EXPECT_LE(run.max_diff, 1e-9) << "chunk " << run.chunk;
  }
}

TEST(Streaming, EqualsBatchInEveryConfiguration) {
  const auto in = test::imu_like(3001, 200.0, 2);
  struct Case {
    const char* name;
    std::function<void(StreamingConfig&)> set;
  };
  const std::vector<Case> cases = {
      {"paper-text", [](StreamingConfig& c) { c.cascade.stage2 = Stage2Reading::kPaperText; }},
      {"stage 1 only", [](StreamingConfig& c) { c.cascade.threshold_levels = 0; }},
      {"hard", [](StreamingConfig& c) { c.cascade.threshold = ThresholdMode::kHard; }},
      {"d = 2", [](StreamingConfig& c) { c.cascade.threshold_levels = 2; }},
      {"paper-text d = 2",
       [](StreamingConfig& c) {
         c.cascade.stage2 = Stage2Reading::kPaperText;
         c.cascade.threshold_levels = 2;
       }},
      {"fixed sigma",
       [](StreamingConfig& c) {
         c.cascade.sigma = SigmaSource::kFixed;
         c.cascade.fixed_sigma_dtheta_rad = 1e-5;
         c.cascade.fixed_sigma_dv_mps = 2e-3;
       }},
      {"short sigma window", [](StreamingConfig& c) { c.cascade.sigma_window_s = 0.1; }},
      {"db4", [](StreamingConfig& c) { c.cascade.wavelet = "db4"; }},
      {"haar", [](StreamingConfig& c) { c.cascade.wavelet = "haar"; }},
  };
  for (const Case& k : cases) {
    StreamingConfig cfg = config_200hz();
    k.set(cfg);
    StreamingDenoiser d(cfg);
    const auto out = run_stream(d, in, 13);
    expect_same_meta(out, in);
    EXPECT_LE(max_diff(out, cascade_denoise(in, batch_of(cfg))), 1e-9) << k.name;
  }
  // 100 Hz settings.
  const auto in100 = test::imu_like(2000, 100.0, 3);
  StreamingConfig cfg = StreamingConfig::for_rate(100.0);
  StreamingDenoiser d(cfg);
  EXPECT_LE(max_diff(run_stream(d, in100, 1), cascade_denoise(in100, batch_of(cfg))), 1e-9);
}

TEST(Streaming, DelayIsExactlyWhatItReports) {
  const auto in = test::imu_like(2000, 200.0, 4);
  StreamingDenoiser d(config_200hz());
  const std::size_t delay = d.delay_samples();
  std::vector<ImuIncrement> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    out.clear();
    d.push(in[i], out);
    if (i < delay) {
      ASSERT_TRUE(out.empty()) << "output before the delay at input " << i;
    } else {
      ASSERT_EQ(out.size(), 1u) << "input " << i;
      ASSERT_EQ(out[0].stamp_ns, in[i - delay].stamp_ns);  // sample i - D comes out now, its own stamp
      ASSERT_EQ(out[0].seq, in[i - delay].seq);
    }
    ASSERT_EQ(d.segment_emitted(), i + 1 > delay ? i + 1 - delay : 0);
  }
  out.clear();
  d.flush(out);
  EXPECT_EQ(out.size(), delay);
  EXPECT_EQ(out.front().seq, in[in.size() - delay].seq);
  EXPECT_EQ(d.segment_samples(), 0u);  // flush resets
}

TEST(Streaming, ExactDelayIsTheTrueReachOfStage1) {
  // For the linear stage 1 the delay must be the largest m - n with output n depending on input m:
  // measured on impulse responses of the batch cascade (zeros around, so even products of the
  // smallest taps, ~1e-26, show), over every phase of the dyadic grid.
  StreamingConfig cfg = config_200hz();
  cfg.cascade.threshold_levels = 0;
  const StreamingDenoiser d(cfg);
  const Wavelet& w = daubechies(8);
  for (int level : {cfg.cascade.gyro_level, cfg.cascade.accel_level}) {
    ChannelCascade c;
    c.level = level;
    c.threshold_levels = 0;
    std::size_t reach = 0;
    for (std::size_t m = 2000; m < 2000 + (std::size_t{1} << level); ++m) {
      std::vector<double> x(4000, 0.0);
      x[m] = 1.0;
      const auto y = cascade_denoise(x, w, c);
      std::size_t first = 0;
      while (y[first] == 0.0) ++first;
      reach = std::max(reach, m - first);
    }
    EXPECT_EQ(reach, ((std::size_t{1} << level) - 1) * 15) << "L = " << level;
    if (level == cfg.cascade.accel_level) {
      EXPECT_EQ(d.exact_delay_samples(), reach);
    }
  }
}

TEST(Streaming, IsDeterministicToTheBit) {
  const auto in = test::imu_like(2500, 200.0, 6);
  StreamingDenoiser a(config_200hz()), b(config_200hz());
  const auto x = run_stream(a, in, 1);
  const auto y = run_stream(b, in, 1000);
  const auto z = run_stream(a, in, 7);  // the same object again after its flush
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(std::memcmp(x[i].dtheta_b_rad.data(), y[i].dtheta_b_rad.data(), 3 * sizeof(double)), 0) << i;
    ASSERT_EQ(std::memcmp(x[i].dv_b_mps.data(), y[i].dv_b_mps.data(), 3 * sizeof(double)), 0) << i;
    ASSERT_EQ(std::memcmp(x[i].dv_b_mps.data(), z[i].dv_b_mps.data(), 3 * sizeof(double)), 0) << i;
  }
}

TEST(Streaming, ResetStartsOver) {
  const auto in = test::imu_like(1500, 200.0, 7);
  StreamingDenoiser d(config_200hz());
  std::vector<ImuIncrement> out;
  for (std::size_t i = 0; i < 700; ++i) d.push(in[i], out);
  d.reset();
  EXPECT_EQ(d.segment_samples(), 0u);
  StreamingDenoiser fresh(config_200hz());
  EXPECT_EQ(max_diff(run_stream(d, in, 1), run_stream(fresh, in, 1)), 0.0);
}

TEST(Streaming, GapIsAnErrorAndFlushPlusPushRestarts) {
  auto in = test::imu_like(3000, 200.0, 8);
  for (std::size_t i = 1500; i < in.size(); ++i) in[i].stamp_ns += 3 * 5'000'000;  // 3 samples lost
  const StreamingConfig cfg = config_200hz();
  StreamingDenoiser d(cfg);
  std::vector<ImuIncrement> out, all;
  for (std::size_t i = 0; i < 1500; ++i) d.push(in[i], all);
  EXPECT_EQ(d.check(in[1500]), InputFault::kGap);
  const std::string msg = error_of([&] { d.push(in[1500], out); });
  EXPECT_NE(msg.find("gap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("seq=1600"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 samples missing"), std::string::npos) << msg;
  EXPECT_TRUE(out.empty());
  // The caller's choice here: end the old segment exactly, and start a new one with the sample.
  d.flush(all);
  for (std::size_t i = 1500; i < in.size(); ++i) d.push(in[i], all);
  d.flush(all);
  expect_same_meta(all, in);
  const std::vector<ImuIncrement> a(in.begin(), in.begin() + 1500), b(in.begin() + 1500, in.end());
  auto want = cascade_denoise(a, batch_of(cfg));
  const auto want_b = cascade_denoise(b, batch_of(cfg));
  want.insert(want.end(), want_b.begin(), want_b.end());
  EXPECT_LE(max_diff(all, want), 1e-9);
  // split_at_gaps finds the same pieces for batch use.
  const auto pieces = split_at_gaps(in, batch_of(cfg));
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0], std::make_pair(std::size_t{0}, std::size_t{1500}));
  EXPECT_EQ(pieces[1], std::make_pair(std::size_t{1500}, in.size()));
}

TEST(Streaming, BadInputIsRejectedAndChangesNothing) {
  const auto in = test::imu_like(2000, 200.0, 9);
  StreamingDenoiser ref(config_200hz());
  const auto want = run_stream(ref, in, 1);

  StreamingDenoiser d(config_200hz());
  std::vector<ImuIncrement> all, junk;
  struct Bad {
    std::function<void(ImuIncrement&)> spoil;
    InputFault fault;
    const char* says;
  };
  const std::vector<Bad> bad = {
      {[](ImuIncrement& s) { s.dv_b_mps.y() = std::nan(""); }, InputFault::kNonFinite, "dv_y_mps is not finite"},
      {[](ImuIncrement& s) { s.dtheta_b_rad.z() = INFINITY; }, InputFault::kNonFinite, "dtheta_z_rad is not finite"},
      {[](ImuIncrement& s) { s.dt_s = std::nan(""); }, InputFault::kNonFinite, "dt_s is not finite"},
      {[](ImuIncrement& s) { s.dt_s = 0.0; }, InputFault::kBadDt, "dt_s = 0 s"},
      {[](ImuIncrement& s) { s.dt_s = 0.01; }, InputFault::kBadDt, "dt_s = 0.01 s"},
      {[](ImuIncrement& s) { s.stamp_ns -= 5'000'000; }, InputFault::kNotIncreasing, "zero time step"},
      {[](ImuIncrement& s) { s.stamp_ns -= 7'000'000; }, InputFault::kNotIncreasing, "time goes backwards"},
      {[](ImuIncrement& s) { s.stamp_ns += 2'000'000; }, InputFault::kGap, "gap"},
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (i % 250 == 100) {
      const Bad& b = bad[(i / 250) % bad.size()];
      ImuIncrement s = in[i];
      b.spoil(s);
      EXPECT_EQ(d.check(s), b.fault) << b.says;
      const std::string msg = error_of([&] { d.push(s, junk); });
      EXPECT_NE(msg.find(b.says), std::string::npos) << msg;
      EXPECT_NE(msg.find("seq=" + std::to_string(in[i].seq)), std::string::npos) << msg;
      EXPECT_TRUE(junk.empty());
    }
    EXPECT_EQ(d.check(in[i]), InputFault::kNone);
    d.push(in[i], all);
  }
  d.flush(all);
  EXPECT_EQ(max_diff(all, want), 0.0);  // the rejected samples left no trace
  expect_same_meta(all, in);
}

TEST(Streaming, DefaultConfigIsThe200HzOne) {
  const StreamingConfig def;
  EXPECT_EQ(def.cascade.sigma, SigmaSource::kWindow);
  const auto in = test::imu_like(1200, 200.0, 12);
  StreamingDenoiser a(def), b(config_200hz());
  EXPECT_EQ(max_diff(run_stream(a, in, 1), run_stream(b, in, 1)), 0.0);
}

TEST(Streaming, ConfigurationErrors) {
  StreamingConfig record = config_200hz();
  record.cascade.sigma = SigmaSource::kRecord;
  EXPECT_NE(error_of([&] { StreamingDenoiser d(record); }).find("whole record"), std::string::npos);

  StreamingConfig deep = config_200hz();
  deep.cascade.accel_level = 8;  // J = 9: (2^9 - 1) 15 samples = 38 s at 200 Hz
  const std::string msg = error_of([&] { StreamingDenoiser d(deep); });
  EXPECT_NE(msg.find("too deep"), std::string::npos) << msg;
  EXPECT_NE(msg.find("accel_level = 8"), std::string::npos) << msg;
  deep.max_delay_s = 60.0;
  EXPECT_EQ(StreamingDenoiser(deep).exact_delay_samples(), 511u * 15u);

  StreamingConfig look = config_200hz();
  look.lookahead_samples = 466;
  EXPECT_NE(error_of([&] { StreamingDenoiser d(look); }).find("exceeds the exact delay"), std::string::npos);

  StreamingConfig wav = config_200hz();
  wav.cascade.wavelet = "db11";
  EXPECT_NE(error_of([&] { StreamingDenoiser d(wav); }).find("unknown wavelet 'db11'"), std::string::npos);
  StreamingConfig neg = config_200hz();
  neg.cascade.gyro_level = -1;
  EXPECT_NE(error_of([&] { StreamingDenoiser d(neg); }).find("level = -1"), std::string::npos);
}

TEST(Streaming, FlushOfATooShortSegmentIsAnErrorAndKeepsTheState) {
  const auto in = test::imu_like(600, 200.0, 10);
  StreamingDenoiser d(config_200hz());
  std::vector<ImuIncrement> out;
  for (std::size_t i = 0; i < 479; ++i) d.push(in[i], out);
  const std::string msg = error_of([&] { d.flush(out); });
  EXPECT_NE(msg.find("479 samples"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at least 480"), std::string::npos) << msg;
  EXPECT_NE(msg.find("seq=100"), std::string::npos) << msg;  // names the segment's first sample
  EXPECT_EQ(d.segment_samples(), 479u);
  d.push(in[479], out);  // one more and it is long enough: equals batch of the 480
  d.flush(out);
  const std::vector<ImuIncrement> first(in.begin(), in.begin() + 480);
  EXPECT_LE(max_diff(out, cascade_denoise(first, batch_of(config_200hz()))), 1e-9);
  EXPECT_EQ(out.size(), 480u);
}

TEST(Streaming, LookaheadEqualsBatchOfTheSegmentSoFar) {
  const auto in = test::imu_like(2400, 200.0, 11);
  for (std::size_t look : std::vector<std::size_t>{0, 100, 232, 400}) {
    StreamingConfig cfg = config_200hz();
    cfg.lookahead_samples = look;
    StreamingDenoiser d(cfg);
    ASSERT_EQ(d.delay_samples(), look);
    std::vector<ImuIncrement> out, all;
    for (std::size_t i = 0; i < in.size(); ++i) {
      out.clear();
      d.push(in[i], out);
      const std::size_t count = i + 1;
      if (count < d.min_samples()) {
        ASSERT_TRUE(out.empty());
      } else if (count == d.min_samples()) {
        ASSERT_EQ(out.size(), count - look) << "start-up backlog";
      } else {
        ASSERT_EQ(out.size(), 1u);
        ASSERT_EQ(out[0].seq, in[i - look].seq);
      }
      all.insert(all.end(), out.begin(), out.end());
    }
    // Output n is the batch cascade of samples 0 .. n + look, at n.
    for (std::size_t n : std::vector<std::size_t>{480 - look - 1, 700, 1234, 1900, 2400 - look - 1}) {
      const std::vector<ImuIncrement> so_far(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(n + look + 1));
      const auto b = cascade_denoise(so_far, batch_of(cfg));
      EXPECT_LE(max_diff({all[n]}, {b[n]}), 1e-9) << "look-ahead " << look << " n " << n;
    }
    d.flush(out);
  }
}

TEST(Streaming, EqualsBatchAcrossWaveletsAndLevels) {
  // A sweep over filter lengths and depths (each also checks the internal buffers are deep enough:
  // they throw if a value is read after it was dropped).
  int runs = 0;
  for (int n = 1; n <= 10; n += 3) {
    for (int level : {1, 2, 4}) {
      for (int d : {0, 1, 3}) {
        for (Stage2Reading r : {Stage2Reading::kOverlapBand, Stage2Reading::kPaperText}) {
          StreamingConfig cfg = config_200hz();
          cfg.cascade.wavelet = "db" + std::to_string(n);
          cfg.cascade.gyro_level = level;
          cfg.cascade.accel_level = level + 1;
          cfg.cascade.threshold_levels = d;
          cfg.cascade.stage2 = r;
          cfg.cascade.sigma_window_s = 0.5;
          cfg.max_delay_s = 100.0;
          StreamingDenoiser s(cfg);
          const auto in = test::imu_like(s.min_samples() + 301, 200.0, static_cast<unsigned>(runs));
          const auto out = run_stream(s, in, 5);
          EXPECT_LE(max_diff(out, cascade_denoise(in, batch_of(cfg))), 1e-9)
              << cfg.cascade.wavelet << " L " << level << " d " << d << " " << to_string(r);
          ++runs;
        }
      }
    }
  }
  EXPECT_EQ(runs, 72);
}
