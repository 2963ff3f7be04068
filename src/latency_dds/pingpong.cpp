#include "tadds/latency_dds/pingpong.hpp"

#include <fmt/format.h>

#include <fastcdr/config.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/config.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <sstream>
#include <thread>

#include "tadds/core/error.hpp"

namespace tadds::dds::latency {

using tadds::latency::now_ns;
using tadds::latency::SampleStore;

// ---------------------------------------------------------------------------------------------
// types

std::string TypeSpec::spec() const {
  switch (kind) {
    case TypeKind::imu:
      return "imu";
    case TypeKind::imu_stream:
      return "imu_stream";
    case TypeKind::nav:
      return "nav";
    case TypeKind::alignment:
      return "alignment";
    case TypeKind::ping:
      return fmt::format("ping:{}", ping_bytes);
  }
  return "?";
}

std::string TypeSpec::short_name() const {
  switch (kind) {
    case TypeKind::imu:
      return "ImuSample";
    case TypeKind::imu_stream:
      return "ImuStreamSample";
    case TypeKind::nav:
      return "NavSolution";
    case TypeKind::alignment:
      return "AlignmentState";
    case TypeKind::ping:
      return fmt::format("LatencyPing{}", ping_bytes);
  }
  return "?";
}

std::string TypeSpec::idl_name() const {
  return kind == TypeKind::ping ? "tadds::LatencyPing" : "tadds::" + short_name();
}

std::string TypeSpec::project_qos_set() const {
  switch (kind) {
    case TypeKind::imu:
      return "tadds.imu.low_latency";  // the default IMU profile (dds::ProfileNames)
    case TypeKind::imu_stream:
      return "tadds.imu.zero_copy";
    case TypeKind::nav:
      return "tadds.nav";
    case TypeKind::alignment:
      return "tadds.alignment";
    case TypeKind::ping:
      return "";
  }
  return "";
}

bool TypeSpec::is_project_qos_set(const std::string& set) const {
  if (!is_tadds_type()) return false;
  // The family: tadds.imu.low_latency is the IMU default, tadds.imu (deadline) one of its variants.
  std::string p = project_qos_set();
  if (kind == TypeKind::imu || kind == TypeKind::imu_stream) p = "tadds.imu";
  return set == p || set.rfind(p + ".", 0) == 0;
}

std::size_t latency_ping_overhead() {
  tadds::LatencyPing p;
  tadds::LatencyPingPubSubType t;
  return t.getSerializedSizeProvider(&p)();
}

TypeSpec parse_type_spec(const std::string& text) {
  if (text == "imu") return {TypeKind::imu, 0};
  if (text == "imu_stream") return {TypeKind::imu_stream, 0};
  if (text == "nav") return {TypeKind::nav, 0};
  if (text == "alignment") return {TypeKind::alignment, 0};
  if (text.rfind("ping:", 0) == 0) {
    const std::string n = text.substr(5);
    char* end = nullptr;
    const unsigned long long v = std::strtoull(n.c_str(), &end, 10);
    const std::size_t lo = latency_ping_overhead(), hi = lo + tadds::LATENCY_PING_MAX_PADDING;
    if (n.empty() || end == nullptr || *end != '\0' || v < lo || v > hi)
      throw Error(fmt::format("type '{}': ping:N needs a serialized size N in {}..{} bytes", text, lo, hi));
    return {TypeKind::ping, static_cast<std::size_t>(v)};
  }
  throw Error(
      fmt::format("unknown type '{}': use imu, imu_stream, nav, alignment or ping:N (N = serialized bytes)", text));
}

TypeSpec same_size_ping(const TypeSpec& t) {
  return {TypeKind::ping, serialized_size(t)};
}

namespace {

template <class T>
T prototype(const TypeSpec& t);

// ImuSample and ImuStreamSample have the same members.
template <class Imu>
Imu imu_prototype() {
  Imu m;
  m.sensor_id(7);
  m.stamp_ns(1'000'000'000LL);
  m.interval_ns(5'000'000);
  m.dtheta_b({1.2e-5, -3.4e-6, 5.6e-7});
  m.dv_b({4.9e-2, 1.0e-3, -4.9e-2});
  return m;
}

template <>
tadds::ImuSample prototype(const TypeSpec&) {
  return imu_prototype<tadds::ImuSample>();
}

template <>
tadds::ImuStreamSample prototype(const TypeSpec&) {
  return imu_prototype<tadds::ImuStreamSample>();
}

template <>
tadds::NavSolution prototype(const TypeSpec&) {
  tadds::NavSolution m;
  m.source_id(1);
  m.stamp_ns(1'000'000'000LL);
  m.lat_rad(0.7853981633974483);
  m.lon_rad(2.0943951023931953);
  m.height_m(5000.0);
  m.vel_n_mps({200.0, 1.0, -0.5});
  m.q_an({1.0, 0.0, 0.0, 0.0});
  m.omega_ia_a_radps({1e-3, 2e-3, 3e-3});
  m.f_a_mps2({0.1, 0.2, -9.8});
  m.validity(31);
  return m;
}

template <>
tadds::AlignmentState prototype(const TypeSpec&) {
  tadds::AlignmentState m;
  m.sensor_id(7);
  m.stamp_ns(1'000'000'000LL);
  m.variant(tadds::FILTER_VATT);
  m.q_bn({1.0, 0.0, 0.0, 0.0});
  m.q_ab({1.0, 0.0, 0.0, 0.0});
  m.zeta_rad({1e-3, 2e-3, -1e-3});
  m.imu_samples(1000);
  return m;
}

template <>
tadds::LatencyPing prototype(const TypeSpec& t) {
  tadds::LatencyPing m;
  m.padding(std::vector<uint8_t>(t.ping_bytes - latency_ping_overhead(), 0xA5));
  return m;
}

template <class T>
std::size_t size_of(const TypeSpec& t) {
  T p = prototype<T>(t);
  typename TypeSupportOf<T>::type ts;
  return ts.getSerializedSizeProvider(&p)();
}

// Calls f.template operator()<T>() with the C++ type of `t`.
template <class F>
decltype(auto) with_type(const TypeSpec& t, F&& f) {
  switch (t.kind) {
    case TypeKind::imu:
      return f(tadds::ImuSample{});
    case TypeKind::imu_stream:
      return f(tadds::ImuStreamSample{});
    case TypeKind::nav:
      return f(tadds::NavSolution{});
    case TypeKind::alignment:
      return f(tadds::AlignmentState{});
    case TypeKind::ping:
      break;
  }
  return f(tadds::LatencyPing{});
}

}  // namespace

std::size_t serialized_size(const TypeSpec& t) {
  return with_type(t, [&](auto tag) { return size_of<decltype(tag)>(t); });
}

const char* to_string(Handoff h) {
  return h == Handoff::listener ? "listener" : "thread";
}

std::string incompatibility(const TypeSpec& t, const fdds::DataWriterQos& w, const fdds::DataReaderQos& r) {
  const bool ds_on = w.data_sharing().kind() == fdds::ON || r.data_sharing().kind() == fdds::ON;
  if (!ds_on) return {};
  // Fast DDS 2.9 refuses data-sharing ON for keyed types and for types without a bound.
  if (t.keyed())
    return fmt::format(
        "data-sharing is ON in the profile, but {} is keyed: Fast DDS 2.9 data-sharing needs an "
        "unkeyed, bounded type (use type ping:{})",
        t.idl_name(), serialized_size(t));
  return {};  // LatencyPing and ImuStreamSample are unkeyed and bounded
}

// ---------------------------------------------------------------------------------------------
// ping side

namespace {

class EventLog {
 public:
  void on_event(const EndpointEvent& e) {
    std::lock_guard<std::mutex> l(m_);
    if (e.kind == EndpointEvent::Kind::incompatible_qos) incompatible_ = e.message;
    if (e.kind == EndpointEvent::Kind::sample_lost) lost_ = e.count;
  }
  std::string incompatible() const {
    std::lock_guard<std::mutex> l(m_);
    return incompatible_;
  }

 private:
  mutable std::mutex m_;
  std::string incompatible_;
  std::int32_t lost_ = 0;
};

template <class T>
class DdsPing final : public tadds::latency::PingChannel {
 public:
  DdsPing(Participant& p, const Endpoints& e, T proto, SampleStore& store)
      : store_(store),
        endpoints_(e),
        sample_(std::move(proto)),
        reader_(
            p, e.pong_topic, e.reader_profile,
            [this](const T& s, const fdds::SampleInfo&) { store_.mark_received(s.seq(), now_ns()); },
            [this](const EndpointEvent& ev) { events_.on_event(ev); }),
        writer_(p, e.ping_topic, e.writer_profile, [this](const EndpointEvent& ev) { events_.on_event(ev); }) {}

  bool send(std::uint64_t seq) override {
    sample_.seq(seq);
    return writer_.write(sample_);
  }

  std::string not_ready() const override {
    std::string s = fmt::format(
        "ping writer on '{}' matched {} echo reader(s), reply reader on '{}' matched {} echo "
        "writer(s)",
        endpoints_.ping_topic, writer_.matched(), endpoints_.pong_topic, reader_.matched());
    const std::string inc = events_.incompatible();
    return inc.empty() ? s : s + "; " + inc;
  }

  std::string check() const override {
    const std::string inc = events_.incompatible();
    if (!inc.empty()) return inc;
    if (writer_.matched() > 1 || reader_.matched() > 1)
      return fmt::format("{} echoes answer on '{}': their replies mix; give each run its own --topic-prefix",
                         std::max(writer_.matched(), reader_.matched()), endpoints_.ping_topic);
    return {};
  }

 private:
  SampleStore& store_;
  Endpoints endpoints_;
  EventLog events_;
  T sample_;
  Reader<T> reader_;
  Writer<T> writer_;
};

template <class T>
class DdsEcho final : public Echo {
 public:
  DdsEcho(Participant& p, const Endpoints& e, Handoff h)
      : handoff_(h),
        writer_(p, e.pong_topic, e.writer_profile),
        reader_(p, e.ping_topic, e.reader_profile, [this](const T& s, const fdds::SampleInfo&) { on_ping(s); }) {
    if (handoff_ == Handoff::thread) thread_ = std::thread([this] { loop(); });
  }
  ~DdsEcho() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  std::uint64_t echoed() const override { return echoed_.load(); }
  std::uint64_t dropped() const override { return dropped_.load(); }

 private:
  void on_ping(const T& s) {
    if (handoff_ == Handoff::listener) {
      if (writer_.write(s)) ++echoed_;
      return;
    }
    {
      std::lock_guard<std::mutex> l(m_);
      if (queue_.size() >= kQueue) {
        ++dropped_;
        return;
      }
      queue_.push_back(s);
    }
    cv_.notify_one();
  }

  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (true) {
      cv_.wait(l, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      T s = std::move(queue_.front());
      queue_.pop_front();
      l.unlock();
      if (writer_.write(s)) ++echoed_;
      l.lock();
    }
  }

  static constexpr std::size_t kQueue = 4096;
  Handoff handoff_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  bool stop_ = false;
  std::atomic<std::uint64_t> echoed_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
  Writer<T> writer_;
  Reader<T> reader_;  // last: destroyed first, so no callback reaches a destroyed member
};

void require_compatible(const TypeSpec& t, Participant& p, const Endpoints& e) {
  fdds::DataWriterQos w;
  fdds::DataReaderQos r;
  p.profiles().require(ProfileKind::data_writer, e.writer_profile);
  p.profiles().require(ProfileKind::data_reader, e.reader_profile);
  p.publisher()->get_datawriter_qos_from_profile(e.writer_profile, w);
  p.subscriber()->get_datareader_qos_from_profile(e.reader_profile, r);
  const std::string why = incompatibility(t, w, r);
  if (!why.empty()) throw Error(fmt::format("profiles '{}'/'{}': {}", e.writer_profile, e.reader_profile, why));
}

}  // namespace

std::unique_ptr<tadds::latency::PingChannel> make_ping_channel(const TypeSpec& t, Participant& p, const Endpoints& e,
                                                               SampleStore& store) {
  require_compatible(t, p, e);
  return with_type(t, [&](auto tag) -> std::unique_ptr<tadds::latency::PingChannel> {
    using T = decltype(tag);
    return std::make_unique<DdsPing<T>>(p, e, prototype<T>(t), store);
  });
}

std::unique_ptr<Echo> make_echo(const TypeSpec& t, Participant& p, const Endpoints& e, Handoff h) {
  require_compatible(t, p, e);
  return with_type(t, [&](auto tag) -> std::unique_ptr<Echo> {
    using T = decltype(tag);
    return std::make_unique<DdsEcho<T>>(p, e, h);
  });
}

// ---------------------------------------------------------------------------------------------
// introspection

namespace {

using eprosima::fastrtps::Duration_t;

nlohmann::json dur(const Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return "infinite";
  // Division by 1e9 (not multiplication by 1e-9): 15 ms prints as 0.015.
  return (static_cast<double>(d.seconds) * 1e9 + static_cast<double>(d.nanosec)) / 1e9;
}

const char* reliability(fdds::ReliabilityQosPolicyKind k) {
  return k == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
}
const char* durability(fdds::DurabilityQosPolicyKind k) {
  switch (k) {
    case fdds::VOLATILE_DURABILITY_QOS:
      return "VOLATILE";
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "TRANSIENT_LOCAL";
    case fdds::TRANSIENT_DURABILITY_QOS:
      return "TRANSIENT";
    case fdds::PERSISTENT_DURABILITY_QOS:
      return "PERSISTENT";
  }
  return "?";
}
const char* history(fdds::HistoryQosPolicyKind k) {
  return k == fdds::KEEP_LAST_HISTORY_QOS ? "KEEP_LAST" : "KEEP_ALL";
}
const char* liveliness(fdds::LivelinessQosPolicyKind k) {
  switch (k) {
    case fdds::AUTOMATIC_LIVELINESS_QOS:
      return "AUTOMATIC";
    case fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      return "MANUAL_BY_PARTICIPANT";
    case fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      return "MANUAL_BY_TOPIC";
  }
  return "?";
}
const char* data_sharing(fdds::DataSharingKind k) {
  switch (k) {
    case fdds::AUTO:
      return "AUTO";
    case fdds::ON:
      return "ON";
    case fdds::OFF:
      return "OFF";
  }
  return "?";
}
const char* memory_policy(eprosima::fastrtps::rtps::MemoryManagementPolicy_t m) {
  using namespace eprosima::fastrtps::rtps;
  switch (m) {
    case PREALLOCATED_MEMORY_MODE:
      return "PREALLOCATED";
    case PREALLOCATED_WITH_REALLOC_MEMORY_MODE:
      return "PREALLOCATED_WITH_REALLOC";
    case DYNAMIC_RESERVE_MEMORY_MODE:
      return "DYNAMIC_RESERVE";
    case DYNAMIC_REUSABLE_MEMORY_MODE:
      return "DYNAMIC_REUSABLE";
  }
  return "?";
}

nlohmann::json resource_limits(const fdds::ResourceLimitsQosPolicy& r) {
  return {{"max_samples", r.max_samples},
          {"max_instances", r.max_instances},
          {"max_samples_per_instance", r.max_samples_per_instance},
          {"allocated_samples", r.allocated_samples},
          {"extra_samples", r.extra_samples}};
}

nlohmann::json data_sharing(const fdds::DataSharingQosPolicy& d) {
  return {{"kind", data_sharing(d.kind())},
          {"shm_directory", d.shm_directory()},
          {"domain_ids", d.domain_ids()},
          {"max_domains", d.max_domains()}};
}

std::string locators(const eprosima::fastdds::rtps::LocatorList& l) {
  std::ostringstream s;
  bool first = true;
  for (const auto& loc : l) {
    s << (first ? "" : ", ") << loc;
    first = false;
  }
  return s.str();
}

}  // namespace

nlohmann::json describe(const fdds::DataWriterQos& q) {
  const auto& t = q.reliable_writer_qos().times;
  return {
      {"reliability",
       {{"kind", reliability(q.reliability().kind)}, {"max_blocking_time_s", dur(q.reliability().max_blocking_time)}}},
      {"durability", durability(q.durability().kind)},
      {"history", {{"kind", history(q.history().kind)}, {"depth", q.history().depth}}},
      {"resource_limits", resource_limits(q.resource_limits())},
      {"deadline_s", dur(q.deadline().period)},
      {"latency_budget_s", dur(q.latency_budget().duration)},
      {"liveliness",
       {{"kind", liveliness(q.liveliness().kind)},
        {"lease_duration_s", dur(q.liveliness().lease_duration)},
        {"announcement_period_s", dur(q.liveliness().announcement_period)}}},
      {"ownership", q.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS ? "EXCLUSIVE" : "SHARED"},
      {"ownership_strength", q.ownership_strength().value},
      {"lifespan_s", dur(q.lifespan().duration)},
      {"destination_order", q.destination_order().kind == fdds::BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS
                                ? "BY_SOURCE_TIMESTAMP"
                                : "BY_RECEPTION_TIMESTAMP"},
      {"transport_priority", q.transport_priority().value},
      {"publish_mode",
       {{"kind", q.publish_mode().kind == fdds::ASYNCHRONOUS_PUBLISH_MODE ? "ASYNCHRONOUS" : "SYNCHRONOUS"},
        {"flow_controller",
         q.publish_mode().flow_controller_name == nullptr ? "" : q.publish_mode().flow_controller_name}}},
      {"data_sharing", data_sharing(q.data_sharing())},
      {"history_memory_policy", memory_policy(q.endpoint().history_memory_policy)},
      {"heartbeat_period_s", dur(t.heartbeatPeriod)},
      {"initial_heartbeat_delay_s", dur(t.initialHeartbeatDelay)},
      {"nack_response_delay_s", dur(t.nackResponseDelay)},
      {"nack_suppression_duration_s", dur(t.nackSupressionDuration)},
      {"disable_positive_acks",
       {{"enabled", q.reliable_writer_qos().disable_positive_acks.enabled},
        {"duration_s", dur(q.reliable_writer_qos().disable_positive_acks.duration)}}},
      {"autodispose_unregistered_instances", q.writer_data_lifecycle().autodispose_unregistered_instances},
  };
}

nlohmann::json describe(const fdds::DataReaderQos& q) {
  const auto& t = q.reliable_reader_qos().times;
  return {
      {"reliability", reliability(q.reliability().kind)},
      {"durability", durability(q.durability().kind)},
      {"history", {{"kind", history(q.history().kind)}, {"depth", q.history().depth}}},
      {"resource_limits", resource_limits(q.resource_limits())},
      {"deadline_s", dur(q.deadline().period)},
      {"latency_budget_s", dur(q.latency_budget().duration)},
      {"liveliness",
       {{"kind", liveliness(q.liveliness().kind)}, {"lease_duration_s", dur(q.liveliness().lease_duration)}}},
      {"ownership", q.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS ? "EXCLUSIVE" : "SHARED"},
      {"time_based_filter_s", dur(q.time_based_filter().minimum_separation)},
      {"lifespan_s", dur(q.lifespan().duration)},
      {"data_sharing", data_sharing(q.data_sharing())},
      {"history_memory_policy", memory_policy(q.endpoint().history_memory_policy)},
      {"initial_acknack_delay_s", dur(t.initialAcknackDelay)},
      {"heartbeat_response_delay_s", dur(t.heartbeatResponseDelay)},
      {"disable_positive_acks", q.reliable_reader_qos().disable_positive_ACKs.enabled},
  };
}

bool has_shm(const fdds::DomainParticipantQos& q) {
  if (q.transport().use_builtin_transports) return true;
  for (const auto& d : q.transport().user_transports)
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(d.get()) != nullptr) return true;
  return false;
}

std::string transports_of(const fdds::DomainParticipantQos& q) {
  std::vector<std::string> names;
  for (const auto& d : q.transport().user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(d.get()) != nullptr)
      names.emplace_back("SHM");
    else if (dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(d.get()) != nullptr)
      names.emplace_back("UDPv4");
    else if (dynamic_cast<const eprosima::fastdds::rtps::UDPv6TransportDescriptor*>(d.get()) != nullptr)
      names.emplace_back("UDPv6");
    else
      names.emplace_back("other");
  }
  std::string s = fmt::format("{}", fmt::join(names, "+"));
  if (q.transport().use_builtin_transports) s = s.empty() ? "builtin(SHM+UDPv4)" : s + "+builtin(SHM+UDPv4)";
  return s;
}

nlohmann::json describe(const fdds::DomainParticipantQos& q) {
  nlohmann::json transports = nlohmann::json::array();
  for (const auto& d : q.transport().user_transports) {
    if (auto* shm = dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(d.get())) {
      transports.push_back({{"type", "SHM"},
                            {"segment_size", shm->segment_size()},
                            {"port_queue_capacity", shm->port_queue_capacity()},
                            {"healthy_check_timeout_ms", shm->healthy_check_timeout_ms()},
                            {"max_message_size", shm->max_message_size()}});
    } else if (auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPTransportDescriptor*>(d.get())) {
      transports.push_back(
          {{"type", dynamic_cast<const eprosima::fastdds::rtps::UDPv6TransportDescriptor*>(udp) ? "UDPv6" : "UDPv4"},
           {"interface_whitelist", udp->interfaceWhiteList},
           {"send_buffer_size", udp->sendBufferSize},
           {"receive_buffer_size", udp->receiveBufferSize},
           {"max_message_size", udp->maxMessageSize},
           {"non_blocking_send", udp->non_blocking_send},
           {"ttl", udp->TTL}});
    } else {
      transports.push_back({{"type", "other"}});
    }
  }
  const auto& b = q.wire_protocol().builtin;
  const char* protocol = "?";
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  switch (b.discovery_config.discoveryProtocol) {
    case DiscoveryProtocol_t::NONE:
      protocol = "NONE";
      break;
    case DiscoveryProtocol_t::SIMPLE:
      protocol = "SIMPLE";
      break;
    case DiscoveryProtocol_t::EXTERNAL:
      protocol = "EXTERNAL";
      break;
    case DiscoveryProtocol_t::CLIENT:
      protocol = "CLIENT";
      break;
    case DiscoveryProtocol_t::SERVER:
      protocol = "SERVER";
      break;
    case DiscoveryProtocol_t::BACKUP:
      protocol = "BACKUP";
      break;
    case DiscoveryProtocol_t::SUPER_CLIENT:
      protocol = "SUPER_CLIENT";
      break;
  }
  return {{"name", q.name().to_string()},
          {"transports", transports_of(q)},
          {"use_builtin_transports", q.transport().use_builtin_transports},
          {"user_transports", transports},
          {"send_socket_buffer_size", q.transport().send_socket_buffer_size},
          {"listen_socket_buffer_size", q.transport().listen_socket_buffer_size},
          {"discovery_protocol", protocol},
          {"lease_duration_s", dur(b.discovery_config.leaseDuration)},
          {"lease_announcement_period_s", dur(b.discovery_config.leaseDuration_announcementperiod)},
          {"initial_peers", locators(b.initialPeersList)},
          {"metatraffic_unicast_locators", locators(b.metatrafficUnicastLocatorList)},
          {"metatraffic_multicast_locators", locators(b.metatrafficMulticastLocatorList)},
          {"default_unicast_locators", locators(q.wire_protocol().default_unicast_locator_list)},
          {"participant_id", q.wire_protocol().participant_id}};
}

std::string intraprocess_delivery() {
  using namespace eprosima::fastrtps;
  switch (xmlparser::XMLProfileManager::library_settings().intraprocess_delivery) {
    case INTRAPROCESS_OFF:
      return "OFF";
    case INTRAPROCESS_USER_DATA_ONLY:
      return "USER_DATA_ONLY";
    case INTRAPROCESS_FULL:
      return "FULL";
  }
  return "?";
}

nlohmann::json middleware_environment() {
  return {{"fastdds_version", FASTRTPS_VERSION_STR},
          {"fastcdr_version", FASTCDR_VERSION_STR},
          {"intraprocess_delivery", intraprocess_delivery()}};
}

}  // namespace tadds::dds::latency
