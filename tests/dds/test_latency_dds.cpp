// The DDS half of `tadds latency` in one process: type sizes of the baselines, the case matrix,
// the data-sharing refusal, and a short in-process (intra-process delivery) run.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <functional>
#include <sstream>

#include "dds_test_util.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/topics.hpp"
#include "tadds/latency_dds/experiment.hpp"
#include "test_util.hpp"

namespace tadds {
namespace {

namespace ddl = dds::latency;

using tadds::test::error_of;

template <class PST, class T>
std::uint32_t wire_size(T sample) {
  PST t;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.m_typeSize);
  EXPECT_TRUE(t.serialize(&sample, &payload));
  return payload.length;
}

TEST(LatencyTypes, BaselineHasExactlyTheSizeOfTheTaddsType) {
  for (const char* spec : {"imu", "nav", "alignment"}) {
    const auto t = ddl::parse_type_spec(spec);
    const auto ping = ddl::same_size_ping(t);
    EXPECT_EQ(ddl::serialized_size(ping), ddl::serialized_size(t)) << spec;
    EXPECT_EQ(ping.ping_bytes, ddl::serialized_size(t)) << spec;
  }
  // The sizes are what actually goes into the payload.
  EXPECT_EQ(wire_size<tadds::ImuSamplePubSubType>(tadds::ImuSample{}),
            ddl::serialized_size(ddl::parse_type_spec("imu")));
  tadds::LatencyPing p;
  p.padding(std::vector<uint8_t>(72, 1));
  EXPECT_EQ(wire_size<tadds::LatencyPingPubSubType>(p), 88U);
  EXPECT_EQ(ddl::serialized_size(ddl::parse_type_spec("ping:88")), 88U);
  EXPECT_EQ(ddl::latency_ping_overhead(), 16U);
}

TEST(LatencyTypes, SpecsAndErrors) {
  EXPECT_EQ(ddl::parse_type_spec("ping:1000").short_name(), "LatencyPing1000");
  EXPECT_EQ(ddl::parse_type_spec("alignment").idl_name(), "tadds::AlignmentState");
  EXPECT_EQ(ddl::parse_type_spec("nav").project_qos_set(), "tadds.nav");
  // The project's variants of a type's set count as its own (role tadds); other sets do not.
  const auto imu = ddl::parse_type_spec("imu");
  EXPECT_EQ(imu.project_qos_set(), "tadds.imu.low_latency");  // "auto": the default IMU profile
  EXPECT_EQ(imu.project_qos_set() + ".writer", dds::ProfileNames{}.imu_writer);
  EXPECT_EQ(imu.project_qos_set() + ".reader", dds::ProfileNames{}.imu_reader);
  EXPECT_TRUE(imu.is_project_qos_set("tadds.imu"));
  EXPECT_TRUE(imu.is_project_qos_set("tadds.imu.reliable"));
  EXPECT_TRUE(imu.is_project_qos_set("tadds.imu.low_latency"));
  EXPECT_FALSE(imu.is_project_qos_set("tadds.imux"));
  EXPECT_FALSE(imu.is_project_qos_set("tadds.latency.best_effort"));
  EXPECT_FALSE(imu.is_project_qos_set("tadds.nav"));
  EXPECT_FALSE(ddl::parse_type_spec("ping:88").is_project_qos_set("tadds.imu"));
  EXPECT_NE(error_of([] { ddl::parse_type_spec("ping:8"); }).find("16.."), std::string::npos);
  EXPECT_NE(error_of([] { ddl::parse_type_spec("ping:x"); }).find("ping:x"), std::string::npos);
  EXPECT_NE(error_of([] { ddl::parse_type_spec("imus"); }).find("unknown type 'imus'"), std::string::npos);
  EXPECT_NE(error_of([] { ddl::parse_transport_spec("tcp"); }).find("unknown transport 'tcp'"), std::string::npos);
  const auto t = ddl::parse_transport_spec("inproc:tadds.participant.shm");
  EXPECT_TRUE(t.in_process);
  EXPECT_EQ(t.participant_profile, "tadds.participant.shm");
}

class LatencyDds : public ::testing::Test {
 protected:
  LatencyDds()
      : qos_(dds::QosProfiles::load(test::source_qos_file()).with(ddl::latency_qos_file())),
        p_(qos_, "tadds.participant.loopback", test::test_domain_id()) {}
  ddl::Matrix matrix(std::vector<std::string> transports, std::vector<std::string> types,
                     std::vector<std::string> sets) {
    ddl::Matrix m;
    m.domain = test::test_domain_id();
    for (const auto& t : transports) m.transports.push_back(ddl::parse_transport_spec(t));
    for (const auto& t : types) m.types.push_back(ddl::parse_type_spec(t));
    m.qos_sets = std::move(sets);
    m.topic_prefix = test::unique_topic("tadds/latency");
    return m;
  }
  dds::QosProfiles qos_;
  dds::Participant p_;
};

TEST_F(LatencyDds, DataSharingWithAKeyedTypeIsRefusedWithTheReason) {
  latency::SampleStore store(10);
  const ddl::Endpoints e{test::unique_topic("ping"), test::unique_topic("pong"), "tadds.latency.datasharing.writer",
                         "tadds.latency.datasharing.reader"};
  const auto err = error_of([&] { ddl::make_ping_channel(ddl::parse_type_spec("imu"), p_, e, store); });
  EXPECT_NE(err.find("keyed"), std::string::npos) << err;
  EXPECT_NE(err.find("tadds::ImuSample"), std::string::npos) << err;
  EXPECT_NE(err.find("ping:88"), std::string::npos) << err;
  // The unkeyed bounded LatencyPing is accepted by the same profiles.
  EXPECT_NO_THROW(ddl::make_ping_channel(ddl::parse_type_spec("ping:88"), p_, e, store));
}

TEST_F(LatencyDds, CaseMatrixBaselinesAndSkips) {
  const auto m =
      matrix({"udp", "intraprocess"}, {"imu", "nav", "ping:88"}, {"auto", "tadds.imu", "tadds.latency.datasharing"});
  const auto cases = ddl::build_cases(m, p_, true);
  std::map<std::string, const ddl::CaseSpec*> by;
  for (const auto& c : cases) by[c.info.name] = &c;
  ASSERT_EQ(by.size(), cases.size()) << "case names must be unique";

  // "auto" is the default IMU profile, without the QoS deadline; tadds.imu (deadline) is also a tadds case.
  const auto& imu = *by.at("udp/ImuSample/tadds.imu.low_latency");
  EXPECT_EQ(imu.info.role, latency::Role::tadds);
  EXPECT_EQ(imu.info.transport, "UDPv4");
  EXPECT_EQ(imu.info.baseline_udp, "udp-socket/ipc/88B");
  EXPECT_EQ(imu.info.baseline_dds, "udp/LatencyPing88/tadds.latency.best_effort");  // the IMU stream is best effort
  EXPECT_TRUE(imu.skip_reason.empty());
  EXPECT_EQ(imu.info.details["writer_qos"]["deadline_s"], "infinite");
  EXPECT_EQ(imu.info.details["reader_qos"]["history"]["depth"], 256);
  const auto& imu_deadline = *by.at("udp/ImuSample/tadds.imu");
  EXPECT_EQ(imu_deadline.info.role, latency::Role::tadds);
  EXPECT_EQ(imu_deadline.info.baseline_dds, "udp/LatencyPing88/tadds.latency.best_effort");
  EXPECT_EQ(imu_deadline.info.details["writer_qos"]["deadline_s"], 0.015);
  EXPECT_EQ(imu_deadline.info.details["reader_qos"]["deadline_s"], 0.015);

  const auto& nav = *by.at("udp/NavSolution/tadds.nav");
  const std::size_t nav_bytes = ddl::serialized_size(ddl::parse_type_spec("nav"));
  EXPECT_EQ(nav.info.baseline_dds, fmt::format("udp/LatencyPing{}/tadds.latency.reliable", nav_bytes));
  EXPECT_EQ(by.at(nav.info.baseline_dds)->info.role, latency::Role::baseline_dds);
  EXPECT_EQ(by.at(nav.info.baseline_dds)->info.payload_bytes, nav_bytes);

  // ping:88 with "auto" is the plain reliable set: it is its own baseline.
  EXPECT_EQ(by.at("udp/LatencyPing88/tadds.latency.reliable")->info.role, latency::Role::baseline_dds);
  EXPECT_EQ(by.at("udp/LatencyPing88/tadds.latency.reliable")->info.baseline_dds, "");

  // Keyed types cannot use data-sharing; in one process data-sharing is not measured.
  EXPECT_NE(by.at("udp/ImuSample/tadds.latency.datasharing")->skip_reason.find("keyed"), std::string::npos);
  const auto& ds = *by.at("udp/LatencyPing88/tadds.latency.datasharing");
  EXPECT_TRUE(ds.skip_reason.empty()) << ds.skip_reason;
  EXPECT_EQ(ds.info.transport, "data-sharing");
  EXPECT_NE(by.at("intraprocess/LatencyPing88/tadds.latency.datasharing")->skip_reason.find("between processes"),
            std::string::npos);
  EXPECT_EQ(by.at("intraprocess/ImuSample/tadds.imu.low_latency")->info.transport, "intraprocess");
  EXPECT_EQ(by.at("intraprocess/ImuSample/tadds.imu.low_latency")->info.baseline_udp, "udp-socket/inproc/88B");
  EXPECT_EQ(cases.back().kind, ddl::CaseKind::udp);  // UDP baselines come last

  // Both sides derive the same topics from the same matrix.
  const auto again = ddl::build_cases(m, p_, true);
  ASSERT_EQ(again.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(again[i].endpoints.ping_topic, cases[i].endpoints.ping_topic);
}

TEST_F(LatencyDds, UnknownProfileSetIsAnErrorNamingIt) {
  const auto m = matrix({"udp"}, {"imu"}, {"tadds.latency.nonexistent"});
  const auto err = error_of([&] { ddl::build_cases(m, p_, true); });
  EXPECT_NE(err.find("tadds.latency.nonexistent.writer"), std::string::npos) << err;
}

TEST_F(LatencyDds, InProcessRunCompletesWithSaneValues) {
  auto m = matrix({"intraprocess"}, {"imu", "nav"}, {"auto"});
  ddl::PingSettings s;
  s.plan.mode = latency::Mode::fixed_rate;
  s.plan.rate_hz = 1000;
  s.plan.samples = 60;
  s.plan.warmup = 10;
  s.plan.handshake_timeout_ns = 10'000'000'000;
  s.verbose = false;
  std::ostringstream log;
  const auto run = ddl::run_ping(m, s, nullptr, log);
  EXPECT_TRUE(run.all_ok);
  ASSERT_EQ(run.results.size(), 6U);  // 2 tadds, 2 DDS baselines, 2 UDP baselines (88 B, nav size)
  for (const auto& c : run.results) {
    SCOPED_TRACE(c.info.name);
    ASSERT_EQ(c.status, "ok") << c.reason;
    EXPECT_EQ(c.stats.sent, 60U);
    EXPECT_EQ(c.stats.received + c.stats.lost, c.stats.sent);
    EXPECT_EQ(c.stats.duplicates, 0U);
    EXPECT_EQ(c.stats.unknown, 0U);
    ASSERT_TRUE(c.stats.latency_ns.has_value());
    const auto& l = *c.stats.latency_ns;
    EXPECT_GT(l.min, 0.0);
    EXPECT_LE(l.min, l.p50);
    EXPECT_LE(l.p50, l.p90);
    EXPECT_LE(l.p90, l.p99);
    EXPECT_LE(l.p99, l.max);
    if (c.info.details.contains("writer_qos") && c.info.details["writer_qos"]["reliability"]["kind"] == "RELIABLE") {
      EXPECT_EQ(c.stats.lost, 0U);
    }
    if (c.info.role != latency::Role::baseline_udp) {
      EXPECT_TRUE(c.ratio_p50_udp.has_value());
      EXPECT_EQ(c.info.transport, "intraprocess");
    }
    if (c.info.role == latency::Role::tadds) {
      EXPECT_TRUE(c.ratio_p50_dds.has_value());
    }
  }
  EXPECT_EQ(run.environment["fastdds_version"], "2.9.1");
  EXPECT_EQ(run.environment["intraprocess_delivery"], "FULL");
}

}  // namespace
}  // namespace tadds
