// The alignment participant (dds::AlignmentNode) against in-process publishers on loopback:
// the DDS result equals the offline pipeline's, several SIMUs align independently, bad samples,
// QoS mismatches, late joining, a restarted SIMU, a MINS outage and a lossy best-effort link.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "dds_test_util.hpp"
#include "tadds/config/calibration.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds {
using namespace std::chrono_literals;

namespace {

using core::s_to_ns;

using test::wait_until;

/// Scenario with `n` SIMU stations of clearly different mountings and lever arms.
sim::Scenario scenario_with(std::size_t n) {
  sim::Scenario sc = sim::default_scenario();
  const config::StationSpec base = sc.installation.stations.front();
  const core::Vec3 zeta0 = sc.simu.front().misalignment_rad;
  sc.simu.clear();
  sc.installation.stations.clear();
  for (std::size_t i = 0; i < n; ++i) {
    config::StationSpec s = base;
    s.sensor_id = static_cast<std::uint32_t>(i + 1);
    s.name = "station_" + std::to_string(i + 1);
    const double k = static_cast<double>(i % 4);  // mountings repeat every 4 stations (small angles)
    s.lever_arm_a_m = base.lever_arm_a_m + core::Vec3(0.5, -4.0, 0.2) * k;
    sim::StationTruth t;
    t.misalignment_rad = zeta0 + core::Vec3(0.5, -0.7, 1.2) * k * units::kDegToRad;
    sim::add_station(sc, s, t);
  }
  return sc;
}

struct SimRun {
  sim::Scenario sc;
  sim::SimResult r;
};

const SimRun& default_run() {
  static const SimRun run = [] {
    SimRun x;
    x.sc = sim::default_scenario();
    x.r = sim::simulate(x.sc, 7);
    return x;
  }();
  return run;
}

/// The scenario's installation with the paper's V&ATT at the paper's rates and this MINS wait.
config::Installation inst_of(const sim::Scenario& sc, double mins_wait_s) {
  config::Installation inst = sc.installation;
  for (auto& st : inst.stations) {
    st.filter.model = "vatt";
    st.filter.vel_rate_hz = 1.0;
    st.filter.att_rate_hz = 20.0;
    st.filter.propagation_step_s = 0.0;
    st.filter.mins_wait_s = mins_wait_s;
  }
  return inst;
}

pipeline::AlignerConfig config_of(const sim::Scenario& sc, std::uint32_t id, double mins_wait_s) {
  return config::aligner_config(inst_of(sc, mins_wait_s), id);
}

/// The offline pipeline on the same data (merged by stamp, MINS first at ties).
pipeline::AlignmentEstimate offline(const sim::SimResult& r, std::size_t station, const pipeline::AlignerConfig& c) {
  pipeline::Aligner a(c);
  const auto& imu = r.simu[station].imu;
  pipeline::run_offline(a, r.mins, imu);
  return a.estimate();
}

/// The publishing side: one participant, a MINS writer and one writer per SIMU.
struct Publishers {
  Publishers(const dds::TopicNames& t, const std::string& nav_profile, const std::string& imu_profile,
             const std::vector<std::uint32_t>& ids)
      : p(dds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback", test::test_domain_id()),
        mins(p, t.nav, nav_profile, 1) {
    for (std::uint32_t id : ids) simu[id] = std::make_unique<dds::SimuPublisher>(p, t.imu, imu_profile, id);
  }
  dds::Participant p;
  dds::MinsPublisher mins;
  std::map<std::uint32_t, std::unique_ptr<dds::SimuPublisher>> simu;
};

/// What publish() wrote.
struct Sent {
  std::uint64_t imu = 0, nav = 0;
};

struct PublishPlan {
  Sent* sent = nullptr;             ///< counts what was written, when set
  double from_s = 0.0, to_s = 1e9;  ///< only samples stamped in [from, to)
  std::function<bool(const core::NavSample&)> skip_nav;
  std::function<bool(std::uint32_t, const core::ImuIncrement&)> skip_imu;
  double speed = 0.0;  ///< 0: flat out
  bool nav = true;
};

/// Publishes the run's MINS and SIMU streams merged by stamp (MINS first at ties).
void publish(Publishers& pub, const sim::SimResult& r, const PublishPlan& plan) {
  struct Ev {
    core::TimeNs t;
    int kind;  // 0 nav, 1 imu
    std::size_t station, k;
  };
  std::vector<Ev> ev;
  const auto in = [&](core::TimeNs t) { return t >= s_to_ns(plan.from_s) && t < s_to_ns(plan.to_s); };
  if (plan.nav) {
    for (std::size_t k = 0; k < r.mins.size(); ++k)
      if (in(r.mins[k].stamp_ns)) ev.push_back({r.mins[k].stamp_ns, 0, 0, k});
  }
  for (std::size_t s = 0; s < r.simu.size(); ++s) {
    if (!pub.simu.count(r.simu[s].sensor_id)) continue;
    for (std::size_t k = 0; k < r.simu[s].imu.size(); ++k)
      if (in(r.simu[s].imu[k].stamp_ns)) ev.push_back({r.simu[s].imu[k].stamp_ns, 1, s, k});
  }
  std::stable_sort(ev.begin(), ev.end(),
                   [](const Ev& a, const Ev& b) { return a.t < b.t || (a.t == b.t && a.kind < b.kind); });
  const auto wall0 = std::chrono::steady_clock::now();
  const core::TimeNs t0 = ev.empty() ? 0 : ev.front().t;
  std::size_t written = 0;
  for (const Ev& e : ev) {
    // Flat out, as `--speed max` does: let the readers acknowledge every 256 samples.
    if (plan.speed <= 0.0 && ++written % 256 == 0) {
      pub.mins.writer().wait_for_acknowledgments(10s);
      for (auto& [id, p] : pub.simu) p->writer().wait_for_acknowledgments(10s);
    }
    if (plan.speed > 0.0) {
      std::this_thread::sleep_until(
          wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(e.t - t0) / plan.speed)));
    }
    if (e.kind == 0) {
      const auto& n = r.mins[e.k];
      if (plan.skip_nav && plan.skip_nav(n)) continue;
      ASSERT_TRUE(pub.mins.publish(n));
      if (plan.sent) ++plan.sent->nav;
    } else {
      const std::uint32_t id = r.simu[e.station].sensor_id;
      const auto& m = r.simu[e.station].imu[e.k];
      if (plan.skip_imu && plan.skip_imu(id, m)) continue;
      ASSERT_TRUE(pub.simu[id]->publish(m));
      if (plan.sent) ++plan.sent->imu;
    }
  }
}

struct Node {
  Node(const dds::TopicNames& t, const std::string& imu_reader, const std::string& nav_reader,
       const config::Installation& inst, std::vector<std::uint32_t> ids = {},
       const std::function<void(dds::AlignmentNodeConfig&)>& more = {}) {
    dds::AlignmentNodeConfig c;
    c.topics = t;
    c.profiles.imu_reader = imu_reader;
    c.profiles.nav_reader = nav_reader;
    c.installation = inst;
    c.sensor_ids = std::move(ids);
    if (more) more(c);
    c.on_state = [this](const pipeline::AlignmentEstimate& e) {
      std::lock_guard<std::mutex> lk(mu);
      states[e.sensor_id].push_back(e);
    };
    c.on_log = [this](pipeline::LogLevel, const std::string& m) {
      std::lock_guard<std::mutex> lk(mu);
      log += m + "\n";
    };
    node = std::make_unique<dds::AlignmentNode>(dds::QosProfiles::load(test::source_qos_file()), test::test_domain_id(),
                                                c);
  }
  std::string log_text() {
    std::lock_guard<std::mutex> lk(mu);
    return log;
  }
  std::vector<pipeline::AlignmentEstimate> of(std::uint32_t id) {
    std::lock_guard<std::mutex> lk(mu);
    return states[id];
  }
  std::mutex mu;
  std::map<std::uint32_t, std::vector<pipeline::AlignmentEstimate>> states;
  std::string log;
  std::unique_ptr<dds::AlignmentNode> node;
};

dds::TopicNames topics() {
  dds::TopicNames t;
  t.imu = test::unique_topic("tadds/imu");
  t.nav = test::unique_topic("tadds/nav");
  t.alignment = test::unique_topic("tadds/alignment");
  return t;
}

constexpr const char* kImuRel = "tadds.imu.reliable";
constexpr const char* kNavLossless = "tadds.nav.lossless";
std::string w(const char* base) {
  return std::string(base) + ".writer";
}
std::string rd(const char* base) {
  return std::string(base) + ".reader";
}

/// ζ error (truth ζ_stat + ζ_flex at the estimate's stamp minus the estimate) in arcmin.
core::Vec3 zeta_err_arcmin(const sim::SimResult& r, std::size_t station, const pipeline::AlignmentEstimate& e) {
  const auto t = r.simu_truth_at(station, core::ns_to_s(e.stamp_ns));
  return (t.zeta_stat_rad + t.zeta_flex_rad - e.zeta_rad) / units::kArcminToRad;
}

void wait_all_taken(dds::AlignmentNode& n, std::uint64_t imu, std::uint64_t nav) {
  ASSERT_TRUE(wait_until(
      [&] {
        const auto c = n.counters();
        return c.imu_received >= imu && c.nav_received >= nav;
      },
      30s))
      << "taken imu " << n.counters().imu_received << "/" << imu << ", nav " << n.counters().nav_received << "/" << nav;
}

/// Waits until the node has taken `imu_fraction` of the IMU samples sent (best effort may lose a
/// few on a loaded machine), then until its queues are empty: samples still in flight are waited
/// for, not slept past.
void wait_delivered(dds::AlignmentNode& n, const Sent& s, double imu_fraction) {
  const auto want = static_cast<std::uint64_t>(imu_fraction * static_cast<double>(s.imu));
  // Gives up once nothing more has arrived for 3 s: what is lost is lost, no need to wait 30 s.
  std::uint64_t seen = 0;
  auto moved = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_until(
      [&] {
        const auto now = std::chrono::steady_clock::now();
        const std::uint64_t got = n.counters().imu_received;
        if (got != seen) seen = got, moved = now;
        return got >= want || now - moved > 3s;
      },
      30s));
  ASSERT_GE(n.counters().imu_received, want) << "taken imu " << n.counters().imu_received << " of " << s.imu << " sent";
  ASSERT_TRUE(n.wait_idle(10s));
}

}  // namespace

TEST(AlignmentNode, ReliableRunEqualsOfflinePipeline) {
  const SimRun& run = default_run();
  const auto cfg = config_of(run.sc, 1, 1e6);
  const auto ref = offline(run.r, 0, cfg);
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6));
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  publish(pub, run.r, {});
  wait_all_taken(*node.node, run.r.simu[0].imu.size(), run.r.mins.size());
  node.node->finish();
  const auto got = node.node->latest(1);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->stamp_ns, ref.stamp_ns);
  EXPECT_EQ(got->imu_samples, ref.imu_samples);
  EXPECT_EQ(got->vel_updates, ref.vel_updates);
  EXPECT_EQ(got->att_updates, ref.att_updates);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got->zeta_rad[i], ref.zeta_rad[i], 1e-9);
    EXPECT_NEAR(got->zeta_sigma_rad[i], ref.zeta_sigma_rad[i], 1e-9);
    EXPECT_NEAR(got->phi_rad[i], ref.phi_rad[i], 1e-9);
    EXPECT_NEAR(got->gyro_bias_b_radps[i], ref.gyro_bias_b_radps[i], 1e-9);
    EXPECT_NEAR(got->accel_bias_b_mps2[i], ref.accel_bias_b_mps2[i], 1e-9);
    EXPECT_NEAR(got->lever_arm_err_a_m[i], ref.lever_arm_err_a_m[i], 1e-9);
  }
  EXPECT_NEAR(got->q_ab.angularDistance(ref.q_ab), 0.0, 1e-9);
  EXPECT_EQ(node.node->counters().publisher_restarts, 0u);
  EXPECT_GT(node.node->counters().states_published, 900u);  // 10 Hz over 96 s
  // A reliable IMU profile is a replay: the node keeps no deadline of its own on it.
  EXPECT_EQ(node.node->counters().deadline_missed, 0u);
}

TEST(AlignmentNode, TwoNodesShareTheSimusAndEachReceivesOnlyItsOwnSensors) {
  // Sensors 1..3 on the network; one node aligns {1, 3}, the other {2}: through the content filter
  // each takes exactly its own sensors' samples (nothing of the others is delivered, so none is
  // counted as unknown), and each result equals its station aligned offline.
  const sim::Scenario sc = scenario_with(3);
  const sim::SimResult r = sim::simulate(sc, 11);
  const auto t = topics();
  Node a(t, rd(kImuRel), rd(kNavLossless), inst_of(sc, 1e6), {1, 3});
  Node b(t, rd(kImuRel), rd(kNavLossless), inst_of(sc, 1e6), {2});
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1, 2, 3});
  for (auto& [id, p] : pub.simu) ASSERT_TRUE(p->writer().wait_for_readers(2, 10s));
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(2, 10s));
  PublishPlan plan;
  plan.speed = 100.0;
  publish(pub, r, plan);
  const std::uint64_t n = r.simu[0].imu.size();
  wait_all_taken(*a.node, 2 * n, r.mins.size());
  wait_all_taken(*b.node, n, r.mins.size());
  ASSERT_TRUE(a.node->wait_idle(10s));
  ASSERT_TRUE(b.node->wait_idle(10s));
  a.node->finish();
  b.node->finish();
  EXPECT_EQ(a.node->counters().imu_received, 2 * n);
  EXPECT_EQ(b.node->counters().imu_received, n);
  EXPECT_EQ(a.node->counters().unknown_sensor, 0u);
  EXPECT_EQ(b.node->counters().unknown_sensor, 0u);
  EXPECT_EQ(a.node->sensors(), (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(b.node->sensors(), (std::vector<std::uint32_t>{2}));
  for (std::uint32_t id : {1u, 2u, 3u}) {
    const auto e = (id == 2 ? b : a).node->latest(id);
    ASSERT_TRUE(e.has_value()) << id;
    const auto ref = offline(r, id - 1, config_of(sc, id, 1e6));
    EXPECT_NEAR((e->zeta_rad - ref.zeta_rad).norm(), 0.0, 1e-9) << id;
  }
}

TEST(AlignmentNode, SensorFilterExpressionGroupsRuns) {
  EXPECT_EQ(dds::sensor_filter_expression({}), "");
  EXPECT_EQ(dds::sensor_filter_expression({7}), "7");
  EXPECT_EQ(dds::sensor_filter_expression({5, 1, 2, 3, 9, 10, 3}), "1-3,5,9-10");
  // A filter that is not ids and ranges is refused, naming it.
  dds::Participant p(dds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback",
                     test::test_domain_id());
  auto* t = p.topic<tadds::ImuSample>(test::unique_topic("tadds/imu"));
  for (const char* bad : {"3-1", "x", "1,,2"}) {
    const std::string e = test::error_of([&] { p.filtered_topic(t, bad); });
    EXPECT_NE(e.find("cannot create the sensor_id filter '" + std::string(bad) + "'"), std::string::npos) << e;
  }
  EXPECT_NE(p.filtered_topic(t, "1-3,5"), nullptr);
}

TEST(AlignmentNode, ThreeSimusAlignToTheirOwnTruth) {
  const sim::Scenario sc = scenario_with(3);
  const sim::SimResult r = sim::simulate(sc, 11);
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(sc, 1e6));
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1, 2, 3});
  for (auto& [id, p] : pub.simu) ASSERT_TRUE(p->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  PublishPlan plan;
  plan.speed = 100.0;
  publish(pub, r, plan);
  wait_all_taken(*node.node, 3 * r.simu[0].imu.size(), r.mins.size());
  node.node->finish();
  ASSERT_EQ(node.node->sensors(), (std::vector<std::uint32_t>{1, 2, 3}));
  for (std::size_t s = 0; s < 3; ++s) {
    const auto e = node.node->latest(static_cast<std::uint32_t>(s + 1));
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->sensor_id, s + 1);
    const core::Vec3 err = zeta_err_arcmin(r, s, *e);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(std::abs(err[i]), 2.0) << "sensor " << s + 1 << " axis " << i;
      // Each sensor's own truth, not another's: the stations differ by degrees.
      const auto other = zeta_err_arcmin(r, (s + 1) % 3, *e);  // (stations 1..3 differ)
      EXPECT_GT(other.cwiseAbs().maxCoeff(), 20.0);
    }
    // Same as the offline pipeline of that station alone: the instances are independent.
    const auto ref = offline(r, s, config_of(sc, static_cast<std::uint32_t>(s + 1), 1e6));
    EXPECT_NEAR((e->zeta_rad - ref.zeta_rad).norm(), 0.0, 1e-9);
  }
}

TEST(AlignmentNode, OnTheZeroCopyProfilesEachSimuHasItsOwnTopicAndAlignsAsOffline) {
  // Data sharing ON in the IMU profiles: the SIMUs write ImuStreamSample from loans on
  // <imu>/<sensor_id>, the node reads one topic per station of its installation.
  const sim::Scenario sc = scenario_with(3);
  const sim::SimResult r = sim::simulate(sc, 11);
  const auto t = topics();
  Node node(t, "tadds.imu.zero_copy.reader", rd(kNavLossless), inst_of(sc, 1e6));
  Publishers pub(t, w(kNavLossless), "tadds.imu.zero_copy.writer", {1, 2, 3});
  for (auto& [id, p] : pub.simu) {
    EXPECT_EQ(p->topic(), dds::imu_stream_topic(t.imu, id));
    EXPECT_TRUE(p->writer().loans());
    ASSERT_TRUE(p->writer().wait_for_readers(1, 10s)) << p->topic();
  }
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  EXPECT_EQ(node.node->imu_writers(), 3);
  PublishPlan plan;
  plan.speed = 100.0;
  publish(pub, r, plan);
  wait_all_taken(*node.node, 3 * r.simu[0].imu.size(), r.mins.size());

  // A sample whose sensor_id is not its topic's is skipped and said once.
  dds::Writer<tadds::ImuStreamSample> stray(pub.p, dds::imu_stream_topic(t.imu, 2), "tadds.imu.zero_copy.writer");
  ASSERT_TRUE(stray.wait_for_readers(1, 10s));
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(stray.emplace([&](tadds::ImuStreamSample& m) { dds::to_msg(r.simu[1].imu.back(), 5, m); }));
  ASSERT_TRUE(wait_until([&] { return node.node->counters().unknown_sensor >= 3; }, 10s));
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();

  for (auto& [id, p] : pub.simu) EXPECT_EQ(p->writer().loaned_writes(), r.simu[id - 1].imu.size());
  EXPECT_EQ(node.node->counters().unknown_sensor, 3u);
  const std::string log = node.log_text();
  EXPECT_NE(log.find(fmt::format("topic '{}': a sample names sensor_id 5, not 2", dds::imu_stream_topic(t.imu, 2))),
            std::string::npos)
      << log;
  ASSERT_EQ(node.node->sensors(), (std::vector<std::uint32_t>{1, 2, 3}));
  for (std::size_t s = 0; s < 3; ++s) {
    const auto e = node.node->latest(static_cast<std::uint32_t>(s + 1));
    ASSERT_TRUE(e.has_value());
    const auto ref = offline(r, s, config_of(sc, static_cast<std::uint32_t>(s + 1), 1e6));
    EXPECT_EQ(e->imu_samples, ref.imu_samples);
    EXPECT_NEAR((e->zeta_rad - ref.zeta_rad).norm(), 0.0, 1e-9) << "sensor " << s + 1;
  }
}

TEST(AlignmentNode, TwelveSimusEveryKeyedInstanceIsServedAndPublished) {
  // More SIMUs than Fast DDS's default of 10 instances per reader/writer: the profiles raise it.
  sim::Scenario sc = scenario_with(12);
  sc.flight.segments.resize(1);  // 10 s straight: enough to start every filter
  const sim::SimResult r = sim::simulate(sc, 3);
  const auto t = topics();
  Node node(t, "tadds.imu.reader", rd(kNavLossless), inst_of(sc, 1.0));
  dds::Participant sub(dds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback",
                       test::test_domain_id());
  std::mutex mu;
  std::map<std::uint32_t, std::uint64_t> received;
  dds::Reader<tadds::AlignmentState> states(sub, t.alignment, "tadds.alignment.reader",
                                            [&](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) {
                                              std::lock_guard<std::mutex> lk(mu);
                                              ++received[m.sensor_id()];
                                            });
  std::vector<std::uint32_t> ids;
  for (const auto& s : sc.simu) ids.push_back(s.sensor_id);
  Publishers pub(t, w(kNavLossless), "tadds.imu.writer", ids);
  for (auto& [id, p] : pub.simu) ASSERT_TRUE(p->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  Sent sent;
  PublishPlan plan;
  plan.sent = &sent;
  plan.speed = 20.0;
  publish(pub, r, plan);
  wait_delivered(*node.node, sent, 0.99);
  node.node->finish();
  EXPECT_EQ(node.node->sensors().size(), 12u);
  EXPECT_EQ(node.node->counters().write_failures, 0u);
  EXPECT_EQ(node.node->counters().samples_rejected, 0u);
  for (std::uint32_t id : ids) {
    const auto e = node.node->latest(id);
    ASSERT_TRUE(e.has_value()) << id;
    EXPECT_GT(e->vel_updates, 5u) << id;
  }
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> lk(mu);
        return received.size() == 12;
      },
      10s));
}

TEST(AlignmentNode, BadSamplesAreCountedAndSkippedFilterUnharmed) {
  const SimRun& run = default_run();
  const auto cfg = config_of(run.sc, 1, 1e6);
  const auto ref = offline(run.r, 0, cfg);
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless),
            inst_of(run.sc, 1e6));  // every station: 99 is unknown to the installation
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1, 99});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  const auto& imu = run.r.simu[0].imu;
  std::size_t bad = 0, unknown = 0;
  PublishPlan plan;
  plan.skip_imu = [&](std::uint32_t id, const core::ImuIncrement& m) {
    if (id != 1) return true;
    const std::size_t k = static_cast<std::size_t>(&m - imu.data());
    EXPECT_TRUE(pub.simu[1]->publish(m));
    if (k % 2000 == 1000) {  // after sample k: a NaN, a duplicate, one from the past, an unknown sensor
      core::ImuIncrement nan = m;
      nan.seq = m.seq + 1000000;
      nan.stamp_ns = m.stamp_ns + 1;
      nan.dtheta_b_rad.x() = std::nan("");
      EXPECT_TRUE(pub.simu[1]->publish(nan));
      EXPECT_TRUE(pub.simu[1]->publish(m));  // duplicate
      core::ImuIncrement back = imu[k - 10];
      back.seq = m.seq + 2000000;
      EXPECT_TRUE(pub.simu[1]->publish(back));
      EXPECT_TRUE(pub.simu[99]->publish(m));
      bad += 3;
      ++unknown;
    }
    return true;  // published above
  };
  publish(pub, run.r, plan);
  wait_all_taken(*node.node, imu.size() + bad + unknown, run.r.mins.size());
  node.node->finish();
  const auto got = node.node->latest(1);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->bad_samples, bad);
  EXPECT_EQ(node.node->counters().unknown_sensor, unknown);
  EXPECT_NE(node.log_text().find("sensor_id 99 is not aligned here"), std::string::npos) << node.log_text();
  EXPECT_EQ(got->imu_samples, ref.imu_samples);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got->zeta_rad[i], ref.zeta_rad[i], 1e-9);
  bool flagged = false;
  for (const auto& e : node.of(1)) flagged = flagged || (e.health & pipeline::kHealthBadInput);
  EXPECT_TRUE(flagged);
}

TEST(AlignmentNode, IncompatibleQosIsReportedByName) {
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(default_run().sc, 1e6));
  Publishers pub(t, "tadds.nav.writer", "tadds.imu.writer", {1});  // best-effort IMU writer
  ASSERT_TRUE(wait_until([&] { return node.node->counters().incompatible_qos >= 1; }, 10s));
  const std::string log = node.log_text();
  EXPECT_NE(log.find("RELIABILITY"), std::string::npos) << log;
  EXPECT_NE(log.find(t.imu), std::string::npos) << log;
  EXPECT_EQ(node.node->imu_writers(), 0);
  EXPECT_EQ(node.node->nav_writers(), 1);  // nav profiles are compatible (reliable both)
}

TEST(AlignmentNode, LateJoinerGetsTheLatestNavigationAndAligns) {
  const SimRun& run = default_run();
  const auto t = topics();
  Publishers pub(t, "tadds.nav.writer", w(kImuRel), {1});
  PublishPlan first;
  first.to_s = 10.0;
  first.skip_imu = [](std::uint32_t, const core::ImuIncrement&) { return true; };
  publish(pub, run.r, first);  // 10 s of MINS with nobody listening
  Node node(t, rd(kImuRel), "tadds.nav.reader", inst_of(run.sc, 1e6));
  // Transient local: the latest solution arrives without anything new being published.
  ASSERT_TRUE(wait_until([&] { return node.node->counters().nav_received >= 1; }, 10s));
  EXPECT_EQ(node.node->counters().nav_received, 1u);
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  Sent sent;
  PublishPlan rest;
  rest.sent = &sent;
  rest.from_s = 10.0;
  rest.speed = 50.0;  // keep-last-1 navigation: pace it so the reader keeps up
  publish(pub, run.r, rest);
  wait_delivered(*node.node, sent, 1.0);  // reliable IMU
  node.node->finish();
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(e->vel_updates, 60u);
  const core::Vec3 err = zeta_err_arcmin(run.r, 0, *e);
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 3.0) << err.transpose();
}

TEST(AlignmentNode, MinsStoppedFiveSecondsFlagsCoastsAndRecovers) {
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1.0));
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  PublishPlan plan;
  plan.skip_nav = [](const core::NavSample& n) { return n.stamp_ns >= s_to_ns(40.0) && n.stamp_ns < s_to_ns(45.0); };
  // Streams in step, as live. The node waits mins_wait_s = 1 s of SIMU time for MINS data before it
  // coasts: at 25x that is 40 ms of wall time a loaded machine may delay the MINS stream by (at 100x,
  // 10 ms, it failed once in a parallel ctest run).
  plan.speed = 25.0;
  publish(pub, run.r, plan);
  wait_all_taken(*node.node, run.r.simu[0].imu.size(), run.r.mins.size() - 500);
  node.node->finish();
  bool stale_in_gap = false, stale_after = false;
  for (const auto& e : node.of(1)) {
    const double ts = core::ns_to_s(e.stamp_ns);
    if (ts > 41.5 && ts < 44.5 && (e.health & pipeline::kHealthMinsStale)) stale_in_gap = true;
    if (ts > 48.0 && (e.health & pipeline::kHealthMinsStale)) stale_after = true;
  }
  EXPECT_TRUE(stale_in_gap);
  EXPECT_FALSE(stale_after);
  const auto c = node.node->aligner_counters(1);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(c->coast_samples, 500u);  // ~4 s at 200 Hz
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(zeta_err_arcmin(run.r, 0, *e).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_TRUE(e->health & pipeline::kHealthConverged);
}

TEST(AlignmentNode, BestEffortWithDroppedSamplesConvergesAndReportsGaps) {
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, "tadds.imu.reader", rd(kNavLossless), inst_of(run.sc, 1.0));
  Publishers pub(t, w(kNavLossless), "tadds.imu.writer", {1});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t dropped = 0;
  Sent sent;
  PublishPlan plan;
  plan.sent = &sent;
  plan.speed = 10.0;  // as in DefaultImuProfileDeadlineIsKeptByTheNode: no loss beyond the dropped ones
  plan.skip_imu = [&](std::uint32_t, const core::ImuIncrement& m) {
    // Once, the link stalls for 60 ms of wall time (stamps continue): the 15 ms deadline is missed.
    if (m.stamp_ns == s_to_ns(50.0)) std::this_thread::sleep_for(60ms);
    const bool d = u(rng) < 0.05;
    dropped += d;
    return d;
  };
  publish(pub, run.r, plan);
  wait_delivered(*node.node, sent, 0.99);
  node.node->finish();
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(dropped, 700u);
  EXPECT_GE(e->imu_gaps, dropped / 2) << "gaps reported " << e->imu_gaps << " of " << dropped << " dropped";
  EXPECT_LT(zeta_err_arcmin(run.r, 0, *e).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_TRUE(e->health & pipeline::kHealthConverged);
  // The stall is flagged right after it; the end of the stream (another missed deadline) is not.
  EXPECT_GE(node.node->counters().deadline_missed, 1u);
  bool flagged = false;
  for (const auto& x : node.of(1)) {
    const double ts = core::ns_to_s(x.stamp_ns);
    if (ts >= 50.0 && ts < 52.0 && (x.health & pipeline::kHealthDeadlineMissed)) flagged = true;
  }
  EXPECT_TRUE(flagged);
  EXPECT_FALSE(e->health & pipeline::kHealthDeadlineMissed);
  // Fast DDS reports this profile's QoS deadline; the node does not keep a second one.
  EXPECT_EQ(node.log_text().find("supervised by the node"), std::string::npos);
}

TEST(AlignmentNode, DefaultImuProfileDeadlineIsKeptByTheNode) {
  // The default IMU profile has no QoS deadline (Fast DDS's per-sample deadline timers are its
  // main latency cost); the node keeps the 3-period deadline itself and reports it the same way.
  const SimRun& run = default_run();
  const auto t = topics();
  const dds::ProfileNames n;
  Node node(t, n.imu_reader, rd(kNavLossless), inst_of(run.sc, 1.0));
  Publishers pub(t, w(kNavLossless), n.imu_writer, {1});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  Sent sent;
  PublishPlan plan;
  plan.sent = &sent;
  // 0.5 ms of wall time between SIMU samples (the deadline is 3 x dt_s = 15 ms): slow enough that a
  // reader thread held off for 120 ms on a loaded 2-core machine loses nothing of its 256-sample
  // history (at 0.25 ms a hold-off of about 125 ms during a full CI run lost 1.3 %).
  plan.speed = 10.0;
  plan.skip_imu = [&](std::uint32_t, const core::ImuIncrement& m) {
    if (m.stamp_ns == s_to_ns(50.0)) std::this_thread::sleep_for(60ms);  // the link stalls once
    return false;
  };
  publish(pub, run.r, plan);
  wait_delivered(*node.node, sent, 0.99);
  node.node->finish();
  EXPECT_GE(node.node->counters().deadline_missed, 1u);
  const std::string log = node.log_text();
  EXPECT_NE(log.find("sensor 1: no sample for"), std::string::npos) << log;
  EXPECT_NE(log.find("supervised by the node"), std::string::npos) << log;
  bool flagged = false;
  for (const auto& x : node.of(1)) {
    const double ts = core::ns_to_s(x.stamp_ns);
    if (ts >= 50.0 && ts < 52.0 && (x.health & pipeline::kHealthDeadlineMissed)) flagged = true;
  }
  EXPECT_TRUE(flagged);
  // The end of the stream is reported (counted, logged) but does not degrade the last state.
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_FALSE(e->health & pipeline::kHealthDeadlineMissed);
  EXPECT_TRUE(e->health & pipeline::kHealthConverged);
}

TEST(AlignmentNode, NodeDeadlineConfigErrorsAreNamed) {
  dds::AlignmentNodeConfig c;
  c.topics = topics();
  c.installation = config::default_installation();
  c.imu_deadline_periods = -1.0;
  try {
    dds::AlignmentNode node(dds::QosProfiles::load(test::source_qos_file()), test::test_domain_id(), c);
    FAIL() << "a negative imu_deadline_periods was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("imu_deadline_periods"), std::string::npos) << e.what();
  }
}

TEST(AlignmentNode, RestartedSimuPublisherRestartsItsAlignment) {
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6));
  auto pub = std::make_unique<Publishers>(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  ASSERT_TRUE(pub->simu[1]->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub->mins.writer().wait_for_readers(1, 10s));
  PublishPlan a;
  a.to_s = 30.0;
  a.speed = 100.0;
  publish(*pub, run.r, a);
  ASSERT_TRUE(pub->simu[1]->writer().wait_for_acknowledgments(10s))
      << "rejected " << node.node->counters().samples_rejected << " lost " << node.node->counters().samples_lost
      << " taken " << node.node->counters().imu_received;
  ASSERT_TRUE(pub->mins.writer().wait_for_acknowledgments(10s));
  // The SIMU process dies: its writer goes; a new process (new GUID) publishes from 35 s on,
  // while the MINS continues without a break.
  auto simu2 = std::make_unique<Publishers>(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  pub->simu.clear();
  ASSERT_TRUE(simu2->simu[1]->writer().wait_for_readers(1, 10s));
  PublishPlan nav_gap;  // MINS for [30, 35) from the first publisher
  nav_gap.from_s = 30.0;
  nav_gap.to_s = 35.0;
  publish(*pub, run.r, nav_gap);
  const auto before = node.node->latest(1);
  ASSERT_TRUE(before.has_value());
  // From 35 s: MINS from the first participant, SIMU from the new one, merged by stamp.
  struct Both {
    Publishers* nav;
    Publishers* imu;
  } both{pub.get(), simu2.get()};
  std::size_t k = 0;
  const auto& imu = run.r.simu[0].imu;
  for (const auto& n : run.r.mins) {
    if (n.stamp_ns < s_to_ns(35.0)) continue;
    while (k < imu.size() && imu[k].stamp_ns < n.stamp_ns) {
      if (imu[k].stamp_ns >= s_to_ns(35.0)) {
        ASSERT_TRUE(both.imu->simu[1]->publish(imu[k]));
      }
      ++k;
    }
    ASSERT_TRUE(both.nav->mins.publish(n));
  }
  for (; k < imu.size(); ++k) ASSERT_TRUE(both.imu->simu[1]->publish(imu[k]));
  ASSERT_TRUE(simu2->simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(pub->mins.writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();
  EXPECT_EQ(node.node->counters().publisher_restarts, 1u);
  EXPECT_NE(node.log_text().find("new publisher"), std::string::npos);
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(e->seq, before->seq);         // the published seq continues
  EXPECT_LT(e->imu_samples, 62u * 200u);  // counted from the restart (61 s at 200 Hz)
  EXPECT_GT(e->imu_samples, 55u * 200u);
  const auto c = node.node->aligner_counters(1);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->restarts, 0u);  // a fresh Aligner, not a gap restart
  EXPECT_LT(zeta_err_arcmin(run.r, 0, *e).cwiseAbs().maxCoeff(), 3.0);
}

TEST(AlignmentNode, ASecondWriterOfOneSensorIdIsReportedOnceAndDoesNotResetTheFirst) {
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6));
  auto first = std::make_unique<Publishers>(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  auto second = std::make_unique<Publishers>(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  ASSERT_TRUE(first->simu[1]->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(second->simu[1]->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(first->mins.writer().wait_for_readers(1, 10s));
  // Both publish sensor 1 (the second a copy shifted by half a sample, as a second SIMU would).
  std::size_t k = 0;
  const auto& imu = run.r.simu[0].imu;
  std::uint64_t from_second = 0;
  for (const auto& n : run.r.mins) {
    while (k < imu.size() && imu[k].stamp_ns < n.stamp_ns) {
      ASSERT_TRUE(first->simu[1]->publish(imu[k]));
      if (k % 4 == 0) {
        core::ImuIncrement copy = imu[k];
        copy.stamp_ns += 2'500'000;
        ASSERT_TRUE(second->simu[1]->publish(copy));
        ++from_second;
      }
      ++k;
    }
    ASSERT_TRUE(first->mins.publish(n));
  }
  ASSERT_TRUE(first->simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(second->simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(first->mins.writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();
  const auto c = node.node->counters();
  EXPECT_EQ(c.publisher_restarts, 0u);
  EXPECT_GE(c.duplicate_writer, from_second - 2);  // all but a first few before the first writer's
  const std::string log = node.log_text();
  const std::string said = "a second writer publishes sensor_id 1";
  const auto at = log.find(said);
  ASSERT_NE(at, std::string::npos) << log.substr(0, 3000);
  EXPECT_EQ(log.find(said, at + 1), std::string::npos) << "said more than once";
  EXPECT_NE(log.find("a Fast DDS writer ("), std::string::npos);  // named by GUID
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  // one alignment, all of the first's samples up to the final state (the one at the last update)
  const auto upto = static_cast<std::uint64_t>(
      std::count_if(imu.begin(), imu.end(), [&](const core::ImuIncrement& s) { return s.stamp_ns <= e->stamp_ns; }));
  EXPECT_GT(e->imu_samples, upto - 10);
  EXPECT_GT(upto, static_cast<std::uint64_t>(imu.size()) - 20);
  EXPECT_TRUE(e->health & pipeline::kHealthConverged);
  EXPECT_LT(zeta_err_arcmin(run.r, 0, *e).cwiseAbs().maxCoeff(), 3.0);
}

TEST(AlignmentNode, AMinsRestartedOnANewTimeLineIsFollowedFromThere) {
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6));
  // Publishes the run's MINS and SIMU samples merged by stamp, shifted by `shift_ns`, up to `to_s`.
  const auto replay = [&](Publishers& p, core::TimeNs shift_ns, double to_s) {
    std::size_t k = 0;
    const auto& imu = run.r.simu[0].imu;
    for (const auto& n0 : run.r.mins) {
      if (n0.stamp_ns > s_to_ns(to_s)) break;
      while (k < imu.size() && imu[k].stamp_ns < n0.stamp_ns) {
        core::ImuIncrement m = imu[k++];
        m.stamp_ns += shift_ns;
        ASSERT_TRUE(p.simu[1]->publish(m));
      }
      core::NavSample n = n0;
      n.stamp_ns += shift_ns;
      ASSERT_TRUE(p.mins.publish(n));
    }
    ASSERT_TRUE(p.simu[1]->writer().wait_for_acknowledgments(10s));
    ASSERT_TRUE(p.mins.writer().wait_for_acknowledgments(10s));
  };
  {
    Publishers first(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
    ASSERT_TRUE(first.simu[1]->writer().wait_for_readers(1, 10s));
    ASSERT_TRUE(first.mins.writer().wait_for_readers(1, 10s));
    replay(first, 0, 30.0);
    ASSERT_TRUE(node.node->wait_idle(10s));
  }
  ASSERT_TRUE(node.node->latest(1).has_value());
  // Both roles start again on a time line 1000 s earlier (a replay restarted from another origin).
  Publishers second(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  ASSERT_TRUE(second.simu[1]->writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(second.mins.writer().wait_for_readers(1, 10s));
  replay(second, -s_to_ns(1000.0), 1e9);
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();
  EXPECT_EQ(node.node->counters().mins_restarts, 1u);
  EXPECT_NE(node.log_text().find("restarted with a new time line"), std::string::npos);
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(e->stamp_ns, run.r.mins.back().stamp_ns - s_to_ns(1001.0));  // states of the new time line, to its end
  EXPECT_TRUE(e->health & pipeline::kHealthConverged);
  pipeline::AlignmentEstimate on_truth_time = *e;
  on_truth_time.stamp_ns += s_to_ns(1000.0);
  EXPECT_LT(zeta_err_arcmin(run.r, 0, on_truth_time).cwiseAbs().maxCoeff(), 3.0);
}

TEST(AlignmentNode, EveryStateNamesItsProducerAndASecondAlignerIsWarnedAbout) {
  const SimRun& run = default_run();
  const auto t = topics();
  const auto named = [](const char* name) { return [name](dds::AlignmentNodeConfig& c) { c.node_name = name; }; };
  Node a(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6), {}, named("aligner-a"));
  Node b(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6), {}, named("aligner-b"));
  dds::Participant sub(dds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback",
                       test::test_domain_id());
  std::mutex mu;
  std::set<std::string> producers;
  dds::Reader<tadds::AlignmentState> states(sub, t.alignment, "tadds.alignment.reader",
                                            [&](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) {
                                              std::lock_guard<std::mutex> lk(mu);
                                              producers.insert(m.producer().to_string());
                                            });
  Publishers pub(t, w(kNavLossless), w(kImuRel), std::vector<std::uint32_t>{1});
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(2, 10s));
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(2, 10s));
  PublishPlan plan;
  plan.to_s = 20.0;
  publish(pub, run.r, plan);
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(pub.mins.writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(
      wait_until([&] { return a.node->counters().other_aligners > 0 && b.node->counters().other_aligners > 0; }, 10s));
  ASSERT_TRUE(a.node->wait_idle(10s));
  ASSERT_TRUE(b.node->wait_idle(10s));
  EXPECT_EQ(a.node->counters().other_aligners, 1u);  // said once, however many states
  EXPECT_EQ(b.node->counters().other_aligners, 1u);
  EXPECT_NE(a.log_text().find("another aligner ('aligner-b'"), std::string::npos) << a.log_text();
  EXPECT_NE(b.log_text().find("another aligner ('aligner-a'"), std::string::npos) << b.log_text();
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> lk(mu);
        return producers.size() == 2;
      },
      10s));
  EXPECT_EQ(producers, (std::set<std::string>{"aligner-a", "aligner-b"}));
}

TEST(AlignmentNode, ResumesFromAnEarlierStateOfTheSameFlightOnly) {
  const SimRun& run = default_run();
  const config::Installation inst = inst_of(run.sc, 1e6);
  // The state a first node had published at 40 s: the offline alignment of [0, 40] s.
  pipeline::AlignmentEstimate state;
  {
    pipeline::Aligner a(config::aligner_config(inst, 1));
    std::vector<core::NavSample> nav;
    std::vector<core::ImuIncrement> imu;
    for (const auto& n : run.r.mins)
      if (n.stamp_ns <= s_to_ns(40.0)) nav.push_back(n);
    for (const auto& m : run.r.simu[0].imu)
      if (m.stamp_ns <= s_to_ns(40.0)) imu.push_back(m);
    pipeline::run_offline(a, nav, imu);
    state = a.estimate();
    state.seq = 399;
  }
  for (const bool same_flight : {true, false}) {
    const auto t = topics();
    pipeline::AlignmentEstimate given = state;
    if (!same_flight) given.stamp_ns -= s_to_ns(300.0);  // a state of another flight: too far from the data
    Node node(t, rd(kImuRel), rd(kNavLossless), inst, {}, [&](dds::AlignmentNodeConfig& c) {
      c.resume_states = {{1, given}};
    });
    Publishers pub(t, w(kNavLossless), w(kImuRel), {1});
    ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
    ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
    PublishPlan p;
    p.from_s = 42.0;  // the restarted node's data starts 2 s after the state
    p.to_s = 60.0;
    publish(pub, run.r, p);
    ASSERT_TRUE(pub.simu[1]->writer().wait_for_acknowledgments(10s));
    ASSERT_TRUE(node.node->wait_idle(10s));
    node.node->finish();
    const auto all = node.of(1);
    ASSERT_FALSE(all.empty());
    if (same_flight) {
      EXPECT_EQ(all.front().seq, 400u);  // seq continues after the state's
      EXPECT_TRUE(all.front().health & pipeline::kHealthWarmStart);
      EXPECT_EQ(node.node->counters().resumed, 1u);
      EXPECT_NE(node.log_text().find("alignment resumed from the state seq 399"), std::string::npos) << node.log_text();
      // it starts where the state was, not from the 1° tolerance, and goes on converging
      for (int i = 0; i < 3; ++i) {
        EXPECT_LT(all.front().zeta_stat_sigma_rad[i], 1.5 * state.zeta_stat_sigma_rad[i] + units::arcmin(0.3)) << i;
        EXPECT_LT(all.back().zeta_stat_sigma_rad[i], state.zeta_stat_sigma_rad[i]) << i;
        EXPECT_LT(std::fabs(all.front().zeta_stat_rad[i] - state.zeta_stat_rad[i]), units::arcmin(1.0)) << i;
      }
    } else {
      EXPECT_EQ(all.front().seq, 0u);
      EXPECT_FALSE(all.front().health & pipeline::kHealthWarmStart);
      EXPECT_EQ(node.node->counters().resumed, 0u);
      EXPECT_NE(node.log_text().find("not resumed from the state"), std::string::npos) << node.log_text();
      EXPECT_GT(all.front().zeta_stat_sigma_rad.x(), units::arcmin(30.0));  // the installation's 1°
    }
  }
}

TEST(AlignmentNode, AStateStampedBeforeZeroIsTooOldToResumeFrom) {
  // Sensor 1's only state on the network is stamped 100 s before the data, which starts at 0: the
  // sensor starts from the installation's prior (no default state at t = 0 may stand in for it).
  const SimRun& run = default_run();
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst_of(run.sc, 1e6));
  dds::Participant other(dds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback",
                         test::test_domain_id());
  dds::Writer<tadds::AlignmentState> states(other, t.alignment, "tadds.alignment.writer");
  ASSERT_TRUE(states.wait_for_readers(1, 10s));
  pipeline::AlignmentEstimate old;
  old.sensor_id = 1;
  old.stamp_ns = -s_to_ns(100.0);
  old.zeta_stat_sigma_rad = old.lever_arm_err_sigma_a_m = core::Vec3::Constant(0.01);
  ASSERT_TRUE(states.write(dds::to_msg(old)));
  ASSERT_TRUE(states.wait_for_acknowledgments(10s));
  std::this_thread::sleep_for(200ms);  // the node's listener queues the state before the data
  ASSERT_TRUE(node.node->wait_idle(10s));
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1});
  ASSERT_TRUE(pub.mins.writer().wait_for_readers(1, 10s));
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  PublishPlan p;
  p.to_s = 3.0;
  publish(pub, run.r, p);
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();
  const auto all = node.of(1);
  ASSERT_FALSE(all.empty()) << node.log_text();
  EXPECT_EQ(node.node->counters().resumed, 0u);
  EXPECT_FALSE(all.front().health & pipeline::kHealthWarmStart);
  EXPECT_EQ(node.log_text().find("bad configuration"), std::string::npos) << node.log_text();
}

TEST(AlignmentNode, WarmStartPriorAndInstallationErrorsAreNamed) {
  const SimRun& run = default_run();
  const config::Installation inst = inst_of(run.sc, 1e6);
  config::StationCalibration cal;
  cal.sensor_id = 1;
  cal.mounting_rpy_rad = core::dcm_to_euler(
      (core::rotvec_to_dcm(run.r.simu[0].zeta_stat_rad) * inst.stations[0].c_ab_nominal()).transpose());
  cal.zeta_stat_sigma_rad = core::Vec3::Constant(units::arcmin(0.2));
  cal.lever_arm_err_sigma_a_m = core::Vec3::Constant(0.005);
  const config::StationPrior prior = config::warm_start_prior(cal, inst.stations[0], 2.0);
  const auto t = topics();
  Node node(t, rd(kImuRel), rd(kNavLossless), inst, {}, [&](dds::AlignmentNodeConfig& c) {
    c.warm_start = {{1, prior}};
  });
  Publishers pub(t, w(kNavLossless), w(kImuRel), {1});
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_readers(1, 10s));
  PublishPlan p;
  p.to_s = 5.0;
  publish(pub, run.r, p);
  ASSERT_TRUE(pub.simu[1]->writer().wait_for_acknowledgments(10s));
  ASSERT_TRUE(node.node->wait_idle(10s));
  node.node->finish();
  const auto e = node.node->latest(1);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(e->health & pipeline::kHealthWarmStart);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(e->zeta_stat_sigma_rad[i], units::arcmin(0.41)) << i;  // the calibration's 0.2′ × 2, not 1°
    EXPECT_LT(std::fabs(e->zeta_stat_rad[i] - run.r.simu[0].zeta_stat_rad[i]), units::arcmin(1.2)) << i;
  }
  EXPECT_NE(node.log_text().find("warm start from calibration"), std::string::npos) << node.log_text();

  // A station the installation does not have is named where the node is configured.
  dds::AlignmentNodeConfig c;
  c.topics = topics();
  c.installation = inst;
  c.sensor_ids = {1, 42};
  try {
    dds::AlignmentNode bad(dds::QosProfiles::load(test::source_qos_file()), test::test_domain_id(), c);
    FAIL() << "sensor 42 was accepted";
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("no station with sensor_id 42 (it has sensor_id 1)"), std::string::npos)
        << x.what();
  }
}

}  // namespace tadds
