// Fast DDS <-> Cyclone DDS: every tadds type written by Fast DDS is read by Cyclone DDS (types from
// Cyclone's idlc on the same IDL) and written back, then read by Fast DDS and compared field for
// field. Proves the IDL is vendor-neutral on the wire (final extensibility, XCDR1, same type names
// and keys).
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "../dds/dds_test_util.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/dds/topics.hpp"

extern char** environ;

namespace tadds {
namespace {

using namespace std::chrono_literals;

/// The Cyclone echo peer as a child process, killed if still running at the end.
class CyclonePeer {
 public:
  /// `option`: "" (reliable), "best_effort", or "xcdr2" (its writer offers only XCDR2).
  CyclonePeer(const std::string& type, const std::string& topic, int count, const std::string& option = {}) {
    const std::string uri = std::string("CYCLONEDDS_URI=file://") + TADDS_CYCLONE_CONFIG;
    std::vector<std::string> env_s{uri};
    for (char** e = environ; *e != nullptr; ++e)
      if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) env_s.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& s : env_s) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::vector<std::string> args_s{TADDS_CYCLONE_ECHO, type, topic, std::to_string(count),
                                    std::to_string(test::test_domain_id())};
    if (!option.empty()) args_s.push_back(option);
    std::vector<char*> argv;
    for (auto& s : args_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    if (posix_spawn(&pid_, TADDS_CYCLONE_ECHO, &fa, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    out_ = ::fdopen(fds[0], "r");
  }
  /// Blocks until the peer prints its "matched" line (true) or exits (false).
  bool wait_matched() {
    if (out_ == nullptr) return false;
    char line[512];
    while (std::fgets(line, sizeof line, out_) != nullptr)
      if (std::strncmp(line, "matched", 7) == 0) return true;
    return false;
  }
  ~CyclonePeer() {
    if (out_ != nullptr) std::fclose(out_);
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  int wait_exit() {
    int st = 0;
    ::waitpid(pid_, &st, 0);
    reaped_ = true;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  FILE* out_ = nullptr;
};

template <class T>
void echo_through_cyclone(const std::string& type, const std::string& base, const std::string& wprof,
                          const std::string& rprof, const std::vector<T>& samples, const std::string& option = {}) {
  const auto qos = dds::QosProfiles::load(test::source_qos_file());
  dds::Participant p(qos, dds::ProfileNames{}.participant, test::test_domain_id());
  const std::string topic = test::unique_topic(base);
  std::mutex m;
  std::vector<T> got;
  dds::Reader<T> reader(p, topic + "/echo", rprof, [&](const T& s, const dds::fdds::SampleInfo&) {
    std::lock_guard<std::mutex> l(m);
    got.push_back(s);
  });
  dds::Writer<T> writer(p, topic, wprof);
  CyclonePeer peer(type, topic, static_cast<int>(samples.size()), option);
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(writer.wait_for_readers(1, 20s)) << "Cyclone reader never matched the Fast DDS writer";
  ASSERT_TRUE(reader.wait_for_writers(1, 20s)) << "Cyclone writer never matched the Fast DDS reader";
  ASSERT_TRUE(peer.wait_matched()) << "the Cyclone peer exited before matching";
  for (const auto& s : samples) {
    ASSERT_TRUE(writer.write(s));
    std::this_thread::sleep_for(1ms);
  }
  const bool all = dds::detail::wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return got.size() >= samples.size();
      },
      20s);
  EXPECT_TRUE(all);
  EXPECT_EQ(peer.wait_exit(), 0);
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(got.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_TRUE(got[i] == samples[i]) << type << " sample " << i;
}

}  // namespace

/// 20 IMU samples of sensor 11 (ImuSample and ImuStreamSample have the same members).
template <class Imu>
std::vector<Imu> imu_samples() {
  std::vector<Imu> in;
  for (int i = 0; i < 20; ++i) {
    Imu m;
    m.sensor_id(11);
    m.seq(static_cast<std::uint64_t>(i));
    m.stamp_ns(5'000'000LL * (i + 1) + 123);
    m.interval_ns(5'000'000);
    m.dtheta_b({1e-5 * i, -2.5e-6, 3.75e-7});
    m.dv_b({0.01, -0.02 * i, -0.04903325});
    m.status(i % 2 ? tadds::IMU_STATUS_SIMULATED : 0);
    in.push_back(m);
  }
  return in;
}

TEST(InteropCyclone, ImuSample) {
  echo_through_cyclone<tadds::ImuSample>("imu", dds::kImuTopic, "tadds.imu.reliable.writer",
                                         "tadds.imu.reliable.reader", imu_samples<tadds::ImuSample>());
}

TEST(InteropCyclone, ImuStreamSampleFromTheZeroCopyProfilesReachesAnotherVendor) {
  // A data-sharing writer serves a reader that cannot share (Cyclone DDS) through the transports,
  // and a data-sharing reader takes the other vendor's samples the same way.
  echo_through_cyclone<tadds::ImuStreamSample>("imu_stream", dds::imu_stream_topic(dds::kImuTopic, 11),
                                               "tadds.imu.zero_copy.writer", "tadds.imu.zero_copy.reader",
                                               imu_samples<tadds::ImuStreamSample>(), "best_effort");
}

TEST(InteropCyclone, NavSolution) {
  std::vector<tadds::NavSolution> in;
  for (int i = 0; i < 20; ++i) {
    tadds::NavSolution m;
    m.source_id(1);
    m.seq(static_cast<std::uint64_t>(i));
    m.stamp_ns(10'000'000LL * i);
    m.lat_rad(0.6981317007977318);
    m.lon_rad(1.9198621771937625);
    m.height_m(6000.0 + i);
    m.vel_n_mps({200.0, -0.5 * i, 0.25});
    m.q_an({0.9238795325112867, 0.0, 0.0, 0.3826834323650898});
    m.omega_ia_a_radps({1e-4, -2e-4, 0.05});
    m.f_a_mps2({0.1, 0.2, -9.79});
    m.validity(tadds::NAV_VALID_ALL);
    in.push_back(m);
  }
  echo_through_cyclone<tadds::NavSolution>("nav", dds::kNavTopic, "tadds.nav.lossless.writer",
                                           "tadds.nav.lossless.reader", in);
}

TEST(InteropCyclone, AlignmentState) {
  std::vector<tadds::AlignmentState> in;
  for (int i = 0; i < 10; ++i) {
    tadds::AlignmentState m;
    m.sensor_id(static_cast<std::uint32_t>(1 + i % 3));
    m.seq(static_cast<std::uint64_t>(i));
    m.stamp_ns(100'000'000LL * i);
    m.variant(i % 2 ? tadds::FILTER_VATT_WAVELET : tadds::FILTER_V);
    m.q_bn({1.0, 0.0, 0.0, 0.0});
    m.zeta_rad({1e-3 * i, -2e-4, 5e-4});
    m.zeta_sigma_rad({1e-4, 1e-4, 2e-4});
    m.gyro_bias_b_radps({4.8e-6, 0.0, -4.8e-6});
    m.vel_innov_nis(2.5);
    m.att_updates(static_cast<std::uint32_t>(20 * i));
    m.imu_samples(static_cast<std::uint64_t>(2000 * i));
    m.denoise_delay_s(0.64);
    m.health(tadds::HEALTH_CONVERGED | tadds::HEALTH_IMU_GAP);
    in.push_back(m);
  }
  // Keep-last-1 per instance on the reading side would coalesce; the lossless reader profile of
  // the alignment topic is the IMU one's shape, so use reliable keep-all endpoints here.
  echo_through_cyclone<tadds::AlignmentState>("alignment", dds::kAlignmentTopic, "tadds.imu.reliable.writer",
                                              "tadds.imu.reliable.reader", in);
}

TEST(InteropCyclone, AWriterOfferingOnlyXcdr2MatchesDeliversNothingAndIsReportedSilent) {
  // Fast DDS 2.9 matches a writer that offers only XCDR2 and drops its samples without an event;
  // the tadds reader names it once it has been matched that long without a readable sample.
  const auto qos = dds::QosProfiles::load(test::source_qos_file());
  dds::Participant p(qos, dds::ProfileNames{}.participant, test::test_domain_id());
  const std::string topic = test::unique_topic(dds::kImuTopic);
  std::atomic<int> got{0};
  dds::Reader<tadds::ImuSample> reader(p, topic + "/echo", "tadds.imu.reliable.reader",
                                       [&](const tadds::ImuSample&, const dds::fdds::SampleInfo&) { ++got; });
  dds::Writer<tadds::ImuSample> writer(p, topic, "tadds.imu.reliable.writer");
  CyclonePeer peer("imu", topic, 5, "xcdr2");
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(writer.wait_for_readers(1, 20s));
  ASSERT_TRUE(reader.wait_for_writers(1, 20s));
  ASSERT_TRUE(peer.wait_matched());
  EXPECT_TRUE(reader.silent_writers(std::chrono::hours(1)).empty());  // not silent for that long yet
  for (int i = 0; i < 5; ++i) {
    tadds::ImuSample m;
    m.sensor_id(3);
    m.seq(static_cast<std::uint64_t>(i));
    m.stamp_ns(5'000'000LL * (i + 1));
    m.interval_ns(5'000'000);
    ASSERT_TRUE(writer.write(m));
  }
  std::vector<dds::fdds::InstanceHandle_t> silent;
  ASSERT_TRUE(dds::detail::wait_until(
      [&] {
        auto s = reader.silent_writers(std::chrono::seconds(1));
        silent.insert(silent.end(), s.begin(), s.end());
        return !silent.empty();
      },
      20s))
      << "the XCDR2-only writer was not reported";
  EXPECT_EQ(peer.wait_exit(), 0);  // it read and wrote back all five
  EXPECT_EQ(got.load(), 0);
  EXPECT_EQ(silent.size(), 1u);
  EXPECT_TRUE(reader.silent_writers(std::chrono::seconds(0)).empty());  // each reported once
}

}  // namespace tadds
