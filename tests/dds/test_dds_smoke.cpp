// Each tadds type published and received in-process over DDS with the project's profiles.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "dds_test_util.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/dds/topics.hpp"

// Inside namespace tadds: Fast DDS 2.9 declares a global ::dds namespace, so `using namespace tadds`
// would make dds:: ambiguous.
namespace tadds {
using namespace std::chrono_literals;

namespace {

template <class T>
class Collector {
 public:
  void add(const T& s) {
    std::lock_guard<std::mutex> l(m_);
    v_.push_back(s);
    cv_.notify_all();
  }
  bool wait_for(std::size_t n, std::chrono::milliseconds t) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, t, [&] { return v_.size() >= n; });
  }
  std::vector<T> get() {
    std::lock_guard<std::mutex> l(m_);
    return v_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<T> v_;
};

class DdsSmoke : public ::testing::Test {
 protected:
  DdsSmoke()
      : qos_(dds::QosProfiles::load(test::source_qos_file())),
        participant_(qos_, names_.participant, test::test_domain_id()) {}

  template <class T>
  std::vector<T> roundtrip(const std::string& base, const std::string& wprof, const std::string& rprof,
                           const std::vector<T>& samples) {
    Collector<T> got;
    const std::string topic = test::unique_topic(base);
    dds::Reader<T> reader(participant_, topic, rprof, [&](const T& s, const dds::fdds::SampleInfo&) { got.add(s); });
    dds::Writer<T> writer(participant_, topic, wprof);
    EXPECT_TRUE(writer.wait_for_readers(1, 10s)) << topic;
    for (const auto& s : samples) {
      EXPECT_TRUE(writer.write(s));
      std::this_thread::sleep_for(1ms);
    }
    EXPECT_TRUE(got.wait_for(samples.size(), 10s)) << topic;
    return got.get();
  }

  dds::ProfileNames names_;
  dds::QosProfiles qos_;
  dds::Participant participant_;
};

/// `n` increments at 200 Hz, every member varying.
std::vector<core::ImuIncrement> increments(int n) {
  std::vector<core::ImuIncrement> v;
  for (int i = 0; i < n; ++i) {
    core::ImuIncrement s;
    s.stamp_ns = 5'000'000LL * (i + 1);
    s.dt_s = 0.005;
    s.dtheta_b_rad = core::Vec3(1e-5 * i, 2e-6, -3e-7);
    s.dv_b_mps = core::Vec3(0.5, -0.01 * i, -0.049);
    s.seq = static_cast<std::uint64_t>(i);
    s.status = i == 7 ? 2u : 0u;
    v.push_back(s);
  }
  return v;
}

}  // namespace

TEST_F(DdsSmoke, ImuSampleReliable) {
  std::vector<tadds::ImuSample> in;
  for (const auto& s : increments(50)) in.push_back(dds::to_msg(s, 3));
  const auto out = roundtrip(dds::kImuTopic, "tadds.imu.reliable.writer", "tadds.imu.reliable.reader", in);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_TRUE(out[i] == in[i]) << i;
  const auto back = dds::from_msg(out.back());
  EXPECT_EQ(back.stamp_ns, 5'000'000LL * 50);
  EXPECT_EQ(back.dt_s, 0.005);
  EXPECT_EQ(back.dv_b_mps.y(), -0.49);
}

TEST_F(DdsSmoke, ImuSampleBestEffortDefaultProfile) {
  std::vector<tadds::ImuSample> in;
  for (int i = 0; i < 20; ++i) {
    core::ImuIncrement s;
    s.stamp_ns = 5'000'000LL * (i + 1);
    s.dt_s = 0.005;
    s.seq = static_cast<std::uint64_t>(i);
    in.push_back(dds::to_msg(s, 9));
  }
  // Best effort on one host over SHM: nothing is lost at this pace.
  const auto out = roundtrip(dds::kImuTopic, names_.imu_writer, names_.imu_reader, in);
  ASSERT_EQ(out.size(), in.size());
  EXPECT_EQ(out.front().sensor_id(), 9U);
}

TEST_F(DdsSmoke, ImuStreamSampleOnTheZeroCopyProfilesIsWrittenAndTakenAsLoans) {
  // Plain (its memory is its CDR form), unkeyed: what Fast DDS 2.9 data sharing and loans need.
  EXPECT_TRUE(dds::TypeSupportOf<tadds::ImuStreamSample>::type().is_plain());
  EXPECT_FALSE(dds::TypeSupportOf<tadds::ImuStreamSample>::type().m_isGetKeyDefined);
  const std::string topic = dds::imu_stream_topic(test::unique_topic(dds::kImuTopic), 4);
  Collector<tadds::ImuStreamSample> got;
  dds::Reader<tadds::ImuStreamSample> reader(
      participant_, topic, "tadds.imu.zero_copy.reader",
      [&](const tadds::ImuStreamSample& s, const dds::fdds::SampleInfo&) { got.add(s); });
  dds::Writer<tadds::ImuStreamSample> writer(participant_, topic, "tadds.imu.zero_copy.writer");
  EXPECT_TRUE(writer.loans());
  EXPECT_TRUE(reader.loans());
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));
  const std::vector<core::ImuIncrement> in = increments(40);
  for (const auto& s : in) {
    ASSERT_TRUE(writer.emplace([&](tadds::ImuStreamSample& m) { dds::to_msg(s, 4, m); }));
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(got.wait_for(in.size(), 10s));
  const auto out = got.get();
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].sensor_id(), 4u);
    const core::ImuIncrement b = dds::from_msg(out[i]);
    EXPECT_EQ(b.stamp_ns, in[i].stamp_ns);
    EXPECT_EQ(b.seq, in[i].seq);
    EXPECT_EQ(b.dt_s, in[i].dt_s);
    EXPECT_EQ(b.status, in[i].status);
    EXPECT_EQ(b.dtheta_b_rad, in[i].dtheta_b_rad);
    EXPECT_EQ(b.dv_b_mps, in[i].dv_b_mps);
  }
  EXPECT_EQ(writer.loaned_writes(), in.size());
  EXPECT_EQ(reader.loaned_takes(), in.size());
  EXPECT_EQ(reader.overwritten(), 0u);
  // write(const T&) takes the loan path too: the profile chooses, not the call.
  tadds::ImuStreamSample m;
  dds::to_msg(in.front(), 4, m);
  ASSERT_TRUE(writer.write(m));
  EXPECT_EQ(writer.loaned_writes(), in.size() + 1);
}

TEST_F(DdsSmoke, TheKeyedImuSampleOnADataSharingProfileIsRefusedWithTheReason) {
  const std::string topic = test::unique_topic(dds::kImuTopic);
  try {
    dds::Writer<tadds::ImuSample> writer(participant_, topic, "tadds.imu.zero_copy.writer");
    FAIL() << "a keyed writer with data sharing ON was created";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(topic), std::string::npos) << msg;
    EXPECT_NE(msg.find("tadds.imu.zero_copy.writer"), std::string::npos) << msg;
    EXPECT_NE(msg.find("keyed type tadds::ImuSample"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ImuStreamSample"), std::string::npos) << msg;
  }
  // The copying profiles take no loans.
  dds::Writer<tadds::ImuSample> keyed(participant_, topic, names_.imu_writer);
  EXPECT_FALSE(keyed.loans());
}

TEST_F(DdsSmoke, NavSolution) {
  std::vector<tadds::NavSolution> in;
  for (int i = 0; i < 30; ++i) {
    core::NavSample s;
    s.stamp_ns = 10'000'000LL * i;
    s.lat_rad = 0.78;
    s.lon_rad = 2.09;
    s.h_m = 5000.0;
    s.vel_n_mps = core::Vec3(200.0, 1.0 * i, 0.0);
    s.q_an = core::Quat(Eigen::AngleAxisd(0.1 * i, core::Vec3::UnitZ()));
    s.seq = static_cast<std::uint64_t>(i);
    in.push_back(dds::to_msg(s, 1));
  }
  const auto out = roundtrip(dds::kNavTopic, "tadds.nav.lossless.writer", "tadds.nav.lossless.reader", in);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_TRUE(out[i] == in[i]) << i;
  EXPECT_LT(dds::from_msg(out[7]).q_an.angularDistance(core::Quat(Eigen::AngleAxisd(0.7, core::Vec3::UnitZ()))), 1e-15);
}

TEST_F(DdsSmoke, AlignmentStateKeyedKeepLastPerSensor) {
  std::vector<tadds::AlignmentState> in;
  for (std::uint32_t sensor : {1U, 2U, 3U}) {
    tadds::AlignmentState m;
    m.sensor_id(sensor);
    m.variant(tadds::FILTER_VATT_WAVELET);
    m.zeta_rad({1e-3 * sensor, 0.0, -1e-3});
    m.health(tadds::HEALTH_CONVERGED);
    in.push_back(m);
  }
  const auto out = roundtrip(dds::kAlignmentTopic, names_.alignment_writer, names_.alignment_reader, in);
  ASSERT_EQ(out.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(out[i] == in[i]);
}

TEST_F(DdsSmoke, LateJoinerGetsLatestNavSolution) {
  const std::string topic = test::unique_topic(dds::kNavTopic);
  dds::Writer<tadds::NavSolution> writer(participant_, topic, names_.nav_writer);
  for (int i = 0; i < 5; ++i) {
    tadds::NavSolution m;
    m.source_id(1);
    m.seq(static_cast<std::uint64_t>(i));
    writer.write(m);
  }
  Collector<tadds::NavSolution> got;
  dds::Reader<tadds::NavSolution> reader(
      participant_, topic, names_.nav_reader,
      [&](const tadds::NavSolution& s, const dds::fdds::SampleInfo&) { got.add(s); });
  ASSERT_TRUE(got.wait_for(1, 10s));
  std::this_thread::sleep_for(200ms);
  const auto out = got.get();
  ASSERT_EQ(out.size(), 1U);  // transient local, keep last 1: only the latest
  EXPECT_EQ(out[0].seq(), 4U);
}

TEST_F(DdsSmoke, IncompatibleQosIsReportedByPolicyName) {
  const std::string topic = test::unique_topic(dds::kImuTopic);
  std::mutex m;
  std::vector<dds::EndpointEvent> events;
  auto on_event = [&](const dds::EndpointEvent& e) {
    std::lock_guard<std::mutex> l(m);
    events.push_back(e);
  };
  dds::Reader<tadds::ImuSample> reader(
      participant_, topic, "tadds.imu.reliable.reader", [](const tadds::ImuSample&, const dds::fdds::SampleInfo&) {},
      on_event);
  dds::Writer<tadds::ImuSample> writer(participant_, topic, "tadds.imu.writer");  // best effort
  const bool seen = dds::detail::wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        for (const auto& e : events)
          if (e.kind == dds::EndpointEvent::Kind::incompatible_qos) return true;
        return false;
      },
      10s);
  ASSERT_TRUE(seen);
  std::lock_guard<std::mutex> l(m);
  for (const auto& e : events) {
    if (e.kind != dds::EndpointEvent::Kind::incompatible_qos) continue;
    EXPECT_EQ(e.policy, "RELIABILITY");
    EXPECT_EQ(e.topic, topic);
    EXPECT_NE(e.message.find(topic), std::string::npos);
    EXPECT_NE(e.message.find("RELIABILITY"), std::string::npos);
  }
  EXPECT_EQ(reader.matched(), 0);
}

}  // namespace tadds
