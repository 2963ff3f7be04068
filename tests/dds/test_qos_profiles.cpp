// QoS profile loading: the project's file loads and every documented profile exists; a missing
// file, malformed XML or an unknown name fails with a message naming the file and the profile;
// FASTRTPS_DEFAULT_PROFILES_FILE is honoured (checked in a child process, as Fast DDS reads it once).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dds_test_util.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/dds/topics.hpp"
#include "test_util.hpp"

// Inside namespace tadds: Fast DDS 2.9 declares a global ::dds namespace, so `using namespace tadds`
// would make dds:: ambiguous.
namespace tadds {
namespace fs = std::filesystem;

namespace {

using tadds::test::error_of;

std::string tmp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_test_qos_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

struct Result {
  int status;
  std::string out;
};

Result run(const std::string& cmd) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return {-1, ""};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace

TEST(QosProfiles, ProjectFileHasEveryProfileTheRolesUse) {
  const auto q = dds::QosProfiles::load(test::source_qos_file());
  const dds::ProfileNames n;
  for (const auto& p : {n.participant, std::string("tadds.participant.default"), std::string("tadds.participant.udp"),
                        std::string("tadds.participant.shm"), std::string("tadds.participant.loopback_udp")})
    EXPECT_TRUE(q.has(dds::ProfileKind::participant, p)) << p;
  for (const auto& p : {n.imu_writer, n.nav_writer, n.alignment_writer, std::string("tadds.imu.reliable.writer"),
                        std::string("tadds.imu.100hz.writer"), std::string("tadds.imu.writer"),
                        std::string("tadds.nav.lossless.writer")})
    EXPECT_TRUE(q.has(dds::ProfileKind::data_writer, p)) << p;
  for (const auto& p : {n.imu_reader, n.nav_reader, n.alignment_reader, std::string("tadds.imu.reliable.reader"),
                        std::string("tadds.imu.100hz.reader"), std::string("tadds.imu.reader"),
                        std::string("tadds.nav.lossless.reader")})
    EXPECT_TRUE(q.has(dds::ProfileKind::data_reader, p)) << p;
}

TEST(QosProfiles, ProfilesCarryTheDocumentedPolicies) {
  const auto q = dds::QosProfiles::load(test::source_qos_file());
  dds::Participant p(q, dds::ProfileNames{}.participant, test::test_domain_id());
  dds::fdds::DataWriterQos w;
  ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile("tadds.imu.writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, dds::fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.history().kind, dds::fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.deadline().period.seconds, 0);
  EXPECT_EQ(w.deadline().period.nanosec, 15'000'000U);  // 3 periods at 200 Hz
  // The default IMU profile is the same stream without the deadline (on both ends, so they match):
  // the alignment participant keeps the deadline itself.
  EXPECT_EQ(dds::ProfileNames{}.imu_writer, "tadds.imu.low_latency.writer");
  ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile("tadds.imu.low_latency.writer", w),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, dds::fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.history().depth, 32);
  EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  dds::fdds::DataReaderQos r;
  ASSERT_EQ(p.subscriber()->get_datareader_qos_from_profile("tadds.imu.low_latency.reader", r),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(r.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(r.resource_limits().max_instances, 256);
  ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile("tadds.nav.writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, dds::fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, dds::fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, dds::fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 1);
  ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile("tadds.alignment.writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.durability().kind, dds::fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile("tadds.imu.reliable.writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, dds::fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.history().kind, dds::fdds::KEEP_ALL_HISTORY_QOS);

  // The loopback participant has only SHM and loopback UDPv4: nothing leaves the host.
  const auto pq = q.participant_qos("tadds.participant.loopback");
  EXPECT_FALSE(pq.transport().use_builtin_transports);
  EXPECT_EQ(pq.transport().user_transports.size(), 2U);
}

TEST(QosProfiles, MissingFileIsNamed) {
  const std::string path = tmp_path("nope.xml");
  const std::string msg = error_of([&] { dds::QosProfiles::load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(QosProfiles, MalformedXmlNamesFileAndLine) {
  const std::string path = tmp_path("malformed.xml");
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<dds>\n  <profiles>\n    <participant profile_name=\"x\">\n"
                         "  </profiles>\n</dds>\n";
  const std::string msg = error_of([&] { dds::QosProfiles::load(path); });
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}

TEST(QosProfiles, UnknownProfileNamesFileAndProfile) {
  const auto q = dds::QosProfiles::load(test::source_qos_file());
  std::string msg = error_of([&] { dds::Participant p(q, "tadds.participant.nonexistent", test::test_domain_id()); });
  EXPECT_NE(msg.find(q.path()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'tadds.participant.nonexistent'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tadds.participant.loopback"), std::string::npos) << msg;  // lists what exists

  dds::Participant p(q, dds::ProfileNames{}.participant, test::test_domain_id());
  msg = error_of([&] { dds::Writer<tadds::ImuSample> w(p, test::unique_topic("tadds/imu"), "tadds.imu.writr"); });
  EXPECT_NE(msg.find("no data_writer profile named 'tadds.imu.writr'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(q.path()), std::string::npos) << msg;
}

TEST(QosProfiles, FastddsDefaultProfilesFileIsHonoured) {
  // A copy of the project file with one extra participant profile, handed over by the env var.
  const std::string custom = tmp_path("custom_profiles.xml");
  {
    std::ifstream in(test::source_qos_file());
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    const std::string extra =
        "    <participant profile_name=\"lab.custom\">\n      <rtps><name>custom</name>\n"
        "        <userTransports><transport_id>tadds.transport.shm</transport_id></userTransports>\n"
        "        <useBuiltinTransports>false</useBuiltinTransports>\n      </rtps>\n    </participant>\n";
    xml.insert(xml.find("  </profiles>"), extra);
    std::ofstream(custom) << xml;
  }
  const std::string cli = TADDS_CLI;
  const std::string domain = std::to_string(test::test_domain_id());
  auto r = run("FASTRTPS_DEFAULT_PROFILES_FILE=" + custom + " " + cli +
               " selftest --count 3 --qos-participant lab.custom --domain " + domain);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(custom), std::string::npos) << r.out;

  // Without the env var the same profile name is unknown, and the error says where we looked.
  r = run("env -u FASTRTPS_DEFAULT_PROFILES_FILE " + cli +
          " selftest --count 3 --qos-participant lab.custom --domain " + domain);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("no participant profile named 'lab.custom'"), std::string::npos) << r.out;
}

TEST(QosProfiles, AnAddedFileAddsProfilesAndMayNotRedefineOne) {
  const std::string addon = tmp_path("addon_profiles.xml");
  std::ofstream(addon)
      << "<?xml version=\"1.0\"?>\n<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
         "<profiles><participant profile_name=\"lab.addon\"><rtps><name>addon</name></rtps>"
         "</participant></profiles></dds>\n";
  const auto q = dds::QosProfiles::load(test::source_qos_file()).with(addon);
  EXPECT_TRUE(q.has(dds::ProfileKind::participant, "lab.addon"));
  EXPECT_TRUE(q.has(dds::ProfileKind::participant, "tadds.participant.loopback"));
  EXPECT_EQ(q.paths().size(), 2u);
  const std::string dup = tmp_path("dup_profiles.xml");
  std::ofstream(dup) << "<?xml version=\"1.0\"?>\n<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
                        "<profiles><participant profile_name=\"tadds.participant.udp\"><rtps/></participant>"
                        "</profiles></dds>\n";
  const std::string e = error_of([&] { (void)dds::QosProfiles::load(test::source_qos_file()).with(dup); });
  EXPECT_NE(e.find(dup), std::string::npos) << e;
  EXPECT_NE(e.find("participant profile 'tadds.participant.udp' is already defined"), std::string::npos) << e;
}

TEST(QosProfiles, InitialPeersAndDiscoveryServersGoIntoTheParticipantQos) {
  auto q = dds::QosProfiles::load(test::source_qos_file());
  dds::Discovery d;
  d.peers = {"10.0.0.2", "10.0.0.3:7412"};
  q.set_discovery(d);
  auto pq = q.participant_qos("tadds.participant.udp");
  const auto& peers = pq.wire_protocol().builtin.initialPeersList;
  ASSERT_EQ(peers.size(), 2u);
  std::vector<std::uint32_t> ports;
  for (const auto& l : peers) ports.push_back(l.port);
  EXPECT_EQ(ports, (std::vector<std::uint32_t>{0u, 7412u}));  // 0: the well-known ports
  EXPECT_NE(q.discovery_text("tadds.participant.udp").find("initial peers 10.0.0.2, 10.0.0.3:7412"), std::string::npos);
  d = {};
  d.servers = {"10.0.0.1:11811"};
  q.set_discovery(d);
  pq = q.participant_qos("tadds.participant.udp");
  const auto& dc = pq.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(dc.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol::CLIENT);
  ASSERT_EQ(dc.m_DiscoveryServers.size(), 1u);
  EXPECT_EQ(dc.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin()->port, 11811u);
  EXPECT_NE(q.discovery_text("tadds.participant.udp").find("discovery-server client of 10.0.0.1:11811"),
            std::string::npos);
  // Without either: what the profile does.
  q.set_discovery({});
  EXPECT_NE(q.discovery_text("tadds.participant.udp").find("multicast SPDP"), std::string::npos);
}

TEST(QosProfiles, BadPeerAndServerAddressesAreNamed) {
  dds::Discovery d;
  d.peers = {"10.0.0.300"};
  EXPECT_NE(error_of([&] { dds::validate(d, "--peers"); }).find("peer '10.0.0.300' is not an IPv4 address"),
            std::string::npos);
  d.peers = {"10.0.0.1:99999"};
  EXPECT_NE(error_of([&] { dds::validate(d, "--peers"); }).find("'10.0.0.1:99999'"), std::string::npos);
  d = {};
  d.servers = {"10.0.0.1"};
  EXPECT_NE(error_of([&] { dds::validate(d, "--discovery-server"); }).find("is not IPv4 address:port"),
            std::string::npos);
  d.peers = {"10.0.0.2"};
  EXPECT_NE(error_of([&] { dds::validate(d, "x"); }).find("give one of them"), std::string::npos);
}

TEST(QosProfiles, PublisherThatMatchesNothingSaysHowItDiscoveredAndWhatToCheck) {
  const std::string cli = TADDS_CLI;
  const std::string domain = std::to_string(test::test_domain_id());
  auto r = run(cli + " mins --wait-readers 1 --wait-timeout 1 --nav-topic nomatch/" + domain + " --domain " + domain);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("did not match within 1 s; discovery: multicast SPDP (participant profile "
                       "'tadds.participant.loopback'), domain " +
                       domain),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--peers"), std::string::npos) << r.out;
  r = run(cli + " mins --wait-readers 1 --wait-timeout 1 --peers 127.0.0.1 --nav-topic nomatch/" + domain +
          " --domain " + domain);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("discovery: initial peers 127.0.0.1 (--peers)"), std::string::npos) << r.out;
  r = run(cli + " mins --peers 10.1.2 --domain " + domain);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("peer '10.1.2' is not an IPv4 address"), std::string::npos) << r.out;
}

TEST(QosProfiles, RolesWithInitialPeersOnLoopbackMatch) {
  // A MINS and an echo as two processes, both announcing themselves to 127.0.0.1 (initial peers).
  const std::string cli = TADDS_CLI;
  const std::string domain = std::to_string(test::test_domain_id());
  const std::string topic = "peers/nav_" + std::to_string(::getpid());
  const std::string log = tmp_path("peers_echo.log");
  const auto r =
      run("{ (" + cli + " echo " + topic + " --type nav --count 5 --timeout 30 --peers 127.0.0.1 --domain " + domain +
          " > " + log + " 2>&1 & echo $! > " + log + ".pid); " + cli +
          " mins --wait-readers 1 --wait-timeout 30 --speed 20 --peers 127.0.0.1 --nav-topic " + topic + " --domain " +
          domain + "; wait $(cat " + log + ".pid) 2>/dev/null; sleep 0.5; cat " + log + "; }");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("initial peers 127.0.0.1 (--peers)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nav source=1 seq="), std::string::npos) << r.out;
}

}  // namespace tadds
