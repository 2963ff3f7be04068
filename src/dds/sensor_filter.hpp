#pragma once
// A content filter on sensor_id for the topics whose first member it is (ImuSample,
// AlignmentState), registered on every tadds participant as filter class kSensorFilterClass.
// Fast DDS 2.9's SQL filter needs type objects, which the interoperable IDL does not generate; this
// one reads the key straight from the CDR payload (4-byte encapsulation header, then sensor_id as
// an unsigned 32-bit integer in the payload's byte order). A writer whose participant knows the
// class filters for remote readers (no bytes sent for other sensors); other writers send all and
// the reader filters.
//
// Expression: ids and ranges, comma-separated: "3", "1-32", "1-3,5,9-10".
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tadds::dds::detail {

inline constexpr const char* kSensorFilterClass = "TADDS_SENSOR_ID";

/// The ranges [first, last] of an expression; nullopt when malformed.
std::optional<std::vector<std::pair<std::uint32_t, std::uint32_t>>> parse_sensor_ranges(const std::string& e);

// Fast DDS's filter interfaces have no virtual destructor; ours are never deleted through them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class SensorIdFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
  /// The one factory of the process (it holds no state).
  static SensorIdFilterFactory& instance();
};
#pragma GCC diagnostic pop

}  // namespace tadds::dds::detail
