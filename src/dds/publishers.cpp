#include "tadds/dds/publishers.hpp"

#include "tadds/dds/convert.hpp"
#include "tadds/dds/topics.hpp"

namespace tadds::dds {

bool MinsPublisher::publish(const core::NavSample& s) {
  return writer_.write(to_msg(s, source_id_));
}

SimuPublisher::SimuPublisher(Participant& p, const std::string& topic, const std::string& profile,
                             std::uint32_t sensor_id, EventCallback on_event)
    : sensor_id_(sensor_id) {
  if (p.data_sharing_on(ProfileKind::data_writer, profile)) {
    topic_ = imu_stream_topic(topic, sensor_id);
    stream_ = std::make_unique<Writer<tadds::ImuStreamSample>>(p, topic_, profile, std::move(on_event));
  } else {
    topic_ = topic;
    keyed_ = std::make_unique<Writer<tadds::ImuSample>>(p, topic_, profile, std::move(on_event));
  }
}

bool SimuPublisher::publish(const core::ImuIncrement& s) {
  if (keyed_) return keyed_->write(to_msg(s, sensor_id_));
  return stream_->emplace([&](tadds::ImuStreamSample& m) { to_msg(s, sensor_id_, m); });
}

}  // namespace tadds::dds
