#pragma once
// The DDS endpoints of `tadds latency`: the ping side (a latency::PingChannel over a writer on
// the ping topic and a reader on the pong topic) and the echo (reader on ping, writer on pong)
// for each type under test, plus what the report needs to know about QoS and transports.
//
// Types: the project's ImuSample, ImuStreamSample, NavSolution and AlignmentState, and LatencyPing (the minimal
// unkeyed type of the plain Fast DDS baseline, padded to any serialized size). Every endpoint
// is created from named profiles through tadds::dds::Participant; nothing here changes a QoS
// value. A profile that cannot work with a type (data-sharing ON with a keyed or unbounded type)
// is refused up front with a tadds::Error that says why.
//
// Echo hand-off: `listener` writes the reply from the Fast DDS listener callback (fine between
// processes); `thread` hands the sample to the echo's own thread, which writes it. In one process
// the ping side and the echo must not both write from listener callbacks (Fast DDS 2.9 can
// deadlock), so in-process echoes always use `thread`.

#include <tadds/latency_msg/LatencyPingPubSubTypes.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tadds/dds/participant.hpp"
#include "tadds/latency/driver.hpp"
#include "tadds/latency/store.hpp"

namespace tadds::dds {

template <>
struct TypeSupportOf<tadds::LatencyPing> {
  using type = CheckedTypeSupport<tadds::LatencyPingPubSubType>;
};

namespace latency {

enum class TypeKind { imu, imu_stream, nav, alignment, ping };

/// A type under test: "imu", "imu_stream" (ImuStreamSample, the unkeyed per-sensor IMU type of the
/// zero-copy profiles), "nav", "alignment" or "ping:N" (LatencyPing of N serialized bytes).
struct TypeSpec {
  TypeKind kind = TypeKind::imu;
  std::size_t ping_bytes = 0;  ///< ping only: serialized size, 16 .. 16 + LATENCY_PING_MAX_PADDING

  std::string spec() const;        ///< "imu", "ping:88"
  std::string short_name() const;  ///< "ImuSample", "LatencyPing88"
  std::string idl_name() const;    ///< "tadds::ImuSample"
  bool keyed() const { return kind != TypeKind::ping && kind != TypeKind::imu_stream; }
  bool is_tadds_type() const { return kind != TypeKind::ping; }
  /// The project's default profile set for this type ("tadds.imu.low_latency", "tadds.nav", ...,
  /// as dds::ProfileNames); "" for ping.
  std::string project_qos_set() const;
  /// True if `set` is one of the project's profile sets for this type: project_qos_set() or one of
  /// the family's other sets (`tadds.imu`, `tadds.imu.reliable`, ...). Such a case counts as a
  /// tadds topic (role tadds) against the latency target.
  bool is_project_qos_set(const std::string& set) const;
  bool operator==(const TypeSpec& o) const { return kind == o.kind && ping_bytes == o.ping_bytes; }
};

/// Parses a type spec; throws tadds::Error naming `text` and the accepted forms.
TypeSpec parse_type_spec(const std::string& text);
/// Serialized size (CDR with encapsulation) of this type's sample as the tool sends it.
std::size_t serialized_size(const TypeSpec& t);
/// Serialized size of a LatencyPing without padding (its overhead).
std::size_t latency_ping_overhead();
/// LatencyPing spec of the same serialized size as `t`.
TypeSpec same_size_ping(const TypeSpec& t);

enum class Handoff { listener, thread };
const char* to_string(Handoff h);

/// Topic and profile names of one ping-pong: pings go out on ping_topic with writer profile
/// `qos_set + ".writer"`, replies come back on pong_topic with the same set (".reader" to read).
struct Endpoints {
  std::string ping_topic;
  std::string pong_topic;
  std::string writer_profile;
  std::string reader_profile;
};

/// "" if `t` can be used with these profiles; else why not (data-sharing ON with a keyed or
/// unbounded type).
std::string incompatibility(const TypeSpec& t, const fdds::DataWriterQos& w, const fdds::DataReaderQos& r);

/// The ping side over DDS; replies are reported to `store`. Throws tadds::Error on a bad
/// profile or an incompatible type.
std::unique_ptr<tadds::latency::PingChannel> make_ping_channel(const TypeSpec& t, Participant& p, const Endpoints& e,
                                                               tadds::latency::SampleStore& store);

/// An echo: reads pings on e.ping_topic (reader profile), writes them back on e.pong_topic.
class Echo {
 public:
  virtual ~Echo() = default;
  virtual std::uint64_t echoed() const = 0;
  virtual std::uint64_t dropped() const = 0;  ///< thread hand-off queue full (should stay 0)
};
std::unique_ptr<Echo> make_echo(const TypeSpec& t, Participant& p, const Endpoints& e, Handoff h);

// ---- introspection for the report ----
nlohmann::json describe(const fdds::DataWriterQos& q);
nlohmann::json describe(const fdds::DataReaderQos& q);
nlohmann::json describe(const fdds::DomainParticipantQos& q);
/// "SHM", "UDPv4", "SHM+UDPv4", "builtin(SHM+UDPv4)", ... from the participant's transports.
std::string transports_of(const fdds::DomainParticipantQos& q);
bool has_shm(const fdds::DomainParticipantQos& q);
/// Fast DDS library setting intraprocess_delivery: "FULL", "USER_DATA_ONLY" or "OFF".
std::string intraprocess_delivery();
/// Versions and library settings of the middleware.
nlohmann::json middleware_environment();

}  // namespace latency
}  // namespace tadds::dds
