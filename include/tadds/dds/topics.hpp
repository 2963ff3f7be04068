#pragma once
// Topic names and the default QoS profile names of the tadds roles. Every name can be
// overridden on the command line (--imu-topic, --qos-participant, ...) or through the structs.

#include <cstdint>
#include <string>

namespace tadds::dds {

/// ImuSample, keyed by sensor_id: SIMU increments (one instance per SIMU).
inline constexpr const char* kImuTopic = "tadds/imu";
/// NavSolution, keyed by source_id: MINS navigation.
inline constexpr const char* kNavTopic = "tadds/nav";
/// AlignmentState, keyed by sensor_id: the alignment estimate per SIMU.
inline constexpr const char* kAlignmentTopic = "tadds/alignment";

/// ImuStreamSample, unkeyed: one SIMU's increments on a topic of its own, "<imu topic>/<sensor_id>"
/// (e.g. "tadds/imu/1"). Used instead of the keyed topic when the IMU profiles turn data sharing ON
/// (tadds.imu.zero_copy): Fast DDS 2.9 shares data of unkeyed types only.
inline std::string imu_stream_topic(const std::string& imu_topic, std::uint32_t sensor_id) {
  return imu_topic + "/" + std::to_string(sensor_id);
}

struct TopicNames {
  std::string imu = kImuTopic;
  std::string nav = kNavTopic;
  std::string alignment = kAlignmentTopic;
};

/// Profile names in qos/tadds_qos.xml. The participant default is loopback-only: nothing leaves
/// the host unless a network profile (tadds.participant.default / .udp) is chosen. The IMU default
/// has no DDS deadline: the alignment participant keeps the deadline itself (3 sample periods,
/// AlignmentNodeConfig::imu_deadline_periods), because Fast DDS 2.9's deadline timers cost
/// +16-25 us per sample; tadds.imu.writer / .reader carry the 15 ms QoS deadline.
struct ProfileNames {
  std::string participant = "tadds.participant.loopback";
  std::string imu_writer = "tadds.imu.low_latency.writer";
  std::string imu_reader = "tadds.imu.low_latency.reader";
  std::string nav_writer = "tadds.nav.writer";
  std::string nav_reader = "tadds.nav.reader";
  std::string alignment_writer = "tadds.alignment.writer";
  std::string alignment_reader = "tadds.alignment.reader";
};

}  // namespace tadds::dds
