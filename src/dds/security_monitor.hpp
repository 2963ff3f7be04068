#pragma once
// The participant listener of a secure tadds::dds::Participant (internal): which remote
// participant is authenticated as which certificate subject, and the SecurityEvents of
// security.hpp. What Fast DDS 2.9 offers and what this does with it:
//   - on_participant_discovery (DISCOVERED, before authentication): the remote's identity token,
//     whose dds.cert.sn is the subject it claims; the handshake then checks that claim against the
//     certificate it presents (and its GUID prefix against the subject's hash), so the subject
//     recorded at the first discovery is trusted once the participant is AUTHORIZED; a later
//     discovery update that claims another subject is ignored;
//   - onParticipantAuthentication: AUTHORIZED / UNAUTHORIZED with the GUID (only the side whose
//     check failed is told);
//   - Fast DDS's error log (a LogConsumer): "Error validating remote permissions for <GUID>" and
//     "Security manager returns an error for reader|writer <local GUID>" (a remote endpoint refused
//     by access control; attributed to the last remote endpoint discovered on that topic that did
//     not match a local one: accepted endpoints match in the same discovery step, before the
//     asynchronous log reaches us);
//   - a participant discovered with an identity token and not authorized within the timeout.
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tadds/dds/security.hpp"

namespace tadds::dds::detail {

class SecurityMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;
  using Guid = eprosima::fastrtps::rtps::GUID_t;

  SecurityMonitor(SecurityEventCallback cb, std::chrono::milliseconds auth_timeout);
  ~SecurityMonitor() override;
  SecurityMonitor(const SecurityMonitor&) = delete;
  SecurityMonitor& operator=(const SecurityMonitor&) = delete;

  /// Our own participant (its messages in the log are about our endpoints).
  void set_local(const GuidPrefix& prefix);
  void add_local_endpoint(const Guid& guid, const std::string& topic);
  /// A local endpoint on `topic` matched (or lost) the remote endpoint `remote`.
  void on_match(const std::string& topic, const eprosima::fastrtps::rtps::InstanceHandle_t& remote, bool matched);

  /// The authenticated subject of the participant with this GUID prefix; nullopt if it is not
  /// (yet) authorized or announced no subject.
  std::optional<std::string> authenticated_subject(const GuidPrefix& prefix) const;
  SecurityCounters counters() const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  /// An error of Fast DDS's log (called by the process-wide log consumer).
  void on_log(const eprosima::fastdds::dds::Log::Entry& e);

 private:
  struct Remote {
    std::string subject;  ///< claimed at the first discovery
    std::string ca;       ///< the CA subject it claimed
    bool secure = false;  ///< announced an identity token
    bool authorized = false;
    bool failed = false;  ///< an authentication_failed event was reported
    std::chrono::steady_clock::time_point discovered;
  };
  struct Endpoint {
    std::string topic;
    bool writer = false;
  };
  void emit(SecurityEvent e);
  void watch();
  std::string who(const GuidPrefix& p) const;  ///< "participant G (subject S)"; lock held

  SecurityEventCallback cb_;
  std::chrono::milliseconds auth_timeout_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  GuidPrefix local_{};
  std::map<GuidPrefix, Remote> remotes_;
  std::map<Guid, Endpoint> remote_endpoints_;
  std::map<std::string, std::vector<Guid>> remote_on_topic_[2];  ///< [0] readers, [1] writers, in discovery order
  std::set<Guid> matched_;                                       ///< remote endpoints matched by a local one
  std::map<Guid, std::string> local_endpoints_;
  std::set<Guid> denied_;
  SecurityCounters counters_;
  std::thread watcher_;
};

}  // namespace tadds::dds::detail
