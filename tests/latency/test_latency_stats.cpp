// Exact statistics of `tadds latency` on synthetic data: percentiles (nearest rank), summary,
// histogram bin counts, and the outputs built from them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

#include "tadds/core/error.hpp"
#include "tadds/latency/report.hpp"
#include "tadds/latency/stats.hpp"
#include "test_util.hpp"

namespace tadds {
namespace {

using latency::Histogram;
using latency::percentile_rank;
using latency::summarize;

using tadds::test::error_of;

std::vector<double> one_to(int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), 1.0);
  return v;
}

TEST(Percentile, NearestRankOnOneToThousand) {
  const auto v = one_to(1000);
  EXPECT_EQ(latency::percentile_sorted(v, 0.0), 1.0);
  EXPECT_EQ(latency::percentile_sorted(v, 50.0), 500.0);
  EXPECT_EQ(latency::percentile_sorted(v, 90.0), 900.0);
  EXPECT_EQ(latency::percentile_sorted(v, 99.0), 990.0);
  // 99.9 * 1000 / 100 is 999.0000000000001 in floating point; the integer rank is exactly 999.
  EXPECT_EQ(latency::percentile_sorted(v, 99.9), 999.0);
  EXPECT_EQ(latency::percentile_sorted(v, 100.0), 1000.0);
}

TEST(Percentile, RanksRoundUp) {
  EXPECT_EQ(percentile_rank(10, 50.0), 5U);
  EXPECT_EQ(percentile_rank(11, 50.0), 6U);  // ceil(5.5)
  EXPECT_EQ(percentile_rank(3, 99.0), 3U);   // ceil(2.97)
  EXPECT_EQ(percentile_rank(1, 50.0), 1U);
  EXPECT_EQ(percentile_rank(7, 0.0), 1U);
  EXPECT_EQ(percentile_rank(100000, 99.999), 99999U);
  EXPECT_EQ(percentile_rank(1000, 99.99), 1000U);  // ceil(999.9)
  EXPECT_EQ(percentile_rank(200, 0.5), 1U);
  EXPECT_EQ(percentile_rank(200, 1.0), 2U);
}

TEST(Percentile, BadInputIsAnError) {
  EXPECT_NE(error_of([] { percentile_rank(0, 50.0); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { percentile_rank(5, 100.5); }).find("outside"), std::string::npos);
  EXPECT_NE(error_of([] { percentile_rank(5, -1.0); }).find("outside"), std::string::npos);
  EXPECT_NE(error_of([] { percentile_rank(5, std::nan("")); }).find("outside"), std::string::npos);
}

TEST(Summary, ExactOnAKnownSet) {
  // Mean 5, sum of squared deviations 32: sample stdev sqrt(32/7).
  const auto s = summarize({9, 2, 5, 4, 4, 7, 4, 5});
  EXPECT_EQ(s.count, 8U);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_EQ(s.p50, 4.0);  // sorted 2 4 4 4 5 5 7 9: rank 4
  EXPECT_EQ(s.p90, 9.0);  // rank ceil(7.2) = 8
  EXPECT_EQ(s.p99, 9.0);
  EXPECT_EQ(s.p999, 9.0);
  EXPECT_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.stdev, std::sqrt(32.0 / 7.0));
}

TEST(Summary, OneToThousandShuffled) {
  auto v = one_to(1000);
  std::mt19937 rng(42);
  std::shuffle(v.begin(), v.end(), rng);
  const auto s = summarize(v);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.p50, 500.0);
  EXPECT_EQ(s.p90, 900.0);
  EXPECT_EQ(s.p99, 990.0);
  EXPECT_EQ(s.p999, 999.0);
  EXPECT_EQ(s.max, 1000.0);
  EXPECT_EQ(s.mean, 500.5);
  // Sample variance of 1..n is n(n+1)/12.
  EXPECT_DOUBLE_EQ(s.stdev, std::sqrt(1000.0 * 1001.0 / 12.0));
}

TEST(Summary, SingleValueHasZeroStdev) {
  const auto s = summarize({42.5});
  EXPECT_EQ(s.p50, 42.5);
  EXPECT_EQ(s.p999, 42.5);
  EXPECT_EQ(s.stdev, 0.0);
}

TEST(Summary, RejectsEmptyAndNonFinite) {
  EXPECT_NE(error_of([] { summarize({}, "case X"); }).find("case X: no values"), std::string::npos);
  const auto e = error_of([] { summarize({1.0, std::numeric_limits<double>::infinity(), 3.0}, "case Y"); });
  EXPECT_NE(e.find("case Y"), std::string::npos) << e;
  EXPECT_NE(e.find("index 1"), std::string::npos) << e;
  EXPECT_NE(error_of([] { summarize({std::nan("")}); }).find("not finite"), std::string::npos);
}

TEST(Histogram, LinearBinsCountExactly) {
  auto h = Histogram::linear(0.0, 10.0, 5);  // [0,2) [2,4) [4,6) [6,8) [8,10)
  ASSERT_EQ(h.edges(), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  h.add({-0.5, 0.0, 1.999, 2.0, 3.0, 5.0, 7.5, 8.0, 9.99, 10.0, 11.0, 4.0});
  EXPECT_EQ(h.counts(), (std::vector<std::uint64_t>{2, 2, 2, 1, 2}));
  EXPECT_EQ(h.underflow(), 1U);  // -0.5
  EXPECT_EQ(h.overflow(), 2U);   // 10 (upper edge is exclusive) and 11
  EXPECT_EQ(h.total(), 12U);
}

TEST(Histogram, ValuesOnEdgesGoToTheUpperBin) {
  Histogram h({1.0, 10.0, 100.0, 1000.0});
  h.add({1.0, 10.0, 100.0, 999.0, 9.999});
  EXPECT_EQ(h.counts(), (std::vector<std::uint64_t>{2, 1, 2}));
  EXPECT_EQ(h.underflow(), 0U);
  EXPECT_EQ(h.overflow(), 0U);
}

TEST(Histogram, LogSpacedEdges) {
  const auto h = Histogram::log_spaced(100.0, 1e10, 10);
  ASSERT_EQ(h.edges().size(), 81U);  // 8 decades * 10 bins + 1
  EXPECT_EQ(h.edges().front(), 100.0);
  EXPECT_NEAR(h.edges()[10], 1000.0, 1e-9);
  EXPECT_NEAR(h.edges()[5], 100.0 * std::sqrt(10.0), 1e-9);
  EXPECT_GE(h.edges().back(), 1e10 * (1 - 1e-12));
}

TEST(Histogram, BadEdgesAreAnError) {
  EXPECT_NE(error_of([] { Histogram({1.0}); }).find("at least 2"), std::string::npos);
  EXPECT_NE(error_of([] { Histogram({1.0, 3.0, 2.0}); }).find("edge 2"), std::string::npos);
  EXPECT_NE(error_of([] { Histogram({1.0, 1.0}); }).find("increase"), std::string::npos);
  EXPECT_NE(error_of([] { Histogram::log_spaced(0.0, 10.0, 3); }).find("0 < lo"), std::string::npos);
  Histogram h({0.0, 1.0});
  EXPECT_NE(error_of([&] { h.add(std::nan("")); }).find("not finite"), std::string::npos);
}

TEST(Histogram, RenderShowsOnlyTheOccupiedRange) {
  Histogram h({0, 1000, 2000, 3000, 4000, 5000});
  h.add({1500, 1600, 2500});
  const std::string t = latency::render_histogram(h, 1e3, "us", 10);
  EXPECT_EQ(t.find("0 - 1"), std::string::npos) << t;  // empty bin before the first count
  EXPECT_NE(t.find("1 - 2"), std::string::npos) << t;
  EXPECT_NE(t.find("##########"), std::string::npos) << t;  // the peak bin fills the width
  EXPECT_EQ(t.find("4 - 5"), std::string::npos) << t;       // empty bin after the last count
}

// ---- analysis of a store and the outputs ----

latency::CaseInfo info(const std::string& name, latency::Role role = latency::Role::matrix) {
  latency::CaseInfo i;
  i.name = name;
  i.role = role;
  i.type = "test";
  i.payload_bytes = 88;
  i.transport = "test";
  return i;
}

// A store filled by hand: rtt of measured sample k is 2*(k+1) us, every 10th is lost.
std::shared_ptr<latency::SampleStore> synthetic_store(int measured, std::int64_t rtt_scale_ns = 2000) {
  auto s = std::make_shared<latency::SampleStore>(static_cast<std::uint64_t>(measured + 3));
  std::uint64_t q = s->begin_send(latency::Phase::handshake, 0, 1000);
  s->set_sent(q, 1000, 1100, true);
  s->mark_received(q, 5000);
  for (int w = 0; w < 2; ++w) {
    q = s->begin_send(latency::Phase::warmup, 0, 10'000 + w);
    s->set_sent(q, 10'000 + w, 10'100 + w, true);
    s->mark_received(q, 1'000'000'000);  // huge: must not reach the statistics
  }
  for (int k = 0; k < measured; ++k) {
    const std::int64_t t = 1'000'000 * (k + 1);
    q = s->begin_send(latency::Phase::measured, 0, t);
    s->set_sent(q, t + 7, t + 107, k != 5);
    if (k % 10 != 9) s->mark_received(q, t + rtt_scale_ns * (k + 1));
  }
  return s;
}

TEST(Analyze, CountsPhasesLossesAndExactLatency) {
  auto store = synthetic_store(100);
  const auto st = latency::analyze(*store, info("c"), Histogram::linear(0, 200'000, 20));
  EXPECT_EQ(st.handshakes, 1U);
  EXPECT_EQ(st.warmup, 2U);
  EXPECT_EQ(st.sent, 100U);
  EXPECT_EQ(st.received, 90U);
  EXPECT_EQ(st.lost, 10U);
  EXPECT_EQ(st.send_failures, 1U);
  ASSERT_TRUE(st.latency_ns.has_value());
  // one-way = rtt/2 = 1000*(k+1) ns over k with k % 10 != 9: 1..100 us without the multiples of 10.
  EXPECT_EQ(st.latency_ns->min, 1000.0);
  EXPECT_EQ(st.latency_ns->max, 99'000.0);
  EXPECT_EQ(st.latency_ns->count, 90U);
  // Sorted: 1..9, 11..19, ..., 91..99 us (9 per decade). p50 = rank 45 = 49 us, p90 = rank 81 = 89 us,
  // p99 = rank ceil(89.1) = 90 = 99 us.
  EXPECT_EQ(st.latency_ns->p50, 49'000.0);
  EXPECT_EQ(st.latency_ns->p90, 89'000.0);
  EXPECT_EQ(st.latency_ns->p99, 99'000.0);
  EXPECT_EQ(st.latency_ns->mean, 50'000.0);
  ASSERT_TRUE(st.send_lag_ns.has_value());
  EXPECT_EQ(st.send_lag_ns->p50, 7.0);
  EXPECT_EQ(st.send_call_ns->max, 100.0);
  EXPECT_EQ(st.histogram.total(), 90U);
  EXPECT_EQ(st.histogram.counts()[0], 9U);  // [0, 10 us): 1..9 us
}

TEST(Analyze, ScaleAndOffset) {
  auto store = synthetic_store(10);
  auto i = info("pipeline-like");
  i.latency_scale = 1.0;
  i.latency_offset_ns = 500.0;
  const auto st = latency::analyze(*store, i);
  EXPECT_EQ(st.latency_ns->min, 2000.0 - 500.0);
  EXPECT_EQ(st.latency_ns->max, 18'000.0 - 500.0);  // k = 9 is lost
}

TEST(Ratios, AgainstTheNamedBaselines) {
  std::vector<latency::CaseResult> cases(3);
  cases[0].info = info("case", latency::Role::tadds);
  cases[0].info.baseline_udp = "udp";
  cases[0].info.baseline_dds = "dds";
  cases[1].info = info("dds", latency::Role::baseline_dds);
  cases[1].info.baseline_udp = "udp";
  cases[2].info = info("udp", latency::Role::baseline_udp);
  cases[0].stats = latency::analyze(*synthetic_store(100, 6000), cases[0].info);
  cases[1].stats = latency::analyze(*synthetic_store(100, 4000), cases[1].info);
  cases[2].stats = latency::analyze(*synthetic_store(100, 2000), cases[2].info);
  latency::compute_ratios(cases);
  EXPECT_DOUBLE_EQ(*cases[0].ratio_p50_udp, 3.0);
  EXPECT_DOUBLE_EQ(*cases[0].ratio_p99_udp, 3.0);
  EXPECT_DOUBLE_EQ(*cases[0].ratio_p50_dds, 1.5);
  EXPECT_DOUBLE_EQ(*cases[1].ratio_p50_udp, 2.0);
  EXPECT_FALSE(cases[1].ratio_p50_dds.has_value());
  EXPECT_FALSE(cases[2].ratio_p50_udp.has_value());
  const auto j = latency::to_json(cases[0]);
  EXPECT_EQ(j["within_target"], false);  // 1.5 > 1.10
  EXPECT_EQ(j["ratios"]["p50_to_dds"], 1.5);
  const std::string table = latency::format_table(cases);
  EXPECT_NE(table.find("NOT met"), std::string::npos) << table;

  cases[0].info.baseline_dds = "missing";
  EXPECT_NE(error_of([&] { latency::compute_ratios(cases); }).find("'missing'"), std::string::npos);
}

/// Rounds of 3 measured samples each: one-way latency (rtt/2) of round k = p50s[k] + {-1, 0, +1} us.
std::shared_ptr<latency::SampleStore> round_store(const std::vector<double>& p50s_us) {
  auto s = std::make_shared<latency::SampleStore>(3 * p50s_us.size() + 1);
  const std::uint64_t w = s->begin_send(latency::Phase::warmup, 0, 0);
  s->mark_received(w, 1'000'000'000);  // a warm-up sample: not part of any round's p50
  for (std::size_t k = 0; k < p50s_us.size(); ++k) {
    for (int j = -1; j <= 1; ++j) {
      const std::int64_t t = 10'000'000 * static_cast<std::int64_t>(k + 1) + j;
      const std::uint64_t q = s->begin_send(latency::Phase::measured, static_cast<std::uint16_t>(k), t);
      s->set_sent(q, t, t + 10, true);
      s->mark_received(q, t + static_cast<std::int64_t>(2000.0 * (p50s_us[k] + j)));
    }
  }
  return s;
}

TEST(Ratios, PerRoundIntervalAndVerdict) {
  const auto make = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<latency::CaseResult> cases(2);
    cases[0].info = info("case", latency::Role::tadds);
    cases[0].info.baseline_dds = "dds";
    cases[1].info = info("dds", latency::Role::baseline_dds);
    cases[0].store = round_store(a);
    cases[1].store = round_store(b);
    for (auto& c : cases) c.stats = latency::analyze(*c.store, c.info);
    latency::compute_ratios(cases);
    return cases;
  };
  // per-round ratios 1.0, 1.2, 1.0, 1.2: geometric mean sqrt(1.2), interval from their logs
  // (mean m = ln(1.2)/2, sd s = ln(1.2)/sqrt(3), t(3) = 3.182): exp(m -/+ 3.182 s / 2)
  auto c = make({100, 120, 100, 120}, {100, 100, 100, 100});
  ASSERT_TRUE(c[0].p50_dds_by_round.has_value());
  const auto& r = *c[0].p50_dds_by_round;
  ASSERT_EQ(r.per_round.size(), 4U);
  EXPECT_DOUBLE_EQ(r.per_round[1], 1.2);
  const double m = std::log(1.2) / 2, sd = std::log(1.2) / std::sqrt(3.0);
  EXPECT_NEAR(r.geo_mean, std::sqrt(1.2), 1e-12);
  EXPECT_NEAR(r.lo, std::exp(m - 3.182 * sd / 2), 1e-12);
  EXPECT_NEAR(r.hi, std::exp(m + 3.182 * sd / 2), 1e-12);
  EXPECT_EQ(latency::target_verdict(c[0]), "undecided");  // [0.92, 1.29] straddles 1.10
  EXPECT_EQ(latency::to_json(c[0])["target_verdict"], "undecided");
  EXPECT_NE(latency::format_table(c).find("undecided"), std::string::npos);
  // tight rounds decide either way
  EXPECT_EQ(latency::target_verdict(make({101, 102, 101, 102}, {100, 100, 100, 100})[0]), "met");
  EXPECT_EQ(latency::target_verdict(make({130, 131, 130, 131}, {100, 100, 100, 100})[0]), "NOT met");
  // one round: no interval, the pooled ratio decides
  const auto one = make({105}, {100});
  EXPECT_EQ(one[0].p50_dds_by_round->per_round.size(), 1U);
  EXPECT_EQ(latency::target_verdict(one[0]), "met");
  // the baseline is not a tadds case: no verdict
  EXPECT_EQ(latency::target_verdict(one[1]), "");
}

std::string tmp_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("tadds_test_latency_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

TEST(Outputs, JsonCsvAndHistogramFiles) {
  std::vector<latency::CaseResult> cases(2);
  cases[0].info = info("a/b/c");
  cases[0].store = synthetic_store(20);
  cases[0].stats = latency::analyze(*cases[0].store, cases[0].info);
  cases[1].info = info("skipped-case");
  cases[1].status = "skipped";
  cases[1].reason = "cannot";
  const std::string d = tmp_dir();
  latency::write_summary_json(d + "/s.json", {{"kernel", "k"}}, {{"mode", "m"}}, cases);
  latency::write_raw_csv(d + "/raw.csv", cases);
  latency::write_histogram_csv(d + "/h.csv", cases);

  std::ifstream js(d + "/s.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["cases"].size(), 2U);
  EXPECT_EQ(j["environment"]["kernel"], "k");
  EXPECT_EQ(j["cases"][0]["samples"]["lost"], 2);
  EXPECT_EQ(j["cases"][0]["latency_ns"]["min"], 1000.0);
  EXPECT_EQ(j["cases"][1]["status"], "skipped");
  EXPECT_EQ(j["cases"][1]["latency_ns"], nullptr);

  std::ifstream raw(d + "/raw.csv");
  std::string line;
  std::getline(raw, line);
  EXPECT_EQ(line, "case,round,phase,seq,intended_ns,start_ns,sent_ns,recv_ns,rtt_ns,latency_ns,status");
  std::vector<std::string> rows;
  while (std::getline(raw, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 23U);  // 1 handshake + 2 warm-up + 20 measured; the skipped case has none
  EXPECT_EQ(rows[0], "a/b/c,0,handshake,0,1000,1000,1100,5000,4000,2000,ok");
  EXPECT_EQ(rows[3], "a/b/c,0,measured,3,1000000,1000007,1000107,1002000,2000,1000,ok");
  EXPECT_EQ(rows[12], "a/b/c,0,measured,12,10000000,10000007,10000107,,,,lost");

  std::ifstream h(d + "/h.csv");
  std::getline(h, line);
  EXPECT_EQ(line, "case,bin_lo_ns,bin_hi_ns,count");
  std::uint64_t total = 0;
  while (std::getline(h, line)) total += std::stoull(line.substr(line.rfind(',') + 1));
  EXPECT_EQ(total, 18U);
  std::filesystem::remove_all(d);
}

TEST(Outputs, UnwritablePathIsAnError) {
  std::vector<latency::CaseResult> none;
  EXPECT_NE(error_of([&] {
              latency::write_summary_json("/nonexistent-dir/x.json", {}, {}, none);
            }).find("/nonexistent-dir/x.json"),
            std::string::npos);
}

}  // namespace
}  // namespace tadds
