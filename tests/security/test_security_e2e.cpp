// DDS-Security end to end, every role a process on loopback: a secured `tadds run` gives the
// unsecured result to 1e-9, and intruders on the same domain change nothing: (a) unsecured
// participants, (b) a self-signed identity, (c) a SIMU identity publishing navigation, (d) a
// monitor identity publishing IMU samples, a SIMU identity publishing another station's sensor_id,
// (e) a tampered permissions document, (f) an expired certificate. Each intruder test runs a
// secured `tadds run` (reliable, flat out: self-paced, so a loaded machine slows it down but
// loses nothing) with its intruders started once the alignment participant is up (the publishers
// start 8 s later, after the handshakes), and compares the alignment with `tadds align --offline`
// on the same flight.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../cli/cli_test_util.hpp"
#include "background.hpp"
#include "security_test_util.hpp"

namespace fs = std::filesystem;
using tadds::test::Background;
using tadds::test::last_row;
using tadds::test::read_text;
using tadds::test::SecTopics;

namespace {

tadds::test::Cmd tadds_cmd(const std::string& args) {
  return tadds::test::run_tadds(args);
}

int domain() {
  return tadds::test::test_domain_id();
}

std::string common(const SecTopics& t) {
  return " --domain " + std::to_string(domain()) + t.args();
}

/// `tadds align --offline` on the flight of seed 5 (what a lossless live run must give).
fs::path offline_reference(const fs::path& d) {
  const auto sim = tadds_cmd("simulate --seed 5 --out " + (d / "sim").string());
  EXPECT_EQ(sim.rc, 0) << sim.out;
  const auto off =
      tadds_cmd("align --offline --mins-wait 1000000 --installation " + (d / "sim" / "installation.yaml").string() +
                " --mins " + (d / "sim" / "mins_nav.csv").string() + " --simu " +
                (d / "sim" / "simu_1_imu.csv").string() + " --out " + (d / "offline.csv").string());
  EXPECT_EQ(off.rc, 0) << off.out;
  return d / "offline.csv";
}

void expect_same_alignment(const fs::path& live, const fs::path& reference) {
  const auto a = last_row(live);
  const auto b = last_row(reference);
  ASSERT_EQ(a.size(), b.size()) << live << " vs " << reference;
  ASSERT_GT(a.size(), 50u);
  for (const auto& [col, v] : b) {
    ASSERT_TRUE(a.count(col)) << col;
    EXPECT_NEAR(a.at(col), v, 1e-9) << col << " (" << live << " vs " << reference << ")";
  }
  EXPECT_GT(a.at("vel_updates"), 90.0);
}

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

/// A line of `text` that contains every one of `parts`.
bool line_with(const std::string& text, const std::vector<std::string>& parts) {
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) {
    bool all = true;
    for (const auto& p : parts) all = all && has(line, p);
    if (all) return true;
  }
  return false;
}

struct Intruder {
  std::string name;
  std::string args;  ///< tadds arguments (the domain and topics are added)
};

struct SecuredRun {
  fs::path dir, pki, intruders;
  SecTopics topics = tadds::test::sec_topics();
  int rc = -1;
  std::string out, align_log;
  std::map<std::string, std::string> logs;  ///< intruder name -> its output
  std::map<std::string, int> rcs;           ///< intruder name -> exit code (-1: was still running, stopped)
};

/// A secured `tadds run` (reliable, flat out) with `make(run)`'s intruders started once the
/// alignment participant is up; they are stopped when the run ends.
SecuredRun secured_run_with(const std::string& tag,
                            const std::function<std::vector<Intruder>(const SecuredRun&)>& make) {
  SecuredRun r;
  r.dir = tadds::test::tmp_dir("sec_" + tag);
  r.pki = r.dir / "pki";
  r.intruders = tadds::test::make_pki(r.pki, r.topics);
  Background run("run --security " + r.pki.string() +
                     " --reliable --speed max --no-plots --seed 5 --timeout 200 --out " + (r.dir / "run").string() +
                     common(r.topics),
                 (r.dir / "run.out").string());
  // The alignment participant is up once its log says so.
  for (int i = 0; i < 600 && !has(read_text(r.dir / "run" / "align.log"), "align: domain"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::vector<std::unique_ptr<Background>> bg;
  const auto list = make(r);
  for (const auto& i : list)
    bg.push_back(std::make_unique<Background>(i.args + common(r.topics), (r.dir / (i.name + ".log")).string()));
  r.rc = run.wait(std::chrono::seconds(240));
  if (r.rc < 0) r.rc = run.stop();
  for (std::size_t k = 0; k < list.size(); ++k) {
    r.rcs[list[k].name] = bg[k]->wait(std::chrono::milliseconds(0));
    bg[k]->stop();
    r.logs[list[k].name] = bg[k]->output();
  }
  r.out = run.output();
  r.align_log = read_text(r.dir / "run" / "align.log");
  return r;
}

/// secured_run_with(tag, make), once more when `stalled(align log)` says that Fast DDS 2.9.1 left the
/// handshake of `who` and the aligner stalled (a race of its own, docs/latency.md "A secure case
/// that is never answered joins again"): the check under test was then never reached.
SecuredRun secured_run_unless_stalled(const std::string& tag,
                                      const std::function<std::vector<Intruder>(const SecuredRun&)>& make,
                                      const std::function<bool(const std::string&)>& stalled, const std::string& who) {
  SecuredRun r = secured_run_with(tag, make);
  if (stalled(r.align_log)) {
    std::fprintf(stderr, "the %s / align handshake stalled (Fast DDS 2.9.1): running the scenario again\n",
                 who.c_str());
    r = secured_run_with(tag, make);
  }
  return r;
}

/// The aligner finished without a single IMU sample: the genuine simu-1's handshake stalled.
bool no_imu_taken(const std::string& align_log) {
  return has(align_log, "publishers done") && has(align_log, ", 0 IMU and ");
}

}  // namespace

TEST(SecureRun, EqualsTheUnsecuredRunTo1e9) {
  const fs::path d = tadds::test::tmp_dir("sec_equal");
  const SecTopics t = tadds::test::sec_topics();
  const std::string base = " --reliable --speed max --no-plots --seed 5 --timeout 300" + common(t);
  const auto plain = tadds_cmd("run" + base + " --out " + (d / "plain").string());
  ASSERT_EQ(plain.rc, 0) << plain.out;
  const auto secure = tadds_cmd("run --secure" + base + " --out " + (d / "secure").string());
  ASSERT_EQ(secure.rc, 0) << secure.out << read_text(d / "secure" / "align.log");
  EXPECT_TRUE(has(secure.out, "DDS-Security material for stations 1 made in")) << secure.out;
  EXPECT_TRUE(has(secure.out, "converged")) << secure.out;
  expect_same_alignment(d / "secure" / "align_1.csv", d / "plain" / "align_1.csv");
  // Every role had its own identity on the secure profile, and nobody was refused.
  const std::string align = read_text(d / "secure" / "align.log");
  EXPECT_TRUE(has(align, "DDS-Security identity 'align' (CN=align,O=tadds,C=ZZ")) << align;
  EXPECT_TRUE(has(align, "participant profile 'tadds.participant.secure'")) << align;
  EXPECT_TRUE(line_with(align, {"CN=mins,O=tadds,C=ZZ", "authenticated and authorized"})) << align;
  EXPECT_TRUE(line_with(align, {"CN=simu-1,O=tadds,C=ZZ", "authenticated and authorized"})) << align;
  EXPECT_TRUE(has(align, "0 refused, 0 endpoints denied by access control, 0 IMU samples")) << align;
  EXPECT_TRUE(has(read_text(d / "secure" / "mins.log"), "DDS-Security identity 'mins'"));
  EXPECT_TRUE(has(read_text(d / "secure" / "simu-1.log"), "DDS-Security identity 'simu-1'"));
}

TEST(SecureIntruders, UnsecuredParticipantsDiscoverNothingAndReadNothing) {
  const auto r = secured_run_unless_stalled(
      "unsecured",
      [](const SecuredRun& s) {
        return std::vector<Intruder>{
            // On the alignment topic: the fake MINS (navigation) is unsecured too and would match a reader of it.
            {"echo",
             "echo " + s.topics.alignment + " --count 1 --timeout 20 --qos-participant tadds.participant.loopback_udp"},
            {"fake_mins", "mins --speed 8 --qos-participant tadds.participant.loopback_udp"}};
      },
      no_imu_taken, "simu-1");
  ASSERT_EQ(r.rc, 0) << r.out << r.align_log;
  expect_same_alignment(r.dir / "run" / "align_1.csv", offline_reference(r.dir));
  // The reader got no sample and matched no writer; the fake MINS matched no reader.
  EXPECT_NE(r.rcs.at("echo"), 0) << r.logs.at("echo");
  EXPECT_TRUE(has(r.logs.at("echo"), "0 of 1 samples")) << r.logs.at("echo");
  EXPECT_FALSE(has(r.logs.at("echo"), "matched a")) << r.logs.at("echo");
  EXPECT_FALSE(has(r.logs.at("fake_mins"), "matched a")) << r.logs.at("fake_mins");
  EXPECT_TRUE(has(r.logs.at("fake_mins"), "mins: source 1")) << r.logs.at("fake_mins");  // it did run
  // The aligner refused them (unauthenticated) and followed only the genuine MINS.
  EXPECT_TRUE(line_with(r.align_log, {"unsecured", "unauthenticated participants may not join"})) << r.align_log;
  EXPECT_TRUE(has(r.align_log, "other MINS source 0")) << r.align_log;
}

TEST(SecureIntruders, SelfSignedIdentityIsRejectedAndBadFilesRefusedAtStart) {
  // If the genuine simu-1 and the aligner never authenticated each other, no IMU sample reached
  // the aligner and nothing of the intruders was tested (as in
  // ASimuIdentityCannotPublishAnotherStationsSensor below).
  const auto r = secured_run_unless_stalled(
      "selfsigned",
      [](const SecuredRun& s) {
        const std::string in = s.intruders.string();
        return std::vector<Intruder>{
            {"selfsigned", "simu --speed 8 --sensor-id 1 --security " + in +
                               "/selfsigned --identity simu-1 --qos-participant tadds.participant.secure_udp "
                               "--qos-imu-writer tadds.imu.reliable.writer"},
            {"tampered", "simu --sensor-id 1 --security " + in + "/tampered --identity simu-1"},
            {"expired", "simu --sensor-id 1 --security " + in + "/expired --identity simu-1"}};
      },
      [](const std::string& log) { return !has(log, "(CN=simu-1,O=tadds,C=ZZ) authenticated and authorized"); },
      "simu-1");
  ASSERT_EQ(r.rc, 0) << r.out << r.align_log;
  expect_same_alignment(r.dir / "run" / "align_1.csv", offline_reference(r.dir));
  // (b) it ran, its peers did not accept it, it matched nothing, no sample of it was taken.
  const std::string& self = r.logs.at("selfsigned");
  EXPECT_TRUE(has(self, "DDS-Security identity 'simu-1'")) << self;
  EXPECT_TRUE(has(self, "refused by authentication")) << self;
  EXPECT_FALSE(has(self, "matched a")) << self;
  EXPECT_TRUE(has(r.align_log, "0 IMU samples from a writer not authenticated")) << r.align_log;
  EXPECT_TRUE(has(r.align_log, "publisher restarts 0")) << r.align_log;
  // (e) (f) refused at start, naming the file and the reason.
  EXPECT_EQ(r.rcs.at("tampered"), 1) << r.logs.at("tampered");
  EXPECT_TRUE(has(r.logs.at("tampered"), "tampered/simu-1/permissions.p7s")) << r.logs.at("tampered");
  EXPECT_TRUE(has(r.logs.at("tampered"), "changed after signing")) << r.logs.at("tampered");
  EXPECT_EQ(r.rcs.at("expired"), 1) << r.logs.at("expired");
  EXPECT_TRUE(has(r.logs.at("expired"), "expired/simu-1/cert.pem")) << r.logs.at("expired");
  EXPECT_TRUE(has(r.logs.at("expired"), "expired on 2021-01-01")) << r.logs.at("expired");
}

TEST(SecureIntruders, IdentitiesPublishingWhatTheirPermissionsDoNotGrantAreDenied) {
  // The lenient intruder holds simu-1's identity too, so the genuine simu-1's stalled handshake
  // shows as an aligner that took no IMU sample at all (the run then has no alignment to compare).
  const auto r = secured_run_unless_stalled(
      "wrong_topic",
      [](const SecuredRun& s) {
        const std::string pki = s.pki.string(), lenient = s.intruders.string() + "/lenient";
        const std::string udp = " --qos-participant tadds.participant.secure_udp";
        const std::string reliable_imu = " --qos-imu-writer tadds.imu.reliable.writer";  // as the run's reader
        return std::vector<Intruder>{
            // Stock Fast DDS refuses the writer in the intruder's own process...
            {"simu_as_mins", "mins --security " + pki + " --identity simu-1"},
            {"monitor_as_simu", "simu --sensor-id 1 --security " + pki + " --identity monitor"},
            // ... and one that skips its own checks (a lenient local governance) is denied by the aligner.
            {"simu_as_mins_lenient", "mins --speed 8 --security " + lenient + " --identity simu-1" + udp},
            {"monitor_as_simu_lenient",
             "simu --speed 8 --sensor-id 1 --security " + lenient + " --identity monitor" + udp + reliable_imu}};
      },
      no_imu_taken, "simu-1");
  ASSERT_EQ(r.rc, 0) << r.out << r.align_log;
  expect_same_alignment(r.dir / "run" / "align_1.csv", offline_reference(r.dir));
  const auto& t = r.topics;
  // (c) (d) refused in their own process, naming the topic and what the identity may do.
  EXPECT_EQ(r.rcs.at("simu_as_mins"), 1) << r.logs.at("simu_as_mins");
  EXPECT_TRUE(has(r.logs.at("simu_as_mins"), "do not allow publishing '" + t.nav + "': they allow " + t.imu))
      << r.logs.at("simu_as_mins");
  EXPECT_EQ(r.rcs.at("monitor_as_simu"), 1) << r.logs.at("monitor_as_simu");
  EXPECT_TRUE(has(r.logs.at("monitor_as_simu"), "do not allow publishing '" + t.imu + "': they allow none"))
      << r.logs.at("monitor_as_simu");
  // The lenient ones: denied by the aligner's access control, reported with identity and topic.
  EXPECT_TRUE(line_with(r.align_log, {"refused by access control on topic '" + t.nav + "'", "CN=simu-1"}))
      << r.align_log;
  EXPECT_TRUE(line_with(r.align_log, {"refused by access control on topic '" + t.imu + "'", "CN=monitor"}))
      << r.align_log;
  EXPECT_FALSE(has(r.logs.at("simu_as_mins_lenient"), "matched a")) << r.logs.at("simu_as_mins_lenient");
  EXPECT_FALSE(has(r.logs.at("monitor_as_simu_lenient"), "matched a")) << r.logs.at("monitor_as_simu_lenient");
  // The aligner never followed them.
  EXPECT_TRUE(has(r.align_log, "other MINS source 0")) << r.align_log;
  EXPECT_TRUE(has(r.align_log, "publisher restarts 0")) << r.align_log;
  EXPECT_TRUE(has(r.align_log, "2 endpoints denied by access control")) << r.align_log;
}

TEST(SecureIntruders, ASimuIdentityCannotPublishAnotherStationsSensor) {
  // simu-2 is a valid identity: if it and the aligner are still not authenticated 10 s after
  // discovery, their handshake stalled and the intruder never reached the check under test.
  const auto r = secured_run_unless_stalled(
      "wrong_sensor",
      [](const SecuredRun& s) {
        return std::vector<Intruder>{{"simu2_as_1", "simu --speed 8 --sensor-id 1 --security " + s.pki.string() +
                                                        " --identity simu-2 --qos-participant "
                                                        "tadds.participant.secure_udp --qos-imu-writer "
                                                        "tadds.imu.reliable.writer"}};
      },
      [](const std::string& log) {
        return has(log, "(CN=simu-2,O=tadds,C=ZZ) (claimed CA CN=tadds identity CA,O=tadds,C=ZZ) not authenticated");
      },
      "simu-2");
  ASSERT_EQ(r.rc, 0) << r.out << r.align_log;
  expect_same_alignment(r.dir / "run" / "align_1.csv", offline_reference(r.dir));
  // DDS lets simu-2 publish the IMU topic (its permissions grant it) ...
  EXPECT_TRUE(has(r.logs.at("simu2_as_1"), "writer matched a reader")) << r.logs.at("simu2_as_1");
  // ... the aligner refuses sensor 1 from it, says so, and its alignment never restarted.
  EXPECT_TRUE(line_with(r.align_log, {"sensor 1: samples of writer", "CN=simu-2",
                                      "only the writer authenticated as "
                                      "'simu-1'"}))
      << r.align_log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.align_log, m, std::regex(R"((\d+) IMU samples from a writer not authenticated)")))
      << r.align_log;
  EXPECT_GT(std::stoul(m[1]), 0u);
  EXPECT_TRUE(has(r.align_log, "publisher restarts 0")) << r.align_log;
}

TEST(SecurePublishers, ASecurePublisherWhoseReaderNeverMatchesJoinsAgainWithANewParticipant) {
  // The reader comes up only after the publisher's first 4 s: the SIMU's participant joins again
  // (as after a stalled handshake, which Fast DDS 2.9.1 never restarts) and its samples arrive.
  // With no reader at all it gives up after two new participants, at its --wait-timeout.
  const fs::path d = tadds::test::tmp_dir("sec_pub_rejoin");
  const SecTopics t = tadds::test::sec_topics();
  tadds::test::make_pki(d / "pki", t);
  const std::string sec = " --security " + (d / "pki").string() + " --identity ";
  {
    Background simu("simu --speed 4 --wait-readers 1 --wait-timeout 30" + sec + "simu-1" + common(t),
                    (d / "simu.log").string());
    std::this_thread::sleep_for(std::chrono::milliseconds(5000));
    Background echo("echo " + t.imu + " --count 20 --timeout 25" + sec + "monitor" + common(t),
                    (d / "echo.log").string());
    EXPECT_EQ(echo.wait(std::chrono::seconds(40)), 0) << read_text(d / "echo.log") << read_text(d / "simu.log");
    simu.stop();
    const std::string log = read_text(d / "simu.log");
    EXPECT_TRUE(has(log, "joining again with a new participant (1 of 2)")) << log;
  }
  const auto r = tadds_cmd("mins --speed 4 --wait-readers 1 --wait-timeout 10" + sec + "mins" + common(t));
  EXPECT_NE(r.rc, 0) << r.out;
  EXPECT_TRUE(has(r.out, "(2 of 2)")) << r.out;
  EXPECT_FALSE(has(r.out, "(3 of 2)")) << r.out;
  EXPECT_TRUE(has(r.out, "1 reader(s) did not match within 10 s")) << r.out;
}

TEST(SecureLatency, TheSecureCasesRunBesideTheirPlainBaseline) {
  // The cost cases of docs/performance.md, short: every case answered, over its own protection.
  const fs::path d = tadds::test::tmp_dir("sec_latency");
  const SecTopics t = tadds::test::sec_topics();
  tadds::test::make_pki(d / "pki", t, "--latency");
  const auto r = tadds_cmd(
      "latency run --transports udp,secure-auth,secure-sign,secure-encrypt --types imu,nav "
      "--baselines none --samples 100 --warmup 10 --quiet --security " +
      (d / "pki").string() + " --identity latency --domain " + std::to_string(domain()) + " --out-dir " +
      (d / "out").string() + " --no-plot");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* tr : {"udp", "secure-auth", "secure-sign", "secure-encrypt"})
    for (const char* ty : {"ImuSample/tadds.imu.low_latency", "NavSolution/tadds.nav"})
      EXPECT_TRUE(std::regex_search(r.out, std::regex(std::string("\\n") + tr + "/" + ty + " +UDPv4 +[0-9]+ +100 +0 ")))
          << tr << "/" << ty << "\n"
          << r.out;
  const std::string summary = read_text(d / "out" / "summary.json");
  EXPECT_TRUE(has(summary, "\"identity\": \"latency\"")) << summary.substr(0, 2000);
}

TEST(SecureLatency, ASecureCaseWhoseEchoNeverAnsweredJoinsAgainWithANewParticipant) {
  // The echo side comes up only after the first attempt timed out: the ping side's participant
  // joins again (as after a stalled handshake), and the case is measured in full. Without the
  // new participant the case fails; with no echo at all it gives up after two new ones.
  const fs::path d = tadds::test::tmp_dir("sec_latency_rejoin");
  const SecTopics t = tadds::test::sec_topics();
  tadds::test::make_pki(d / "pki", t, "--latency");
  const std::string common_args = " --transports secure-auth --types imu --baselines none --security " +
                                  (d / "pki").string() + " --identity latency --domain " + std::to_string(domain()) +
                                  " --topic-prefix tadds/latency/" + std::to_string(::getpid()) + "/rejoin";
  {
    Background ping(
        "latency ping" + common_args + " --samples 50 --warmup 5 --quiet --no-plot --discovery-timeout-ms 3000",
        (d / "ping.log").string());
    std::this_thread::sleep_for(std::chrono::milliseconds(4000));
    Background pong("latency pong" + common_args, (d / "pong.log").string());
    EXPECT_EQ(ping.wait(std::chrono::seconds(30)), 0) << read_text(d / "ping.log");
    pong.stop();
    const std::string log = read_text(d / "ping.log");
    EXPECT_TRUE(has(log, "joining again with a new participant (1 of 2)")) << log;
    EXPECT_TRUE(
        std::regex_search(log, std::regex(R"(\nsecure-auth/ImuSample/tadds.imu.low_latency +UDPv4 +[0-9]+ +50 +0 )")))
        << log;
  }
  // No echo side at all: two new participants, then the case fails and says why.
  const auto r = tadds_cmd("latency ping" + common_args +
                           " --samples 10 --warmup 1 --quiet --no-plot --discovery-timeout-ms 1000");
  EXPECT_NE(r.rc, 0) << r.out;
  EXPECT_TRUE(has(r.out, "(2 of 2)")) << r.out;
  EXPECT_FALSE(has(r.out, "(3 of 2)")) << r.out;
  EXPECT_TRUE(has(r.out, "no echo answered within 1.0 s")) << r.out;
}
