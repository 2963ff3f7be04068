#pragma once
// The thin DDS layer: a participant with one publisher and one subscriber, and typed writers and
// readers created from named QoS profiles. Entities are created in a fixed order (participant,
// publisher, subscriber, topics, endpoints), every creation is checked (a failure throws
// tadds::Error naming the topic and the profile), and teardown uses delete_contained_entities().
//
// Readers only take valid samples and hand them to a callback; status changes (matching,
// deadline missed, liveliness, lost samples, incompatible QoS) arrive as EndpointEvents.
// Callbacks run on a Fast DDS thread: hand work off, never write from inside them to a reader of
// the same process (that can deadlock in Fast DDS 2.9).
//
// Destroy Writers and Readers before their Participant.
//
// Zero copy: a writer or reader whose profile turns data sharing ON (tadds.imu.zero_copy) and
// whose type is plain (ImuStreamSample) writes into a sample loaned from its shared segment and
// takes loaned samples (Fast DDS then neither serialises nor copies); the reader copies each
// sample out and checks that the writer did not reuse its slot meanwhile (is_sample_valid). Every
// other profile takes the copying path. The profile chooses; callers write and read alike.
//
// DDS-Security: a participant profile that names the security plugins (tadds.participant.secure*)
// gets its files from the profile or from QosProfiles::set_security (--security DIR --identity
// NAME). Every file is checked before Fast DDS sees it (security.hpp: a bad file fails here with
// its name and the reason), and the participant watches its remote peers' authentication
// (remote_subject, security_counters, the SecurityEventCallback).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tadds/dds/qos.hpp"
#include "tadds/dds/security.hpp"
#include "tadds/dds/types.hpp"

namespace tadds::dds {

namespace fdds = eprosima::fastdds::dds;

/// A status change of a writer or reader, with a readable message naming the topic.
struct EndpointEvent {
  enum class Kind {
    matched,             ///< a remote endpoint matched (count = current matches)
    unmatched,           ///< a remote endpoint went away (count = current matches)
    deadline_missed,     ///< the QoS deadline passed without a sample (count = total)
    liveliness_lost,     ///< writers lost liveliness (count = writers not alive)
    liveliness_changed,  ///< writers (re)gained liveliness (count = writers alive)
    sample_lost,         ///< samples lost on the wire (count = total)
    sample_rejected,     ///< samples rejected for resource limits (count = total)
    incompatible_qos,    ///< a remote endpoint's QoS is incompatible (policy names it)
  };
  Kind kind;
  std::string topic;
  std::int32_t count = 0;
  std::string policy;  ///< for incompatible_qos: the policy, e.g. "RELIABILITY"
  std::string message;
  /// For deadline_missed on a keyed topic: the instance that missed it (last_instance_handle).
  fdds::InstanceHandle_t instance{};
};
const char* to_string(EndpointEvent::Kind kind);
using EventCallback = std::function<void(const EndpointEvent&)>;
/// A remote endpoint matched (true) or unmatched (false) a local one.
using MatchObserver = std::function<void(const fdds::InstanceHandle_t& remote, bool matched)>;

namespace detail {
class SecurityMonitor;
}

class Participant {
 public:
  /// Creates a participant on `domain_id` from participant profile `profile`. With a secure
  /// profile, `on_security` receives the SecurityEvents (on Fast DDS or monitor threads) and a
  /// remote participant not authenticated within `auth_timeout` of its discovery is reported.
  Participant(QosProfiles profiles, const std::string& profile, int domain_id, SecurityEventCallback on_security = {},
              std::chrono::milliseconds auth_timeout = std::chrono::seconds(10));
  /// Uses a participant the application owns (it stays the application's); only the entities
  /// created here are deleted on destruction.
  Participant(fdds::DomainParticipant* application_participant, QosProfiles profiles);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  const QosProfiles& profiles() const { return profiles_; }
  int domain_id() const;

  /// True if this participant was created with DDS-Security (a secure profile).
  bool secure() const { return monitor_ != nullptr; }
  /// The checked security files (secure participants only).
  const SecurityFilesInfo& security_files() const { return security_files_; }
  /// The authenticated certificate subject of the participant of a remote endpoint (e.g. a
  /// SampleInfo::publication_handle), as that participant announced it and the handshake checked
  /// it; nullopt if not authenticated (yet), unsecured, or this participant is not secure.
  std::optional<std::string> remote_subject(const fdds::InstanceHandle_t& remote_endpoint) const;
  SecurityCounters security_counters() const;
  /// What the endpoints on `topic` tell of their matches (secure participants: the monitor tells
  /// a refused remote endpoint from an accepted one by it); empty otherwise.
  MatchObserver match_observer(const std::string& topic) const;

  /// The topic `name` of type T, created on first use (type registered once).
  template <class T>
  fdds::Topic* topic(const std::string& name) {
    return topic_impl(name, fdds::TypeSupport(new typename TypeSupportOf<T>::type()));
  }

  /// A view of `topic` (ImuSample or AlignmentState) filtered on sensor_id: `expression` lists ids
  /// and ranges ("1-3,5"). A reader on it gets only those sensors' samples, and tadds writers
  /// filter for it on their side, so the others' samples do not cross the network.
  fdds::TopicDescription* filtered_topic(fdds::Topic* topic, const std::string& expression);

  /// Whether writer (data_writer) or reader (data_reader) profile `profile` turns data sharing ON
  /// (the zero-copy profiles); throws like create_writer for an unknown profile.
  bool data_sharing_on(ProfileKind kind, const std::string& profile) const;

  fdds::DataWriter* create_writer(fdds::Topic* topic, const std::string& profile, fdds::DataWriterListener* listener);
  fdds::DataReader* create_reader(fdds::TopicDescription* topic, const std::string& profile,
                                  fdds::DataReaderListener* listener);
  void delete_writer(fdds::DataWriter* writer);
  void delete_reader(fdds::DataReader* reader);

 private:
  fdds::Topic* topic_impl(const std::string& name, fdds::TypeSupport type);
  /// Throws when data sharing is ON (`kind`) on a secure participant (it would bypass the security).
  void refuse_data_sharing_if_secure(int kind, const std::string& topic, const std::string& profile) const;
  /// Why creation failed, when data sharing is ON (`kind`) for a keyed type; "" otherwise.
  std::string data_sharing_hint(int kind, const std::string& type_name) const;
  void create_pub_sub();
  void teardown() noexcept;

  QosProfiles profiles_;
  std::unique_ptr<detail::SecurityMonitor> monitor_;  // outlives participant_ (its listener)
  SecurityFilesInfo security_files_;
  fdds::DomainParticipant* participant_ = nullptr;
  bool owned_ = false;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::vector<fdds::Topic*> own_topics_;
  std::vector<fdds::ContentFilteredTopic*> own_filtered_;  // deleted before the topics
  std::mutex mutex_;
};

namespace detail {
/// Writer-side status forwarding (non-template part of Writer<T>).
class WriterListener : public fdds::DataWriterListener {
 public:
  WriterListener(std::string topic, EventCallback cb) : topic_(std::move(topic)), cb_(std::move(cb)) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override;
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) override;
  std::int32_t matched() const { return matched_.load(); }
  void observe_matches(MatchObserver o) { observer_ = std::move(o); }

 private:
  void emit(EndpointEvent e);
  std::string topic_;
  EventCallback cb_;
  MatchObserver observer_;
  std::atomic<std::int32_t> matched_{0};
};

/// Reader-side status forwarding; on_data_available is implemented by Reader<T>.
class ReaderListenerBase : public fdds::DataReaderListener {
 public:
  ReaderListenerBase(std::string topic, EventCallback cb) : topic_(std::move(topic)), cb_(std::move(cb)) {}
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override;
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) override;
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override;
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override;
  std::int32_t matched() const { return matched_.load(); }
  void observe_matches(MatchObserver o) { observer_ = std::move(o); }

  /// Matched writers that have not delivered one valid sample for `min_age` since they matched,
  /// each returned once: a writer whose data this reader cannot read (e.g. one offering only the
  /// XCDR2 data representation: Fast DDS 2.9 matches it and drops its samples without a word).
  std::vector<fdds::InstanceHandle_t> silent_writers(std::chrono::steady_clock::duration min_age);
  /// Whether `writer` is matched now (DataReader::get_matched_publications is unsupported in 2.9).
  bool is_matched(const fdds::InstanceHandle_t& writer);

 protected:
  void emit(EndpointEvent e);
  /// Called for every valid sample; cheap once every matched writer has delivered.
  void note_delivery(const fdds::InstanceHandle_t& writer) {
    if (undelivered_.load(std::memory_order_relaxed) > 0) mark_delivered(writer);
  }
  std::string topic_;

 private:
  void mark_delivered(const fdds::InstanceHandle_t& writer);
  EventCallback cb_;
  MatchObserver observer_;
  std::atomic<std::int32_t> matched_{0};
  struct WriterSeen {
    fdds::InstanceHandle_t handle;
    std::chrono::steady_clock::time_point matched_at;
    bool delivered = false, reported = false;
  };
  std::mutex writers_mutex_;
  std::vector<WriterSeen> writers_;
  std::atomic<int> undelivered_{0};
};

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout);
}  // namespace detail

/// What a writer offers apart from its data type (a role may hold one of several types).
class WriterBase {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  std::int32_t matched() const { return listener_.matched(); }
  /// Waits until at least `n` readers have matched; false on timeout.
  bool wait_for_readers(std::int32_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_until([&] { return matched() >= n; }, timeout);
  }
  /// Waits until every matched reliable reader acknowledged all samples; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto ms = timeout.count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1000000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  fdds::DataWriter* get() const { return writer_; }
  /// True if samples are written into loaned shared memory (data sharing ON, plain type).
  bool loans() const { return loans_; }
  /// Samples written from a loan so far.
  std::uint64_t loaned_writes() const { return loaned_writes_.load(std::memory_order_relaxed); }

 protected:
  WriterBase(Participant& p, const std::string& topic, EventCallback on_event)
      : participant_(p), listener_(topic, std::move(on_event)) {
    listener_.observe_matches(p.match_observer(topic));
  }
  ~WriterBase() { participant_.delete_writer(writer_); }
  void create(fdds::Topic* topic, const std::string& profile) {
    writer_ = participant_.create_writer(topic, profile, &listener_);
    loans_ = writer_->get_qos().data_sharing().kind() == fdds::ON && writer_->get_type().is_plain();
  }

  Participant& participant_;
  detail::WriterListener listener_;
  fdds::DataWriter* writer_ = nullptr;
  bool loans_ = false;
  std::atomic<std::uint64_t> loaned_writes_{0};
};

/// A typed writer of data type T (ImuSample, ImuStreamSample, NavSolution, AlignmentState).
template <class T>
class Writer : public WriterBase {
 public:
  Writer(Participant& p, const std::string& topic, const std::string& profile, EventCallback on_event = {})
      : WriterBase(p, topic, std::move(on_event)) {
    create(p.topic<T>(topic), profile);
  }

  /// Writes one sample; false if Fast DDS refused it (e.g. a reliable writer timed out).
  bool write(const T& sample) {
    if (loans_) return emplace([&](T& m) { m = sample; });
    return writer_->write(const_cast<T*>(&sample));
  }
  /// Writes the sample `fill(T&)` sets (every member): with loans, built in the writer's shared
  /// memory, so nothing is copied on the way to a data-sharing reader.
  template <class Fill>
  bool emplace(Fill&& fill) {
    void* p = nullptr;
    // Without a loan (copying profile, or the pool exhausted: every slot still held by a reader)
    // the sample is built here and copied, as any write.
    if (!loans_ || writer_->loan_sample(p, fdds::DataWriter::LoanInitializationKind::ZERO_LOAN_INITIALIZATION) !=
                       ReturnCode_t::RETCODE_OK) {
      T m{};
      fill(m);
      return writer_->write(&m);
    }
    fill(*static_cast<T*>(p));
    if (!writer_->write(p)) {  // (write returns bool in 2.9)
      writer_->discard_loan(p);
      return false;
    }
    loaned_writes_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
};

/// A typed reader of T: every valid sample is handed to `on_sample` (on a Fast DDS thread).
template <class T>
class Reader : private detail::ReaderListenerBase {
 public:
  using SampleCallback = std::function<void(const T&, const fdds::SampleInfo&)>;

  /// `filter`: a content filter expression on the topic ("" = every sample; see filtered_topic).
  Reader(Participant& p, const std::string& topic, const std::string& profile, SampleCallback on_sample,
         EventCallback on_event = {}, const std::string& filter = {})
      : detail::ReaderListenerBase(topic, std::move(on_event)), participant_(p), on_sample_(std::move(on_sample)) {
    observe_matches(p.match_observer(topic));
    fdds::Topic* t = p.topic<T>(topic);
    // Decided before the reader exists: its listener may run at once.
    loans_ = p.data_sharing_on(ProfileKind::data_reader, profile) && typename TypeSupportOf<T>::type().is_plain();
    reader_ = p.create_reader(filter.empty() ? static_cast<fdds::TopicDescription*>(t) : p.filtered_topic(t, filter),
                              profile, this);
  }
  ~Reader() { participant_.delete_reader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  using detail::ReaderListenerBase::is_matched;
  using detail::ReaderListenerBase::matched;
  using detail::ReaderListenerBase::silent_writers;
  bool wait_for_writers(std::int32_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_until([&] { return matched() >= n; }, timeout);
  }
  fdds::DataReader* get() const { return reader_; }
  /// True if samples are taken as loans from the writer's shared memory (data sharing ON, plain type).
  bool loans() const { return loans_; }
  /// Loaned samples handed on so far, and those the writer reused before they were read (lost).
  std::uint64_t loaned_takes() const { return loaned_takes_.load(std::memory_order_relaxed); }
  std::uint64_t overwritten() const { return overwritten_.load(std::memory_order_relaxed); }

 private:
  void on_data_available(fdds::DataReader* reader) override {
    if (loans_) {
      take_loaned(reader);
      return;
    }
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      note_delivery(info.publication_handle);
      if (on_sample_) on_sample_(sample_, info);
    }
  }

  void take_loaned(fdds::DataReader* reader) {
    fdds::LoanableSequence<T> data;
    fdds::SampleInfoSeq infos;
    while (reader->take(data, infos) == ReturnCode_t::RETCODE_OK) {
      for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;
        sample_ = data[i];
        // A best-effort writer may have reused the slot while it was copied: then it is lost.
        if (!reader->is_sample_valid(&data[i], &infos[i])) {
          overwritten_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        loaned_takes_.fetch_add(1, std::memory_order_relaxed);
        note_delivery(infos[i].publication_handle);
        if (on_sample_) on_sample_(sample_, infos[i]);
      }
      reader->return_loan(data, infos);
    }
  }

  Participant& participant_;
  SampleCallback on_sample_;
  T sample_{};  // reused: no allocation per sample
  fdds::DataReader* reader_ = nullptr;
  bool loans_ = false;
  std::atomic<std::uint64_t> loaned_takes_{0}, overwritten_{0};
};

}  // namespace tadds::dds
