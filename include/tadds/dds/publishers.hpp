#pragma once
// The two publishing roles: a MINS publishes NavSolution, a SIMU publishes ImuSample. Each owns
// one writer created from a named profile on a Participant; publish() converts a core sample
// field for field and writes it. No math here.

#include <cstdint>
#include <memory>
#include <string>

#include "tadds/core/types.hpp"
#include "tadds/dds/participant.hpp"

namespace tadds::dds {

class MinsPublisher {
 public:
  MinsPublisher(Participant& p, const std::string& topic, const std::string& profile, std::uint32_t source_id,
                EventCallback on_event = {})
      : source_id_(source_id), writer_(p, topic, profile, std::move(on_event)) {}
  bool publish(const core::NavSample& s);
  Writer<tadds::NavSolution>& writer() { return writer_; }
  std::uint32_t source_id() const { return source_id_; }

 private:
  std::uint32_t source_id_;
  Writer<tadds::NavSolution> writer_;
};

/// On a writer profile with data sharing ON (tadds.imu.zero_copy.writer) the SIMU publishes
/// ImuStreamSample on its own topic (imu_stream_topic) from loaned samples; on any other, ImuSample
/// on the keyed topic.
class SimuPublisher {
 public:
  SimuPublisher(Participant& p, const std::string& topic, const std::string& profile, std::uint32_t sensor_id,
                EventCallback on_event = {});
  bool publish(const core::ImuIncrement& s);
  WriterBase& writer() { return keyed_ ? static_cast<WriterBase&>(*keyed_) : *stream_; }
  std::uint32_t sensor_id() const { return sensor_id_; }
  /// The topic written: the keyed IMU topic, or this sensor's own.
  const std::string& topic() const { return topic_; }

 private:
  std::uint32_t sensor_id_;
  std::string topic_;
  std::unique_ptr<Writer<tadds::ImuSample>> keyed_;
  std::unique_ptr<Writer<tadds::ImuStreamSample>> stream_;
};

}  // namespace tadds::dds
