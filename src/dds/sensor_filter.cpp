#include "sensor_filter.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <cstring>

namespace tadds::dds::detail {
namespace fdds = eprosima::fastdds::dds;

namespace {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"  // deleted as SensorIdFilter only
class SensorIdFilter final : public fdds::IContentFilter {
 public:
  explicit SensorIdFilter(std::vector<std::pair<std::uint32_t, std::uint32_t>> r) : ranges_(std::move(r)) {}
  void set(std::vector<std::pair<std::uint32_t, std::uint32_t>> r) { ranges_ = std::move(r); }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    if (payload.data == nullptr || payload.length < 8) return true;  // not ours to judge: the reader rejects it
    const bool little = (payload.data[1] & 0x01) != 0;               // CDR_LE / PL_CDR_LE
    const unsigned char* b = payload.data + 4;
    const std::uint32_t id =
        little
            ? (std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24)
            : (std::uint32_t(b[3]) | std::uint32_t(b[2]) << 8 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[0]) << 24);
    for (const auto& [lo, hi] : ranges_)
      if (id >= lo && id <= hi) return true;
    return false;
  }

 private:
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges_;
};
#pragma GCC diagnostic pop

std::optional<std::uint32_t> parse_id(const std::string& t) {
  if (t.empty() || t.size() > 10 || t.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const unsigned long long v = std::stoull(t);
  if (v > 0xFFFFFFFFull) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(' ') - a + 1);
}

}  // namespace

std::optional<std::vector<std::pair<std::uint32_t, std::uint32_t>>> parse_sensor_ranges(const std::string& e) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> r;
  std::size_t start = 0;
  while (start <= e.size()) {
    const auto comma = e.find(',', start);
    const std::string item = trim(e.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const auto dash = item.find('-');
    const auto a = parse_id(trim(item.substr(0, dash)));
    const auto b = dash == std::string::npos ? a : parse_id(trim(item.substr(dash + 1)));
    if (!a || !b || *b < *a) return std::nullopt;
    r.emplace_back(*a, *b);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return r;
}

SensorIdFilterFactory::ReturnCode_t SensorIdFilterFactory::create_content_filter(
    const char* filter_class_name, const char* type_name, const fdds::TopicDataType*, const char* filter_expression,
    const ParameterSeq&, fdds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kSensorFilterClass) != 0)
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  const std::string type = type_name != nullptr ? type_name : "";
  if (type != "tadds::ImuSample" && type != "tadds::AlignmentState") return ReturnCode_t::RETCODE_BAD_PARAMETER;
  // A null expression keeps the current one (Fast DDS updating parameters only).
  if (filter_expression == nullptr)
    return filter_instance ? ReturnCode_t::RETCODE_OK : ReturnCode_t::RETCODE_BAD_PARAMETER;
  auto ranges = parse_sensor_ranges(filter_expression);
  if (!ranges) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter_instance != nullptr) {
    static_cast<SensorIdFilter*>(filter_instance)->set(std::move(*ranges));
  } else {
    filter_instance = new SensorIdFilter(std::move(*ranges));
  }
  return ReturnCode_t::RETCODE_OK;
}

SensorIdFilterFactory::ReturnCode_t SensorIdFilterFactory::delete_content_filter(
    const char* filter_class_name, fdds::IContentFilter* filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kSensorFilterClass) != 0)
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  delete static_cast<SensorIdFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

SensorIdFilterFactory& SensorIdFilterFactory::instance() {
  static SensorIdFilterFactory f;
  return f;
}

}  // namespace tadds::dds::detail
