#pragma once
// tadds::dds::AlignmentNode — the alignment participant as an embeddable class: subscribes to
// NavSolution (MINS) and ImuSample (SIMUs), runs one pipeline::Aligner per SIMU sensor_id and
// publishes AlignmentState per sensor. The DDS layer only moves samples: the math is the same
// Aligner `tadds align --offline` drives, so with reliable QoS a live run gives the offline result.
//
//   dds::AlignmentNodeConfig cfg;
//   cfg.installation = config::load_installation("aircraft.yaml");   // what the filter knows
//   cfg.on_state = [](const pipeline::AlignmentEstimate& e) { ... };  // worker thread
//   dds::AlignmentNode node(my_domain_participant, dds::QosProfiles::load(""), cfg);
//
// Threads: the reader listeners (Fast DDS threads) only take valid samples, convert them and queue
// them; ONE worker thread drains the queue in arrival order, drives the Aligners, writes the
// AlignmentState samples and calls on_state / on_log. So nothing is written from inside a
// listener, and the Aligners need no lock. The result depends only on the samples (values and time
// stamps), never on wall-clock time, as long as a SIMU stream does not run more than the Aligner's
// mins_wait_s ahead of the MINS stream (pipeline/aligner.hpp).
//
// Per sensor, documented behaviour:
//   - first sample: the Aligner is created from the installation's station (config::aligner_config;
//     from a warm-start prior if one is given, or resumed, see below) and given the recent MINS
//     history, so a sensor that starts after the MINS aligns at once; a sensor_id the installation
//     does not have is unknown: its samples are counted (unknown_sensor), logged once, and
//     skipped; those sensor_ids leaves out are not delivered at all (a content filter);
//   - resume: a restarted node loses nothing it had published. A sensor's first sample resumes from
//     the newest earlier state of that sensor (resume_states, e.g. the node's own state files, or
//     an AlignmentState read from the network at start) if that state is at most resume_max_age_s
//     of SIMU time older than the sample: mounting, lever arm and biases with their 1σ
//     (config::resume_prior), seq continuing after the state's; logged, and HEALTH_WARM_START set;
//   - a sample from a NEW publisher (another DataWriter GUID, e.g. a restarted SIMU process):
//     the alignment of that sensor RESTARTS (fresh Aligner: its old state belongs to a stream that
//     ended; the new one starts its own time line); the published seq keeps increasing;
//   - bad samples (NaN, time backwards, duplicate seq, bad dt): rejected by the Aligner, counted
//     in bad_samples, logged; the filter is unaffected;
//   - a missed IMU deadline raises HEALTH_DEADLINE_MISSED on that sensor with its next sample (held
//     for the Aligner's health_hold_s; a stream that ended is not flagged). The deadline is the IMU
//     reader profile's QoS deadline, or, on a best-effort profile without one (the default,
//     tadds.imu.low_latency), the node's own: imu_deadline_periods SIMU periods; a missed MINS deadline
//     on every sensor; the Aligner flags MINS_STALE and
//     coasts by itself when MINS data stops, and recovers when it comes back;
//   - incompatible QoS, lost samples, liveliness changes: counted and logged with the topic and
//     the policy named.
// MINS: the node follows one NavSolution source_id (cfg.mins_source_id, the installation's, or the
// first one seen); other sources are counted and ignored.
// DDS-Security (cfg.sensor_identity): DDS permissions grant a topic, not a key, so any SIMU
// identity may publish any sensor_id; the node accepts a sensor's samples only from a writer whose
// participant is authenticated as that sensor's identity, and counts and reports the others.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <map>

#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/dds/qos.hpp"
#include "tadds/dds/topics.hpp"
#include "tadds/pipeline/aligner.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace tadds::dds {

/// The sensor_id filter of the IMU reader for `ids` (Participant::filtered_topic): "3", runs of
/// consecutive ids as "1-32", joined by commas; "" for an empty list (no filter).
std::string sensor_filter_expression(std::vector<std::uint32_t> ids);

/// Where an AlignmentState's latency goes inside the node (steady clock [ns], CLOCK_MONOTONIC: the
/// same time line for every process on the host, so another process can join these with its own
/// send and receive times). 0 where unknown.
struct StageTimes {
  core::TimeNs stamp_ns = 0;             ///< the state's stamp (its last SIMU sample)
  std::int64_t imu_taken_ns = 0;         ///< that SIMU sample taken from the reader (listener thread)
  std::int64_t imu_dequeued_ns = 0;      ///< ... and taken from the queue by the worker
  bool after_mins = false;               ///< the state was released by a MINS sample (it waited for it)
  std::int64_t trigger_taken_ns = 0;     ///< the sample whose handling published the state: taken ...
  std::int64_t trigger_dequeued_ns = 0;  ///< ... and dequeued (= the IMU sample's if !after_mins)
  std::int64_t write_start_ns = 0;       ///< the estimate handed to the node (filter done)
  std::int64_t write_done_ns = 0;        ///< DataWriter::write returned
};

/// The CSV form of StageTimes (`tadds align --stage-times`): the header line and one row.
inline constexpr const char* kStageTimesCsvHeader =
    "sensor_id,stamp_ns,imu_taken_ns,imu_dequeued_ns,after_mins,trigger_taken_ns,trigger_dequeued_ns,"
    "write_start_ns,write_done_ns";
std::string stage_times_csv_row(std::uint32_t sensor_id, const StageTimes& t);

struct AlignmentNodeConfig {
  TopicNames topics;
  ProfileNames profiles;
  /// Written into every AlignmentState (its `producer`), so that consumers, and other aligners,
  /// can tell who produced a state ("": <host name>:<pid>). At most 63 characters.
  std::string node_name;
  /// What the filter knows: the MINS and the SIMU stations (config/installation.hpp).
  config::Installation installation;
  /// The stations aligned here (empty: every station of the installation). When given, the IMU
  /// reader is on a content-filtered topic of these sensor ids (sensor_filter_expression), so
  /// several nodes can share the SIMUs of one aircraft and each receives only its own IMU data
  /// (Fast DDS filters on the writer's side for remote readers).
  std::vector<std::uint32_t> sensor_ids;
  /// With sensor_ids: subscribe through the content filter (false: the plain topic, every sensor's
  /// data delivered and the others' dropped here as unknown_sensor; for comparisons).
  bool sensor_content_filter = true;
  /// Per sensor, a start from an earlier estimate instead of the installation's tolerances
  /// (config::warm_start_prior of a calibration file).
  std::map<std::uint32_t, config::StationPrior> warm_start;
  /// Resume each sensor from its newest earlier state (see the header comment): the states given
  /// here, and those read from the alignment topic (reader profile profiles.alignment_reader) until
  /// the sensor's first sample.
  bool resume = true;
  std::map<std::uint32_t, pipeline::AlignmentEstimate> resume_states;
  double resume_max_age_s = 60.0;  ///< [s of SIMU time]
  /// Follow only this NavSolution source_id (default: the installation's mins.source_id, else the
  /// first source seen).
  std::optional<std::uint32_t> mins_source_id;
  /// Publish AlignmentState (false: callbacks only, e.g. when the application publishes itself).
  bool publish_states = true;
  /// The node's own deadline on each SIMU stream [SIMU sample periods, the period being the stream's
  /// dt_s]: no sample of a sensor for this long (steady time) is reported as a missed deadline,
  /// exactly as the DDS deadline QoS would be (deadline_missed, a log line, HEALTH_DEADLINE_MISSED
  /// with the sensor's next sample), once per silence. Why not the QoS: Fast DDS 2.9 re-arms its
  /// deadline timer on its event thread at every write and every reception (+16-25 us one way on
  /// these machines, docs/performance.md); this costs a clock read per sample. Active only when the
  /// IMU reader profile is best effort without a deadline of its own: a QoS deadline is reported by
  /// Fast DDS instead, and a reliable IMU profile is a replay, where a pause is no fault. 0: off.
  double imu_deadline_periods = 3.0;
  /// MINS history kept to start a sensor that appears late [s of MINS time].
  double nav_history_s = 30.0;
  /// Every new estimate (worker thread; keep it short).
  std::function<void(const pipeline::AlignmentEstimate&)> on_state;
  /// Stage times of every state published (worker thread; unset: not taken, no cost).
  std::function<void(std::uint32_t sensor_id, const StageTimes&)> on_stage_times;
  /// Log lines of the node and of its Aligners (worker or Fast DDS thread; must be thread-safe).
  std::function<void(pipeline::LogLevel, const std::string&)> on_log;
  /// DDS-Security: the identity a sensor's writer must be authenticated as, i.e. the common name
  /// of its certificate ("simu-<id>" as scripts/security-init.sh names them). A sample of that
  /// sensor from any other writer (another identity, or one not authenticated) is counted
  /// (foreign_writer), reported once per writer and sensor, and skipped: it never reaches, nor
  /// restarts, the sensor's alignment. Unset: no check. Needs a secure tadds Participant (it
  /// records which remote participant is authenticated as whom): the node throws otherwise.
  std::function<std::string(std::uint32_t sensor_id)> sensor_identity;
};

/// Node-level counters (per-sensor counters are in the estimates and aligner_counters()).
struct AlignmentNodeCounters {
  std::uint64_t imu_received = 0;        ///< valid ImuSample samples taken
  std::uint64_t nav_received = 0;        ///< valid NavSolution samples taken (all sources)
  std::uint64_t nav_other_source = 0;    ///< NavSolution samples of a source not followed
  std::uint64_t unknown_sensor = 0;      ///< ImuSample samples of sensors not aligned here
  std::uint64_t resumed = 0;             ///< sensors resumed from an earlier state
  std::uint64_t publisher_restarts = 0;  ///< sensors whose publisher changed (alignment restarted)
  /// ImuSample samples dropped because another writer publishes the same sensor_id (first writer
  /// wins while it delivers; another takes over after 1 s of silence of the current)
  std::uint64_t duplicate_writer = 0;
  /// MINS writers that started a new time line (stamps before the last followed): every sensor's
  /// alignment restarted from there
  std::uint64_t mins_restarts = 0;
  /// other aligners seen publishing states for sensors this node aligns (warned once each)
  std::uint64_t other_aligners = 0;
  std::uint64_t foreign_writer = 0;    ///< ImuSample samples refused: writer not authenticated as the sensor
  std::uint64_t deadline_missed = 0;   ///< deadline-missed events (IMU and MINS readers)
  std::uint64_t incompatible_qos = 0;  ///< incompatible-QoS events (any endpoint)
  std::uint64_t silent_writers = 0;    ///< writers matched 5 s without one readable sample (logged)
  std::uint64_t samples_lost = 0;      ///< samples reported lost by the readers
  std::uint64_t samples_rejected = 0;  ///< samples rejected by the readers (resource limits)
  std::uint64_t liveliness_lost = 0;   ///< liveliness-lost events
  std::uint64_t states_published = 0;  ///< AlignmentState samples written
  std::uint64_t write_failures = 0;    ///< AlignmentState writes Fast DDS refused
  std::size_t queue_high_water = 0;    ///< most samples ever waiting for the worker
};

class Participant;

class AlignmentNode {
 public:
  /// On a tadds Participant (which may wrap the application's DomainParticipant).
  AlignmentNode(Participant& participant, AlignmentNodeConfig cfg);
  /// On the application's own DomainParticipant (it stays the application's).
  AlignmentNode(eprosima::fastdds::dds::DomainParticipant* application_participant, QosProfiles profiles,
                AlignmentNodeConfig cfg);
  /// Creates its own participant (profile cfg.profiles.participant) on `domain_id`.
  AlignmentNode(QosProfiles profiles, int domain_id, AlignmentNodeConfig cfg);
  /// Stops the worker (queued samples are processed first) and deletes the node's entities.
  ~AlignmentNode();
  AlignmentNode(const AlignmentNode&) = delete;
  AlignmentNode& operator=(const AlignmentNode&) = delete;

  /// Waits until every sample taken so far has been processed; false on timeout.
  bool wait_idle(std::chrono::milliseconds timeout);
  /// End of input: processes the queue, then finishes every Aligner (flushes the denoiser and
  /// pending data) and publishes each sensor's final state. The node keeps running afterwards
  /// (new samples start new alignments).
  void finish();

  /// Waits until every reliable reader acknowledged the published states; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);

  std::vector<std::uint32_t> sensors() const;
  /// The latest estimate of a sensor (seq as published).
  std::optional<pipeline::AlignmentEstimate> latest(std::uint32_t sensor_id) const;
  std::optional<pipeline::AlignerCounters> aligner_counters(std::uint32_t sensor_id) const;
  AlignmentNodeCounters counters() const;
  std::int32_t imu_writers() const;
  std::int32_t nav_writers() const;
  /// True once samples have arrived and every IMU and NavSolution writer has gone again (the
  /// publishers finished); the CLI's --exit-when-done uses it.
  bool publishers_gone() const;
  Participant& participant();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tadds::dds
