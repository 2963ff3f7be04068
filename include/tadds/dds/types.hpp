#pragma once
// Generated type support (built from idl/*.idl by fastddsgen at build time) and a trait that
// maps each data type to the TopicDataType registered for it.

#include <fastcdr/exceptions/Exception.h>
#include <tadds/msg/AlignmentStatePubSubTypes.h>
#include <tadds/msg/ImuSamplePubSubTypes.h>
#include <tadds/msg/NavSolutionPubSubTypes.h>

namespace tadds::dds {

/// The generated type support with a deserialize() that refuses every payload it cannot read. The
/// generated one returns false only for a payload too short; for a bad encapsulation header
/// (e.g. a first byte that is not 0) Fast CDR throws, and the exception would leave
/// DataReader::take_next_sample on a Fast DDS thread: one malformed sample from any peer would
/// end the process. Fast DDS drops a sample whose deserialize() returns false.
template <class Generated>
class CheckedTypeSupport : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

template <class T>
struct TypeSupportOf;

template <>
struct TypeSupportOf<tadds::ImuSample> {
  using type = CheckedTypeSupport<tadds::ImuSamplePubSubType>;
};
template <>
struct TypeSupportOf<tadds::ImuStreamSample> {
  using type = CheckedTypeSupport<tadds::ImuStreamSamplePubSubType>;
};
template <>
struct TypeSupportOf<tadds::NavSolution> {
  using type = CheckedTypeSupport<tadds::NavSolutionPubSubType>;
};
template <>
struct TypeSupportOf<tadds::AlignmentState> {
  using type = CheckedTypeSupport<tadds::AlignmentStatePubSubType>;
};

}  // namespace tadds::dds
