// The DDS-Security files: what scripts/security-init.sh makes (least privilege per role, validity,
// no overwrite), and the checks a secure participant does before Fast DDS sees a file: each bad
// file fails with its name and the reason.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../dds/dds_test_util.hpp"
#include "security_test_util.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/dds/security.hpp"
#include "tadds/dds/topics.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
namespace tdds = tadds::dds;
namespace test = tadds::test;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TADDS_BINARY_DIR) / "test_tmp" / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

struct Pki {
  fs::path dir, intruders;
  test::SecTopics topics = test::sec_topics();
};

const Pki& pki() {
  static Pki p = [] {
    Pki q;
    q.dir = scratch("secfiles_pki");
    q.intruders = test::make_pki(q.dir, q.topics);
    return q;
  }();
  return p;
}

tdds::QosProfiles profiles_with(const fs::path& dir, const std::string& identity) {
  auto q = tdds::QosProfiles::load(test::source_qos_file());
  q.set_security({dir.string(), identity});
  return q;
}

tdds::SecurityFilesInfo check(const fs::path& dir, const std::string& identity,
                              const std::string& profile = "tadds.participant.secure") {
  const auto q = profiles_with(dir, identity);
  return tdds::check_security_files(q.participant_qos(profile), profile);
}

using tadds::test::error_of;

}  // namespace

TEST(SecurityInit, MakesEveryRoleWithLeastPrivilege) {
  const auto& p = pki();
  const auto& t = p.topics;
  using V = std::vector<std::string>;
  const auto mins = check(p.dir, "mins");
  EXPECT_EQ(mins.subject, "CN=mins,O=tadds,C=ZZ");
  EXPECT_EQ(mins.publish, V{t.nav});
  EXPECT_TRUE(mins.subscribe.empty());
  for (const char* s : {"simu-1", "simu-2"}) {
    const auto simu = check(p.dir, s);
    EXPECT_EQ(simu.subject, std::string("CN=") + s + ",O=tadds,C=ZZ");
    EXPECT_EQ(simu.publish, V{t.imu}) << s;
    EXPECT_TRUE(simu.subscribe.empty()) << s;
  }
  const auto align = check(p.dir, "align");
  EXPECT_EQ(align.publish, V{t.alignment});
  EXPECT_EQ(align.subscribe, (V{t.nav, t.imu}));
  const auto monitor = check(p.dir, "monitor");
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(monitor.subscribe, (V{t.nav, t.imu, t.alignment}));
  EXPECT_FALSE(fs::exists(p.dir / "latency")) << "the latency identity is made only with --latency";
  // Validity is stated and wide (the clock here reads late 2026).
  const std::string manifest = test::read_text(p.dir / "manifest.txt");
  EXPECT_NE(manifest.find("valid_from="), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("valid_until="), std::string::npos) << manifest;
  EXPECT_GT(align.not_after.substr(0, 4), std::string("2035")) << align.not_after;
  // The governance: no unauthenticated participant, discovery and liveliness protected, data encrypted.
  const std::string gov = test::read_text(p.dir / "governance.xml");
  for (const char* s : {"<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
                        "<discovery_protection_kind>ENCRYPT", "<liveliness_protection_kind>ENCRYPT",
                        "<data_protection_kind>ENCRYPT", "<metadata_protection_kind>SIGN"})
    EXPECT_NE(gov.find(s), std::string::npos) << s;
  EXPECT_EQ(gov.find("<data_protection_kind>NONE"), std::string::npos);
}

TEST(SecurityInit, RefusesToOverwriteWithoutForceAndRejectsBadInput) {
  const fs::path d = scratch("secinit_again");
  const std::string script = std::string(TADDS_SOURCE_DIR) + "/scripts/security-init.sh ";
  ASSERT_EQ(test::shell(script + d.string()).rc, 0);
  const std::string before = test::read_text(d / "mins" / "cert.pem");
  const auto again = test::shell(script + d.string());
  EXPECT_NE(again.rc, 0);
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;
  EXPECT_EQ(test::read_text(d / "mins" / "cert.pem"), before) << "nothing replaced without --force";
  const auto forced = test::shell(script + d.string() + " --force --stations 3");
  EXPECT_EQ(forced.rc, 0) << forced.out;
  EXPECT_NE(test::read_text(d / "mins" / "cert.pem"), before);
  EXPECT_TRUE(fs::exists(d / "simu-3")) << forced.out;
  EXPECT_FALSE(fs::exists(d / "simu-1")) << "--force replaces what the directory held";
  // A directory it did not make is never replaced.
  const fs::path other = scratch("secinit_other");
  fs::create_directories(other);
  std::ofstream(other / "keep.txt") << "mine";
  const auto foreign = test::shell(script + other.string() + " --force");
  EXPECT_NE(foreign.rc, 0);
  EXPECT_TRUE(fs::exists(other / "keep.txt"));
  const auto bad_topic = test::shell(script + scratch("secinit_bad").string() + " --imu-topic 'a.b'");
  EXPECT_NE(bad_topic.rc, 0);
  EXPECT_NE(bad_topic.out.find("a.b"), std::string::npos) << bad_topic.out;
  const auto bad_station = test::shell(script + scratch("secinit_bad2").string() + " --stations 1,x");
  EXPECT_NE(bad_station.rc, 0);
  EXPECT_NE(bad_station.out.find("--stations"), std::string::npos) << bad_station.out;
}

TEST(SecurityFiles, EachBadFileFailsWithItsNameAndTheReason) {
  const auto& p = pki();
  struct Case {
    fs::path dir;
    std::string file_part, reason_part;
  };
  const Case cases[] = {
      {p.intruders / "expired", "expired/simu-1/cert.pem", "expired on 2021-01-01"},
      {p.intruders / "tampered", "tampered/simu-1/permissions.p7s", "changed after signing"},
      {p.intruders / "otherkey", "otherkey/simu-1/key.pem", "does not belong"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of([&] { check(c.dir, "simu-1"); });
    EXPECT_NE(msg.find(c.file_part), std::string::npos) << c.dir << ": " << msg;
    EXPECT_NE(msg.find(c.reason_part), std::string::npos) << c.dir << ": " << msg;
  }
  // A self-signed identity that is its own CA is consistent by itself (the network refuses it).
  EXPECT_EQ(check(p.intruders / "selfsigned", "simu-1").subject, "CN=simu-1,O=tadds,C=ZZ");
  // A certificate from another CA than the one configured.
  const fs::path mixed = scratch("secfiles_mixed");
  fs::copy(p.dir, mixed, fs::copy_options::recursive);
  fs::copy_file(p.intruders / "selfsigned" / "simu-1" / "cert.pem", mixed / "simu-1" / "cert.pem",
                fs::copy_options::overwrite_existing);
  std::string msg = error_of([&] { check(mixed, "simu-1"); });
  EXPECT_NE(msg.find("simu-1/cert.pem"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not accepted by the identity CA"), std::string::npos) << msg;
  // Missing, unreadable (a directory), not a certificate.
  fs::remove(mixed / "simu-1" / "cert.pem");
  msg = error_of([&] { check(mixed, "simu-1"); });
  EXPECT_NE(msg.find("simu-1/cert.pem"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  fs::create_directories(mixed / "simu-1" / "cert.pem");
  msg = error_of([&] { check(mixed, "simu-1"); });
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
  fs::remove_all(mixed / "simu-1" / "cert.pem");
  std::ofstream(mixed / "simu-1" / "cert.pem") << "not a certificate\n";
  msg = error_of([&] { check(mixed, "simu-1"); });
  EXPECT_NE(msg.find("not a PEM X.509 certificate"), std::string::npos) << msg;
  // Permissions of another identity: no grant for this subject.
  fs::copy_file(p.dir / "mins" / "cert.pem", mixed / "simu-1" / "cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(p.dir / "mins" / "key.pem", mixed / "simu-1" / "key.pem", fs::copy_options::overwrite_existing);
  msg = error_of([&] { check(mixed, "simu-1"); });
  EXPECT_NE(msg.find("no grant for CN=mins,O=tadds,C=ZZ"), std::string::npos) << msg;
  // A governance signed by another CA.
  fs::copy_file(p.intruders / "selfsigned" / "simu-1" / "cert.pem", mixed / "permissions_ca.pem",
                fs::copy_options::overwrite_existing);
  msg = error_of([&] { check(mixed, "mins"); });
  EXPECT_NE(msg.find("governance.p7s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("signed by another CA"), std::string::npos) << msg;
}

TEST(SecurityFiles, ASecureProfileNeedsAnIdentityAndIsNeverOverridden) {
  const auto& p = pki();
  // No --security: the participant is refused before Fast DDS, naming what is missing.
  const auto plain = tdds::QosProfiles::load(test::source_qos_file());
  std::string msg =
      error_of([&] { tdds::Participant part(plain, "tadds.participant.secure", test::test_domain_id()); });
  EXPECT_NE(msg.find("tadds.participant.secure"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--security DIR --identity NAME"), std::string::npos) << msg;
  // A plain profile stays plain with an identity set; a profile naming its own files is not overridden.
  const auto q = profiles_with(p.dir, "mins");
  EXPECT_FALSE(tdds::security_enabled(q.participant_qos("tadds.participant.loopback")));
  auto own = q.participant_qos("tadds.participant.secure");
  msg = error_of([&] { tdds::add_security_files(own, {p.dir.string(), "mins"}, "custom"); });
  EXPECT_NE(msg.find("already names"), std::string::npos) << msg;
  // The secure participant is created with the checked files.
  tdds::Participant part(q, "tadds.participant.secure", test::test_domain_id());
  EXPECT_TRUE(part.secure());
  EXPECT_EQ(part.security_files().subject, "CN=mins,O=tadds,C=ZZ");
}

TEST(SecurityFiles, DataSharingProfilesAreRefusedOnASecureParticipant) {
  // The zero-copy profiles would hand the IMU samples over in shared memory, past the crypto.
  const auto q = profiles_with(pki().dir, "simu-1");
  tdds::Participant part(q, "tadds.participant.secure", test::test_domain_id());
  const std::string topic = tdds::imu_stream_topic(test::unique_topic("tadds/imu"), 1);
  std::string msg =
      error_of([&] { tdds::Writer<tadds::ImuStreamSample> w(part, topic, "tadds.imu.zero_copy.writer"); });
  EXPECT_NE(msg.find(topic), std::string::npos) << msg;
  EXPECT_NE(msg.find("tadds.imu.zero_copy.writer"), std::string::npos) << msg;
  EXPECT_NE(msg.find("data sharing ON on a DDS-Security participant"), std::string::npos) << msg;
  msg = error_of([&] {
    tdds::Reader<tadds::ImuStreamSample> r(part, topic, "tadds.imu.zero_copy.reader",
                                           [](const tadds::ImuStreamSample&, const tdds::fdds::SampleInfo&) {});
  });
  EXPECT_NE(msg.find("tadds.imu.zero_copy.reader"), std::string::npos) << msg;
  EXPECT_NE(msg.find("DDS-Security"), std::string::npos) << msg;
}

TEST(SecurityFiles, CommonNameOfBothSubjectForms) {
  EXPECT_EQ(tdds::subject_common_name("CN=simu-1,O=tadds,C=ZZ"), "simu-1");
  EXPECT_EQ(tdds::subject_common_name("/C=ZZ/O=tadds/CN=simu-12"), "simu-12");
  EXPECT_EQ(tdds::subject_common_name("O=tadds,C=ZZ"), "");
  EXPECT_EQ(tdds::subject_common_name(""), "");
}

TEST(SecurityCli, BadSecurityOptionsFailAtStartSayingWhy) {
  const auto& p = pki();
  const std::string dir = p.dir.string();
  const auto run = [](const std::string& args) { return test::shell(std::string(TADDS_CLI) + " " + args); };
  auto r = run("mins --security " + dir);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("needs --identity NAME"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("align, mins, monitor, simu-1, simu-2"), std::string::npos) << r.out;
  r = run("mins --security " + dir + " --identity nobody");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--identity nobody: no such identity"), std::string::npos) << r.out;
  r = run("mins --identity mins");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("needs --security DIR"), std::string::npos) << r.out;
  r = run("mins --security " + dir + " --identity mins --qos-participant tadds.participant.loopback");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("'tadds.participant.loopback'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("does not enable DDS-Security"), std::string::npos) << r.out;
  r = run("echo " + p.topics.nav + " --type nav --qos-participant tadds.participant.secure --timeout 1");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("give --security DIR --identity NAME"), std::string::npos) << r.out;
  r = run("run --secure --identity mins --out " + (p.dir.parent_path() / "x").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--identity"), std::string::npos) << r.out;
  r = run("selftest --security " + dir + " --identity mins");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--security is not supported"), std::string::npos) << r.out;
  // The check a role does at start, and what the identity is granted.
  r = run("security check --security " + dir + " --identity align" + p.topics.args());
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("subject CN=align,O=tadds,C=ZZ"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("publish: " + p.topics.alignment), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("subscribe: " + p.topics.nav + ", " + p.topics.imu), std::string::npos) << r.out;
  r = run("security check --security " + (p.intruders / "tampered").string() + " --identity simu-1");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("changed after signing"), std::string::npos) << r.out;
}

TEST(SecurityHealth, RefusedAndUnauthenticatedPeersAreReportedWithTheirSubject) {
  const auto& p = pki();
  std::mutex mu;
  std::vector<tdds::SecurityEvent> events;
  const auto q = profiles_with(p.dir, "align");
  // A short authentication timeout: a peer that announced an identity and is not authenticated
  // within 1 s is reported.
  tdds::Participant genuine(
      q, "tadds.participant.secure_udp", test::test_domain_id(),
      [&](const tdds::SecurityEvent& e) {
        std::lock_guard<std::mutex> lk(mu);
        events.push_back(e);
      },
      std::chrono::seconds(1));
  tdds::Participant self_signed(profiles_with(p.intruders / "selfsigned", "simu-1"), "tadds.participant.secure_udp",
                                test::test_domain_id());
  tdds::Participant unsecured(tdds::QosProfiles::load(test::source_qos_file()), "tadds.participant.loopback_udp",
                              test::test_domain_id());
  tdds::Participant mins(profiles_with(p.dir, "mins"), "tadds.participant.secure_udp", test::test_domain_id());
  const auto seen = [&](tdds::SecurityEvent::Kind k, const std::string& subject, const std::string& part) {
    std::lock_guard<std::mutex> lk(mu);
    for (const auto& e : events)
      if (e.kind == k && e.subject == subject && e.message.find(part) != std::string::npos) return true;
    return false;
  };
  using K = tdds::SecurityEvent::Kind;
  for (int i = 0; i < 300; ++i) {
    if (seen(K::authentication_failed, "CN=simu-1,O=tadds,C=ZZ", "not authenticated") &&
        seen(K::authentication_failed, "", "unauthenticated participants may not join") &&
        seen(K::authenticated, "CN=mins,O=tadds,C=ZZ", "authenticated and authorized"))
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::string all;
  {
    std::lock_guard<std::mutex> lk(mu);
    for (const auto& e : events) all += e.message + "\n";
  }
  EXPECT_TRUE(seen(K::authentication_failed, "CN=simu-1,O=tadds,C=ZZ", "not authenticated")) << all;
  EXPECT_TRUE(seen(K::authentication_failed, "", "unauthenticated participants may not join")) << all;
  EXPECT_TRUE(seen(K::authenticated, "CN=mins,O=tadds,C=ZZ", "authenticated and authorized")) << all;
  const auto c = genuine.security_counters();
  EXPECT_EQ(c.authenticated, 1u) << all;
  EXPECT_EQ(c.authentication_failures, 2u) << all;
  // Only the authenticated peer has a subject to check writers against.
  EXPECT_EQ(genuine.remote_subject(tdds::fdds::InstanceHandle_t(mins.get()->guid())).value_or("none"),
            "CN=mins,O=tadds,C=ZZ");
  EXPECT_FALSE(genuine.remote_subject(tdds::fdds::InstanceHandle_t(self_signed.get()->guid())).has_value());
  EXPECT_FALSE(genuine.remote_subject(tdds::fdds::InstanceHandle_t(unsecured.get()->guid())).has_value());
}
