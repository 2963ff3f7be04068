#include "tadds/dds/participant.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <thread>

#include "security_monitor.hpp"
#include "sensor_filter.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/shm.hpp"

namespace tadds::dds {

const char* to_string(EndpointEvent::Kind kind) {
  using K = EndpointEvent::Kind;
  switch (kind) {
    case K::matched:
      return "matched";
    case K::unmatched:
      return "unmatched";
    case K::deadline_missed:
      return "deadline_missed";
    case K::liveliness_lost:
      return "liveliness_lost";
    case K::liveliness_changed:
      return "liveliness_changed";
    case K::sample_lost:
      return "sample_lost";
    case K::sample_rejected:
      return "sample_rejected";
    case K::incompatible_qos:
      return "incompatible_qos";
  }
  return "?";
}

Participant::Participant(QosProfiles profiles, const std::string& profile, int domain_id,
                         SecurityEventCallback on_security, std::chrono::milliseconds auth_timeout)
    : profiles_(std::move(profiles)), owned_(true) {
  if (domain_id < 0 || domain_id > 232)
    throw Error(fmt::format("domain id {} out of range 0..232 (RTPS port mapping)", domain_id));
  const fdds::DomainParticipantQos qos = profiles_.participant_qos(profile);
  const ShmCleanup cleaned = clean_stale_shared_memory();
  if (cleaned.ports + cleaned.segments > 0)
    warn(
        fmt::format("removed {} shared-memory port(s) and {} segment(s) of Fast DDS left in /dev/shm by killed "
                    "processes (no live process held their locks)",
                    cleaned.ports, cleaned.segments));
  if (cleaned.data_sharing > 0)
    warn(
        fmt::format("removed {} data-sharing segment(s) of Fast DDS left in /dev/shm by killed processes (no live "
                    "process mapped them)",
                    cleaned.data_sharing));
  if (security_enabled(qos)) {
    security_files_ = check_security_files(qos, profile);  // throws naming the file and the reason
    monitor_ = std::make_unique<detail::SecurityMonitor>(std::move(on_security), auth_timeout);
  }
  // The discovery and authentication callbacks of the monitor come whatever the mask; no other
  // status goes to it (every endpoint has its own listener).
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain_id), qos, monitor_.get(),
      monitor_ ? fdds::StatusMask::none() : fdds::StatusMask::all());
  if (participant_ == nullptr) {
    if (monitor_)
      throw Error(fmt::format(
          "{}: cannot create a secure participant on domain {} with profile '{}' (identity {}, files checked: "
          "Fast DDS's log above says what it refused)",
          profiles_.path(), domain_id, profile, security_files_.subject));
    throw Error(fmt::format("{}: cannot create a participant on domain {} with profile '{}'", profiles_.path(),
                            domain_id, profile));
  }
  if (monitor_) monitor_->set_local(participant_->guid().guidPrefix);
  try {
    create_pub_sub();
  } catch (...) {
    teardown();
    throw;
  }
}

Participant::Participant(fdds::DomainParticipant* application_participant, QosProfiles profiles)
    : profiles_(std::move(profiles)), participant_(application_participant), owned_(false) {
  if (participant_ == nullptr) throw Error("Participant: the application's participant is null");
  try {
    create_pub_sub();
  } catch (...) {
    teardown();
    throw;
  }
}

void Participant::create_pub_sub() {
  // The sensor_id filter (sensor_filter.hpp) on every tadds participant: its writers then filter
  // for remote readers that use it.
  if (participant_->lookup_content_filter_factory(detail::kSensorFilterClass) == nullptr)
    participant_->register_content_filter_factory(detail::kSensorFilterClass,
                                                  &detail::SensorIdFilterFactory::instance());
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw Error("cannot create a publisher");
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) throw Error("cannot create a subscriber");
}

Participant::~Participant() {
  teardown();
}

void Participant::teardown() noexcept {
  if (participant_ == nullptr) return;
  if (owned_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    monitor_.reset();  // its participant (which called it) is gone
  } else {
    // Only what we created: the application's own entities on its participant stay.
    if (publisher_ != nullptr) {
      publisher_->delete_contained_entities();
      participant_->delete_publisher(publisher_);
    }
    if (subscriber_ != nullptr) {
      subscriber_->delete_contained_entities();
      participant_->delete_subscriber(subscriber_);
    }
    for (auto* t : own_filtered_) participant_->delete_contentfilteredtopic(t);
    for (auto* t : own_topics_) participant_->delete_topic(t);
  }
  own_filtered_.clear();
  own_topics_.clear();
  publisher_ = nullptr;
  subscriber_ = nullptr;
  participant_ = nullptr;
}

int Participant::domain_id() const {
  return static_cast<int>(participant_->get_domain_id());
}

std::optional<std::string> Participant::remote_subject(const fdds::InstanceHandle_t& remote_endpoint) const {
  if (!monitor_) return std::nullopt;
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, remote_endpoint);
  return monitor_->authenticated_subject(guid.guidPrefix);
}

SecurityCounters Participant::security_counters() const {
  return monitor_ ? monitor_->counters() : SecurityCounters{};
}

MatchObserver Participant::match_observer(const std::string& topic) const {
  if (!monitor_) return {};
  detail::SecurityMonitor* m = monitor_.get();  // outlives the endpoints (they go first)
  return [m, topic](const fdds::InstanceHandle_t& remote, bool matched) { m->on_match(topic, remote, matched); };
}

namespace {
std::string permission_hint(const SecurityFilesInfo& f, bool publish, const std::string& topic) {
  const auto& topics = publish ? f.publish : f.subscribe;
  return fmt::format("; or the permissions of identity {} ({}) do not allow {} '{}': they allow {}", f.subject,
                     f.permissions, publish ? "publishing" : "subscribing to", topic,
                     topics.empty() ? std::string("none") : fmt::format("{}", fmt::join(topics, ", ")));
}
}  // namespace

fdds::Topic* Participant::topic_impl(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw Error(fmt::format("topic '{}': cannot register type {}", name, type_name));
  }
  if (auto* desc = participant_->lookup_topicdescription(name)) {
    if (desc->get_type_name() != type_name)
      throw Error(
          fmt::format("topic '{}' already exists with type {}, not {}", name, desc->get_type_name(), type_name));
    return dynamic_cast<fdds::Topic*>(desc);
  }
  auto* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr)
    throw Error(fmt::format("topic '{}': cannot create (type {}){}", name, type_name,
                            monitor_ ? fmt::format("; with DDS-Security: the governance has no rule for this topic, "
                                                   "or the permissions of {} ({}) do not name it",
                                                   security_files_.subject, security_files_.permissions)
                                     : std::string()));
  own_topics_.push_back(topic);
  return topic;
}

fdds::TopicDescription* Participant::filtered_topic(fdds::Topic* topic, const std::string& expression) {
  std::lock_guard<std::mutex> lock(mutex_);
  // One name per filter and topic: readers with the same filter share it.
  const std::string name = fmt::format("{}_filtered_{:x}", topic->get_name(), std::hash<std::string>{}(expression));
  if (auto* desc = participant_->lookup_topicdescription(name)) return desc;
  auto* cft = participant_->create_contentfilteredtopic(name, topic, expression, {}, detail::kSensorFilterClass);
  if (cft == nullptr)
    throw Error(fmt::format("topic '{}': cannot create the sensor_id filter '{}' (ids and ranges, e.g. 1-3,5)",
                            topic->get_name(), expression));
  own_filtered_.push_back(cft);
  return cft;
}

void Participant::refuse_data_sharing_if_secure(int kind, const std::string& topic, const std::string& profile) const {
  // Data sharing hands the samples over in files under /dev/shm that any local process of the
  // user can map: outside the DDS-Security crypto and access control the participant was made for.
  if (kind != fdds::ON || !(monitor_ || security_enabled(participant_->get_qos()))) return;
  throw Error(fmt::format(
      "topic '{}': profile '{}' turns data sharing ON on a DDS-Security participant; data sharing hands samples "
      "over in shared memory, outside the security plugins' encryption and access control, so tadds refuses it: "
      "use a profile without data sharing (for the IMU: tadds.imu.low_latency)",
      topic, profile));
}

std::string Participant::data_sharing_hint(int kind, const std::string& type_name) const {
  if (kind != fdds::ON) return {};
  const fdds::TypeSupport t = participant_->find_type(type_name);
  if (t.empty() || !t->m_isGetKeyDefined) return {};
  return fmt::format(
      " The profile turns data sharing ON, which Fast DDS 2.9 refuses for the keyed type {}: data sharing needs an "
      "unkeyed, bounded type (the IMU's is ImuStreamSample, which SimuPublisher and AlignmentNode choose on such a "
      "profile)",
      type_name);
}

bool Participant::data_sharing_on(ProfileKind kind, const std::string& profile) const {
  profiles_.require(kind, profile);
  if (kind == ProfileKind::data_writer) {
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw Error(fmt::format("{}: Fast DDS has no data_writer profile '{}' loaded", profiles_.path(), profile));
    return qos.data_sharing().kind() == fdds::ON;
  }
  if (kind == ProfileKind::data_reader) {
    fdds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw Error(fmt::format("{}: Fast DDS has no data_reader profile '{}' loaded", profiles_.path(), profile));
    return qos.data_sharing().kind() == fdds::ON;
  }
  throw Error(fmt::format("data_sharing_on: '{}' is a {} profile, not a writer or reader's", profile, to_string(kind)));
}

fdds::DataWriter* Participant::create_writer(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataWriterListener* listener) {
  profiles_.require(ProfileKind::data_writer, profile);
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw Error(fmt::format("{}: Fast DDS has no data_writer profile '{}' loaded", profiles_.path(), profile));
  refuse_data_sharing_if_secure(qos.data_sharing().kind(), topic->get_name(), profile);
  auto* w = publisher_->create_datawriter(topic, qos, listener, fdds::StatusMask::all());
  if (w == nullptr)
    throw Error(fmt::format("topic '{}': cannot create a writer with profile '{}' of {} (inconsistent QoS?{}{})",
                            topic->get_name(), profile, profiles_.path(),
                            data_sharing_hint(qos.data_sharing().kind(), topic->get_type_name()),
                            monitor_ ? permission_hint(security_files_, true, topic->get_name()) : std::string()));
  if (monitor_) monitor_->add_local_endpoint(w->guid(), topic->get_name());
  return w;
}

fdds::DataReader* Participant::create_reader(fdds::TopicDescription* topic, const std::string& profile,
                                             fdds::DataReaderListener* listener) {
  profiles_.require(ProfileKind::data_reader, profile);
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw Error(fmt::format("{}: Fast DDS has no data_reader profile '{}' loaded", profiles_.path(), profile));
  refuse_data_sharing_if_secure(qos.data_sharing().kind(), topic->get_name(), profile);
  auto* r = subscriber_->create_datareader(topic, qos, listener, fdds::StatusMask::all());
  if (r == nullptr)
    throw Error(fmt::format("topic '{}': cannot create a reader with profile '{}' of {} (inconsistent QoS?{}{})",
                            topic->get_name(), profile, profiles_.path(),
                            data_sharing_hint(qos.data_sharing().kind(), topic->get_type_name()),
                            monitor_ ? permission_hint(security_files_, false, topic->get_name()) : std::string()));
  if (monitor_) monitor_->add_local_endpoint(r->guid(), topic->get_name());
  return r;
}

void Participant::delete_writer(fdds::DataWriter* writer) {
  if (writer == nullptr || publisher_ == nullptr) return;
  writer->set_listener(nullptr);
  publisher_->delete_datawriter(writer);
}

void Participant::delete_reader(fdds::DataReader* reader) {
  if (reader == nullptr || subscriber_ == nullptr) return;
  reader->set_listener(nullptr);
  subscriber_->delete_datareader(reader);
}

namespace detail {

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

void WriterListener::emit(EndpointEvent e) {
  if (cb_) cb_(e);
}

void WriterListener::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  matched_ = s.current_count;
  const bool up = s.current_count_change > 0;
  if (observer_) observer_(s.last_subscription_handle, up);
  emit({up ? EndpointEvent::Kind::matched : EndpointEvent::Kind::unmatched,
        topic_,
        s.current_count,
        {},
        fmt::format("topic '{}': writer {} a reader ({} matched)", topic_, up ? "matched" : "lost", s.current_count)});
}

void WriterListener::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) {
  emit({EndpointEvent::Kind::deadline_missed,
        topic_,
        static_cast<std::int32_t>(s.total_count),
        {},
        fmt::format("topic '{}': writer missed its offered deadline ({} times)", topic_, s.total_count)});
}

void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) {
  const char* policy = policy_name(s.last_policy_id);
  emit({EndpointEvent::Kind::incompatible_qos, topic_, static_cast<std::int32_t>(s.total_count), policy,
        fmt::format("topic '{}': a reader requested QoS this writer does not offer: policy {}", topic_, policy)});
}

void WriterListener::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) {
  emit({EndpointEvent::Kind::liveliness_lost,
        topic_,
        static_cast<std::int32_t>(s.total_count),
        {},
        fmt::format("topic '{}': writer lost liveliness ({} times)", topic_, s.total_count)});
}

void ReaderListenerBase::emit(EndpointEvent e) {
  if (cb_) cb_(e);
}

void ReaderListenerBase::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) {
  matched_ = s.current_count;
  const bool up = s.current_count_change > 0;
  {
    std::lock_guard<std::mutex> lk(writers_mutex_);
    const auto it = std::find_if(writers_.begin(), writers_.end(),
                                 [&](const WriterSeen& w) { return w.handle == s.last_publication_handle; });
    if (up && it == writers_.end()) {
      writers_.push_back({s.last_publication_handle, std::chrono::steady_clock::now()});
      ++undelivered_;
    } else if (!up && it != writers_.end()) {
      if (!it->delivered) --undelivered_;
      writers_.erase(it);
    }
  }
  if (observer_) observer_(s.last_publication_handle, up);
  emit({up ? EndpointEvent::Kind::matched : EndpointEvent::Kind::unmatched,
        topic_,
        s.current_count,
        {},
        fmt::format("topic '{}': reader {} a writer ({} matched)", topic_, up ? "matched" : "lost", s.current_count)});
}

bool ReaderListenerBase::is_matched(const fdds::InstanceHandle_t& writer) {
  std::lock_guard<std::mutex> lk(writers_mutex_);
  return std::any_of(writers_.begin(), writers_.end(), [&](const WriterSeen& w) { return w.handle == writer; });
}

void ReaderListenerBase::mark_delivered(const fdds::InstanceHandle_t& writer) {
  std::lock_guard<std::mutex> lk(writers_mutex_);
  for (auto& w : writers_)
    if (w.handle == writer && !w.delivered) {
      w.delivered = true;
      --undelivered_;
    }
}

std::vector<fdds::InstanceHandle_t> ReaderListenerBase::silent_writers(std::chrono::steady_clock::duration min_age) {
  std::vector<fdds::InstanceHandle_t> out;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lk(writers_mutex_);
  for (auto& w : writers_)
    if (!w.delivered && !w.reported && now - w.matched_at >= min_age) {
      w.reported = true;
      out.push_back(w.handle);
    }
  return out;
}

void ReaderListenerBase::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) {
  emit({EndpointEvent::Kind::deadline_missed,
        topic_,
        static_cast<std::int32_t>(s.total_count),
        {},
        fmt::format("topic '{}': no sample within the requested deadline ({} times)", topic_, s.total_count),
        s.last_instance_handle});
}

void ReaderListenerBase::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) {
  const bool lost = s.not_alive_count_change > 0;
  emit({lost ? EndpointEvent::Kind::liveliness_lost : EndpointEvent::Kind::liveliness_changed,
        topic_,
        lost ? s.not_alive_count : s.alive_count,
        {},
        fmt::format("topic '{}': writer liveliness {} ({} alive, {} not alive)", topic_, lost ? "lost" : "changed",
                    s.alive_count, s.not_alive_count)});
}

void ReaderListenerBase::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) {
  emit({EndpointEvent::Kind::sample_rejected,
        topic_,
        static_cast<std::int32_t>(s.total_count),
        {},
        fmt::format("topic '{}': {} samples rejected (resource limits)", topic_, s.total_count)});
}

void ReaderListenerBase::on_requested_incompatible_qos(fdds::DataReader*,
                                                       const fdds::RequestedIncompatibleQosStatus& s) {
  const char* policy = policy_name(s.last_policy_id);
  emit({EndpointEvent::Kind::incompatible_qos, topic_, static_cast<std::int32_t>(s.total_count), policy,
        fmt::format("topic '{}': a writer offers QoS incompatible with this reader's request: policy {}", topic_,
                    policy)});
}

void ReaderListenerBase::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  emit({EndpointEvent::Kind::sample_lost,
        topic_,
        static_cast<std::int32_t>(s.total_count),
        {},
        fmt::format("topic '{}': {} samples lost", topic_, s.total_count)});
}

}  // namespace detail
}  // namespace tadds::dds
