#include "tadds/dds/alignment_node.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <variant>

#include "tadds/core/error.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/participant.hpp"

namespace tadds::dds {
namespace {
/// A writer of a sensor_id takes the station over from the current one once the current is no
/// longer matched (its process ended) or has delivered nothing for this long (killed: its
/// participant's lease has not yet run out); before, it is a duplicate.
constexpr std::int64_t kWriterTakeoverNs = 1'000'000'000;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

std::string stage_times_csv_row(std::uint32_t sensor_id, const StageTimes& t) {
  return fmt::format("{},{},{},{},{},{},{},{},{}", sensor_id, t.stamp_ns, t.imu_taken_ns, t.imu_dequeued_ns,
                     t.after_mins ? 1 : 0, t.trigger_taken_ns, t.trigger_dequeued_ns, t.write_start_ns,
                     t.write_done_ns);
}

struct AlignmentNode::Impl {
  struct NavItem {
    core::NavSample s;
    std::uint32_t source_id;
    fdds::InstanceHandle_t publication;
    std::int64_t arrival_ns;  ///< steady clock when taken
  };
  struct ImuItem {
    core::ImuIncrement s;
    std::uint32_t sensor_id;
    fdds::InstanceHandle_t instance;
    fdds::InstanceHandle_t publication;
    std::int64_t arrival_ns;  ///< steady clock when taken
  };
  struct DeadlineItem {
    bool imu;  ///< IMU reader (else MINS)
    fdds::InstanceHandle_t instance;
  };
  struct StateItem {  ///< an AlignmentState on the network (resume)
    pipeline::AlignmentEstimate e;
    fdds::InstanceHandle_t publication;
    std::string producer;
  };
  struct FinishItem {};
  using Item = std::variant<NavItem, ImuItem, DeadlineItem, StateItem, FinishItem>;

  struct Sensor {
    std::unique_ptr<pipeline::Aligner> aligner;
    fdds::InstanceHandle_t instance;
    fdds::InstanceHandle_t publication;
    std::uint64_t seq_base = 0;        ///< seq published before the current Aligner
    bool deadline_pending = false;     ///< a deadline was missed; raised with the next sample
    std::int64_t last_arrival_ns = 0;  ///< node deadline: steady time of the last sample taken
    std::int64_t limit_ns = 0;         ///< node deadline: imu_deadline_periods x the last dt_s (0: none)
    bool silent = false;               ///< node deadline: missed, not yet followed by a sample
    std::optional<pipeline::AlignmentEstimate> latest;
    std::int64_t last_sample_ns = 0;                       ///< steady time of the current writer's last sample
    std::set<fdds::InstanceHandle_t> duplicates_reported;  ///< other writers of this sensor_id, said once
  };

  explicit Impl(AlignmentNodeConfig cfg) : cfg_(std::move(cfg)) {}
  ~Impl();

  void start();
  void enqueue(Item item);
  void worker();
  bool wait_idle(std::chrono::milliseconds timeout);
  void handle(const NavItem& n);
  void handle(const ImuItem& m);
  void handle(const DeadlineItem& d);
  void handle(const StateItem& st);
  void handle(const FinishItem&);
  bool aligned_here(std::uint32_t id) const;
  void check_node_deadlines(std::int64_t now_ns);
  void check_silent_writers();
  bool writer_allowed(const ImuItem& m);
  Sensor* sensor(std::uint32_t id, core::TimeNs first_ns);
  void new_aligner(std::uint32_t id, Sensor& s, core::TimeNs first_ns, bool may_resume);
  void publish(std::uint32_t id, const pipeline::AlignmentEstimate& e);
  void note_item_times(const Item& item);
  void stage_times(std::uint32_t id, const pipeline::AlignmentEstimate& e, std::int64_t start, std::int64_t done) const;
  void on_event(const EndpointEvent& e, bool imu);
  void log(pipeline::LogLevel level, const std::string& msg) const;

  AlignmentNodeConfig cfg_;
  std::unique_ptr<Participant> owned_participant_;
  Participant* participant_ = nullptr;

  mutable std::mutex mutex_;  // queue, counters, latest estimates
  std::condition_variable cv_;
  std::condition_variable idle_cv_;
  std::deque<Item> queue_;
  bool busy_ = false;
  bool stop_ = false;
  AlignmentNodeCounters counters_;
  std::map<std::uint32_t, pipeline::AlignmentEstimate> latest_;
  std::map<std::uint32_t, pipeline::AlignerCounters> aligner_counters_;
  std::atomic<bool> any_sample_{false};
  std::int64_t next_silent_check_ns_ = 0;   ///< worker only
  std::atomic<bool> readers_ready_{false};  ///< the constructor has made every reader
  std::mutex silent_mutex_;                 ///< check_silent_writers against the destructor
  std::atomic<bool> node_deadline_{false};  ///< the node supervises the IMU deadline (see config)

  // Worker-thread state.
  std::set<std::uint32_t> unknown_logged_;  ///< sensors not aligned here (logged once)
  std::map<std::uint32_t, Sensor> sensors_;
  std::deque<core::NavSample> nav_history_;
  std::optional<std::uint32_t> mins_source_;
  bool other_source_logged_ = false;
  std::string node_name_;                            ///< the producer written into every state
  std::set<fdds::InstanceHandle_t> other_aligners_;  ///< writers of states for our sensors, said once
  fdds::InstanceHandle_t mins_writer_;               ///< the writer of the MINS solutions followed
  std::optional<core::TimeNs> last_nav_ns_;          ///< stamp of the last solution followed
  std::int64_t next_deadline_check_ns_ = INT64_MAX;  ///< no later than the earliest node deadline
  /// sensor_identity: verdict per (writer, sensor) once its participant is authenticated; refusals logged once.
  std::map<std::pair<fdds::InstanceHandle_t, std::uint32_t>, bool> writer_verdict_;
  std::set<std::pair<fdds::InstanceHandle_t, std::uint32_t>> unverified_logged_;

  std::map<std::uint32_t, pipeline::AlignmentEstimate> network_states_;  ///< newest per sensor (resume)

  // Stage times (cfg_.on_stage_times): the item being handled, and the recent SIMU samples'.
  struct ItemTimes {
    bool nav = false;
    std::int64_t taken_ns = 0, dequeued_ns = 0;
  };
  ItemTimes current_;
  struct ImuTimes {
    std::uint32_t sensor_id;
    core::TimeNs stamp_ns;
    std::int64_t taken_ns, dequeued_ns;
  };
  std::deque<ImuTimes> recent_imu_;  ///< the last samples (a state may wait for its MINS sample)

  std::unique_ptr<Writer<tadds::AlignmentState>> state_writer_;
  fdds::InstanceHandle_t own_writer_{};
  std::unique_ptr<Reader<tadds::AlignmentState>> state_reader_;
  std::unique_ptr<Reader<tadds::NavSolution>> nav_reader_;
  std::unique_ptr<Reader<tadds::ImuSample>> imu_reader_;  ///< the keyed IMU topic, or (data sharing ON)
  std::map<std::uint32_t, std::unique_ptr<Reader<tadds::ImuStreamSample>>> imu_streams_;  ///< one per sensor
  std::set<std::uint32_t> stream_mismatch_logged_;  ///< per-sensor topics whose samples named another id
  bool imu_per_sensor_ = false;  ///< per-sensor IMU topics (data sharing ON); set before the readers exist
  std::thread worker_;

  /// The topic sensor `id`'s samples come on.
  std::string imu_topic(std::uint32_t id) const {
    return imu_per_sensor_ ? imu_stream_topic(cfg_.topics.imu, id) : cfg_.topics.imu;
  }
  /// The instance handle a per-sensor topic's samples and deadline events carry (its topic has
  /// no key, so Fast DDS gives none): the sensor id in the handle's bytes.
  static fdds::InstanceHandle_t stream_instance(std::uint32_t id) {
    fdds::InstanceHandle_t h;
    for (int i = 0; i < 4; ++i) h.value[i] = static_cast<std::uint8_t>(id >> (8 * i));
    h.value[15] = 0x5A;  // not a key hash of the keyed topic's
    return h;
  }
  void make_imu_readers();
  /// Whether `writer` is a matched writer of sensor `id`'s IMU topic.
  bool imu_matched(std::uint32_t id, const fdds::InstanceHandle_t& writer) {
    std::lock_guard<std::mutex> guard(silent_mutex_);  // not while the destructor deletes the readers
    if (!readers_ready_) return false;
    if (imu_reader_) return imu_reader_->is_matched(writer);
    const auto it = imu_streams_.find(id);
    return it != imu_streams_.end() && it->second->is_matched(writer);
  }
};

AlignmentNode::AlignmentNode(Participant& participant, AlignmentNodeConfig cfg)
    : impl_(std::make_unique<Impl>(std::move(cfg))) {
  impl_->participant_ = &participant;
  impl_->start();
}

AlignmentNode::AlignmentNode(fdds::DomainParticipant* application_participant, QosProfiles profiles,
                             AlignmentNodeConfig cfg)
    : impl_(std::make_unique<Impl>(std::move(cfg))) {
  impl_->owned_participant_ = std::make_unique<Participant>(application_participant, std::move(profiles));
  impl_->participant_ = impl_->owned_participant_.get();
  impl_->start();
}

AlignmentNode::AlignmentNode(QosProfiles profiles, int domain_id, AlignmentNodeConfig cfg)
    : impl_(std::make_unique<Impl>(std::move(cfg))) {
  impl_->owned_participant_ =
      std::make_unique<Participant>(std::move(profiles), impl_->cfg_.profiles.participant, domain_id);
  impl_->participant_ = impl_->owned_participant_.get();
  impl_->start();
}

AlignmentNode::~AlignmentNode() = default;

void AlignmentNode::Impl::start() {
  cfg_.installation.validate();
  for (std::uint32_t id : cfg_.sensor_ids) cfg_.installation.station(id);  // throws naming the ids it has
  for (const auto& [id, p] : cfg_.warm_start) {
    if (!cfg_.installation.find(id))
      throw Error(fmt::format("AlignmentNode: a warm start for sensor_id {}, which installation {} does not have", id,
                              cfg_.installation.source));
  }
  if (!cfg_.mins_source_id) cfg_.mins_source_id = cfg_.installation.mins.source_id;
  if (!(cfg_.nav_history_s >= 0.0)) throw Error("AlignmentNode: nav_history_s must be >= 0");
  if (!(cfg_.resume_max_age_s > 0.0) || !std::isfinite(cfg_.resume_max_age_s))
    throw Error("AlignmentNode: resume_max_age_s must be finite and > 0");
  node_name_ = cfg_.node_name;
  if (node_name_.empty()) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    node_name_ = fmt::format("{}:{}", host, ::getpid());
  }
  if (node_name_.size() > 63)
    throw Error(fmt::format("AlignmentNode: node name '{}' is longer than 63 characters (AlignmentState.producer)",
                            node_name_));
  if (cfg_.sensor_identity && !participant_->secure())
    throw Error(
        "AlignmentNode: sensor_identity needs a secure participant created by tadds (a DDS-Security profile): it "
        "records which remote participant is authenticated as whom");
  if (!(cfg_.imu_deadline_periods >= 0.0) || !std::isfinite(cfg_.imu_deadline_periods))
    throw Error("AlignmentNode: imu_deadline_periods must be finite and >= 0 (0: off)");
  // Fixed order: the worker first (readers may deliver at once), then writer, readers.
  worker_ = std::thread([this] { worker(); });
  try {
    if (cfg_.publish_states) {
      state_writer_ = std::make_unique<Writer<tadds::AlignmentState>>(
          *participant_, cfg_.topics.alignment, cfg_.profiles.alignment_writer,
          [this](const EndpointEvent& e) { on_event(e, false); });
      own_writer_ = state_writer_->get()->get_instance_handle();
    }
    if (cfg_.resume) {
      state_reader_ = std::make_unique<Reader<tadds::AlignmentState>>(
          *participant_, cfg_.topics.alignment, cfg_.profiles.alignment_reader,
          [this](const tadds::AlignmentState& m, const fdds::SampleInfo& info) {
            enqueue(StateItem{from_msg(m), info.publication_handle, m.producer().to_string()});
          },
          [this](const EndpointEvent& e) { on_event(e, false); });
    }
    nav_reader_ = std::make_unique<Reader<tadds::NavSolution>>(
        *participant_, cfg_.topics.nav, cfg_.profiles.nav_reader,
        [this](const tadds::NavSolution& m, const fdds::SampleInfo& info) {
          any_sample_ = true;
          enqueue(NavItem{from_msg(m), m.source_id(), info.publication_handle, steady_ns()});
        },
        [this](const EndpointEvent& e) { on_event(e, false); });
    make_imu_readers();
    readers_ready_ = true;  // the worker may look at the readers from now on
  } catch (...) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
    imu_reader_.reset();
    imu_streams_.clear();
    nav_reader_.reset();
    state_reader_.reset();
    state_writer_.reset();
    throw;
  }
}

AlignmentNode::Impl::~Impl() {
  // Readers first: no new samples; then the worker drains what is queued; then the writer.
  {
    std::lock_guard<std::mutex> lk(silent_mutex_);  // not while the worker looks at them
    readers_ready_ = false;
  }
  imu_reader_.reset();
  imu_streams_.clear();
  nav_reader_.reset();
  state_reader_.reset();
  {
    std::lock_guard<std::mutex> lk(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  state_writer_.reset();
  owned_participant_.reset();
}

void AlignmentNode::Impl::make_imu_readers() {
  fdds::DataReaderQos q;
  // Before any IMU reader exists: every IMU sample the worker handles comes after it.
  imu_per_sensor_ = participant_->data_sharing_on(ProfileKind::data_reader, cfg_.profiles.imu_reader);
  if (imu_per_sensor_) {
    // Zero copy: one unkeyed topic per sensor aligned here (the topics are the content filter).
    const std::vector<std::uint32_t> ids = cfg_.sensor_ids.empty() ? cfg_.installation.sensor_ids() : cfg_.sensor_ids;
    for (std::uint32_t id : ids) {
      const std::string topic = imu_stream_topic(cfg_.topics.imu, id);
      auto reader = std::make_unique<Reader<tadds::ImuStreamSample>>(
          *participant_, topic, cfg_.profiles.imu_reader,
          [this, id, topic](const tadds::ImuStreamSample& m, const fdds::SampleInfo& info) {
            any_sample_ = true;
            if (m.sensor_id() != id) {
              bool first = false;
              {
                std::lock_guard<std::mutex> lk(mutex_);
                ++counters_.unknown_sensor;
                first = stream_mismatch_logged_.insert(id).second;
              }
              if (first)
                log(pipeline::LogLevel::kWarn,
                    fmt::format("alignment node: topic '{}': a sample names sensor_id {}, not {}; such samples are "
                                "skipped",
                                topic, m.sensor_id(), id));
              return;
            }
            enqueue(ImuItem{from_msg(m), id, stream_instance(id), info.publication_handle, steady_ns()});
          },
          [this, id](const EndpointEvent& e) {
            EndpointEvent ev = e;
            ev.instance = stream_instance(id);
            on_event(ev, true);
          });
      q = reader->get()->get_qos();
      imu_streams_.emplace(id, std::move(reader));
    }
  } else {
    imu_reader_ = std::make_unique<Reader<tadds::ImuSample>>(
        *participant_, cfg_.topics.imu, cfg_.profiles.imu_reader,
        [this](const tadds::ImuSample& m, const fdds::SampleInfo& info) {
          any_sample_ = true;
          enqueue(ImuItem{from_msg(m), m.sensor_id(), info.instance_handle, info.publication_handle, steady_ns()});
        },
        [this](const EndpointEvent& e) { on_event(e, true); },
        sensor_filter_expression(cfg_.sensor_content_filter ? cfg_.sensor_ids : std::vector<std::uint32_t>{}));
    q = imu_reader_->get()->get_qos();
  }
  // The node's own IMU deadline only where Fast DDS has none and the stream is a live one.
  node_deadline_ = cfg_.imu_deadline_periods > 0.0 && q.deadline().period == eprosima::fastrtps::c_TimeInfinite &&
                   q.reliability().kind == fdds::BEST_EFFORT_RELIABILITY_QOS;
}

void AlignmentNode::Impl::enqueue(Item item) {
  {
    std::lock_guard<std::mutex> lk(mutex_);
    if (std::holds_alternative<ImuItem>(item)) ++counters_.imu_received;
    if (std::holds_alternative<NavItem>(item)) ++counters_.nav_received;
    queue_.push_back(std::move(item));
    counters_.queue_high_water = std::max(counters_.queue_high_water, queue_.size());
  }
  cv_.notify_one();
}

void AlignmentNode::Impl::worker() {
  std::unique_lock<std::mutex> lk(mutex_);
  const auto ready = [&] { return stop_ || !queue_.empty(); };
  for (;;) {
    // Idle: sleep until a sample comes or, with the node's IMU deadline, until the earliest one;
    // at least once a second for the silent-writer check.
    const std::int64_t now = steady_ns();
    if (now >= next_silent_check_ns_) {
      next_silent_check_ns_ = now + 1'000'000'000;
      lk.unlock();
      check_silent_writers();
      lk.lock();
    }
    std::int64_t wake = next_silent_check_ns_;
    if (node_deadline_ && next_deadline_check_ns_ != INT64_MAX) wake = std::min(wake, next_deadline_check_ns_);
    cv_.wait_until(lk, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(wake)), ready);
    if (queue_.empty()) {
      if (stop_) return;
      if (node_deadline_) {
        lk.unlock();
        check_node_deadlines(steady_ns());
        lk.lock();
      }
      continue;
    }
    Item item = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lk.unlock();
    if (cfg_.on_stage_times) note_item_times(item);
    std::visit([this](const auto& x) { handle(x); }, item);
    lk.lock();
    busy_ = false;
    if (queue_.empty()) idle_cv_.notify_all();
  }
}

bool AlignmentNode::Impl::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lk(mutex_);
  return idle_cv_.wait_for(lk, timeout, [&] { return queue_.empty() && !busy_; });
}

bool AlignmentNode::wait_idle(std::chrono::milliseconds timeout) {
  return impl_->wait_idle(timeout);
}

void AlignmentNode::finish() {
  impl_->enqueue(Impl::FinishItem{});
  impl_->wait_idle(std::chrono::hours(24));
}

namespace {
/// "eProsima Fast DDS" etc. from the vendor id Fast DDS participants put first in their GUID
/// prefix; other vendors build the prefix their own way: named by it.
std::string writer_origin(const fdds::InstanceHandle_t& h) {
  eprosima::fastrtps::rtps::GUID_t g;
  eprosima::fastrtps::rtps::iHandle2GUID(g, h);
  const auto& v = g.guidPrefix.value;
  if (v[0] == 0x01 && v[1] == 0x0f) return fmt::format("a Fast DDS writer ({})", fmt::streamed(g));
  return fmt::format("writer {} (not Fast DDS, or a prefix of another form)", fmt::streamed(g));
}
}  // namespace

void AlignmentNode::Impl::check_silent_writers() {
  std::lock_guard<std::mutex> guard(silent_mutex_);
  if (!readers_ready_) return;
  constexpr auto kSilent = std::chrono::seconds(5);
  const auto report = [&](const std::string& topic, const std::vector<fdds::InstanceHandle_t>& hs) {
    for (const auto& h : hs) {
      {
        std::lock_guard<std::mutex> lk(mutex_);
        ++counters_.silent_writers;
      }
      log(pipeline::LogLevel::kWarn,
          fmt::format("topic '{}': {} matched 5 s ago and has delivered no sample this reader could read: a writer "
                      "that offers only the XCDR2 data representation (e.g. Cyclone DDS with @appendable or "
                      "@mutable types) or another type layout under the same name; tadds reads XCDR1, final "
                      "extensibility (idl/)",
                      topic, writer_origin(h)));
    }
  };
  if (imu_reader_) report(cfg_.topics.imu, imu_reader_->silent_writers(kSilent));
  for (const auto& [id, r] : imu_streams_) report(imu_topic(id), r->silent_writers(kSilent));
  if (nav_reader_) report(cfg_.topics.nav, nav_reader_->silent_writers(kSilent));
}

void AlignmentNode::Impl::log(pipeline::LogLevel level, const std::string& msg) const {
  if (cfg_.on_log) cfg_.on_log(level, msg);
}

void AlignmentNode::Impl::on_event(const EndpointEvent& e, bool imu) {
  using K = EndpointEvent::Kind;
  pipeline::LogLevel level = pipeline::LogLevel::kInfo;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    switch (e.kind) {
      case K::deadline_missed:
        ++counters_.deadline_missed;
        level = pipeline::LogLevel::kWarn;
        break;
      case K::incompatible_qos:
        ++counters_.incompatible_qos;
        level = pipeline::LogLevel::kError;
        break;
      case K::sample_lost:
        ++counters_.samples_lost;
        level = pipeline::LogLevel::kWarn;
        break;
      case K::sample_rejected:
        ++counters_.samples_rejected;
        level = pipeline::LogLevel::kWarn;
        break;
      case K::liveliness_lost:
        ++counters_.liveliness_lost;
        level = pipeline::LogLevel::kWarn;
        break;
      default:
        break;
    }
  }
  log(level, "alignment node: " + e.message);
  // Deadline bits go through the worker: the Aligners belong to it.
  if (e.kind == K::deadline_missed) enqueue(DeadlineItem{imu, e.instance});
}

bool AlignmentNode::Impl::aligned_here(std::uint32_t id) const {
  if (!cfg_.installation.find(id)) return false;
  return cfg_.sensor_ids.empty() ||
         std::find(cfg_.sensor_ids.begin(), cfg_.sensor_ids.end(), id) != cfg_.sensor_ids.end();
}

AlignmentNode::Impl::Sensor* AlignmentNode::Impl::sensor(std::uint32_t id, core::TimeNs first_ns) {
  auto it = sensors_.find(id);
  if (it != sensors_.end()) return &it->second;
  if (!aligned_here(id)) return nullptr;
  Sensor s;
  new_aligner(id, s, first_ns, true);
  if (!s.aligner) return nullptr;
  return &sensors_.emplace(id, std::move(s)).first->second;
}

void AlignmentNode::Impl::new_aligner(std::uint32_t id, Sensor& s, core::TimeNs first_ns, bool may_resume) {
  s.aligner.reset();
  const config::StationSpec& station = cfg_.installation.station(id);
  std::optional<config::StationPrior> prior;
  std::optional<std::uint64_t> resumed_seq;
  if (may_resume && cfg_.resume) {
    // The newest earlier state of this sensor: given (state files) or seen on the network.
    const pipeline::AlignmentEstimate* best = nullptr;
    for (const auto* states : {&cfg_.resume_states, &network_states_}) {
      const auto it = states->find(id);
      if (it != states->end() && (!best || it->second.stamp_ns > best->stamp_ns)) best = &it->second;
    }
    if (best) {
      // In seconds: a state from the network may carry any stamp, and so may the first sample.
      const double age_s = std::fabs(core::ns_to_s(first_ns) - core::ns_to_s(best->stamp_ns));
      if (age_s <= cfg_.resume_max_age_s) {
        prior = config::resume_prior(*best, station);
        resumed_seq = best->seq;
      } else {
        log(pipeline::LogLevel::kInfo,
            fmt::format("alignment node: sensor {}: not resumed from the state at t = {:.3f} s: {:.1f} s of SIMU time "
                        "from the first sample (limit {:g} s; another flight?)",
                        id, core::ns_to_s(best->stamp_ns), age_s, cfg_.resume_max_age_s));
      }
    }
  }
  if (!prior) {
    const auto w = cfg_.warm_start.find(id);
    if (w != cfg_.warm_start.end()) prior = w->second;
  }
  try {
    pipeline::AlignerConfig c = config::aligner_config(cfg_.installation, id, prior ? &*prior : nullptr);
    s.aligner = std::make_unique<pipeline::Aligner>(c);
  } catch (const std::exception& e) {
    log(pipeline::LogLevel::kError, fmt::format("alignment node: sensor {}: bad configuration: {}", id, e.what()));
    s.aligner.reset();
    return;
  }
  s.aligner->set_estimate_callback([this, id](const pipeline::AlignmentEstimate& e) { publish(id, e); });
  s.aligner->set_log_callback([this](pipeline::LogLevel l, const std::string& m) { log(l, m); });
  for (const core::NavSample& n : nav_history_) s.aligner->push_nav(n);
  if (resumed_seq) {
    s.seq_base = std::max(s.seq_base, *resumed_seq + 1);
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++counters_.resumed;
    }
    log(pipeline::LogLevel::kWarn,
        fmt::format("alignment node: sensor {}: alignment resumed from {} (seq continues at {})", id, prior->origin,
                    s.seq_base));
  } else {
    log(pipeline::LogLevel::kInfo,
        fmt::format("alignment node: sensor {}: alignment started ({}, {} MINS solutions of history)", id,
                    prior ? "warm start from " + prior->origin : std::string("installation prior"),
                    nav_history_.size()));
  }
}

void AlignmentNode::Impl::handle(const StateItem& st) {
  if (st.publication == own_writer_) return;  // our own states
  if (cfg_.publish_states && aligned_here(st.e.sensor_id) && other_aligners_.insert(st.publication).second) {
    // Consumers would see every state of this sensor twice, from two filters.
    log(pipeline::LogLevel::kWarn,
        fmt::format("alignment node: another aligner ('{}', {}) publishes AlignmentState for sensor {} on '{}', "
                    "which this node ('{}') aligns and publishes too: give each aligner its own stations "
                    "(--sensor-id) or run one",
                    st.producer, writer_origin(st.publication), st.e.sensor_id, cfg_.topics.alignment, node_name_));
    std::lock_guard<std::mutex> lk(mutex_);
    ++counters_.other_aligners;
  }
  // find, not operator[]: a default state (t = 0, every sigma 0) kept for a sensor whose only
  // state is stamped before 0 would be resumed from and refused, and the sensor never aligned.
  const auto it = network_states_.find(st.e.sensor_id);
  if (it == network_states_.end())
    network_states_.emplace(st.e.sensor_id, st.e);
  else if (it->second.stamp_ns <= st.e.stamp_ns)
    it->second = st.e;
}

void AlignmentNode::Impl::handle(const NavItem& n) {
  if (!mins_source_) {
    mins_source_ = cfg_.mins_source_id ? *cfg_.mins_source_id : n.source_id;
    log(pipeline::LogLevel::kInfo,
        fmt::format("alignment node: following MINS source_id {} on '{}'", *mins_source_, cfg_.topics.nav));
  }
  if (n.source_id != *mins_source_) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++counters_.nav_other_source;
    }
    if (!other_source_logged_) {
      other_source_logged_ = true;
      log(pipeline::LogLevel::kWarn,
          fmt::format("alignment node: topic '{}': NavSolution from source_id {} ignored (following {})",
                      cfg_.topics.nav, n.source_id, *mins_source_));
    }
    return;
  }
  const bool restarted = mins_writer_ != fdds::InstanceHandle_t{} && n.publication != mins_writer_ && last_nav_ns_ &&
                         n.s.stamp_ns <= *last_nav_ns_;
  if (restarted) {
    // A new MINS writer whose time line starts again (a replay restarted without --start-at, a
    // MINS that lost its time base): followed from its new time line. What was aligned against
    // the old one cannot be matched against this one: the history goes, every sensor restarts.
    log(pipeline::LogLevel::kWarn,
        fmt::format("alignment node: topic '{}': the MINS (source_id {}) restarted with a new time line: {} after "
                    "{:.3f} s from the previous writer; following it from here, every sensor's alignment restarts",
                    cfg_.topics.nav, n.source_id, writer_origin(n.publication), core::ns_to_s(*last_nav_ns_)));
    nav_history_.clear();
    for (auto it = sensors_.begin(); it != sensors_.end();) {
      new_aligner(it->first, it->second, n.s.stamp_ns, false);
      it = it->second.aligner ? std::next(it) : sensors_.erase(it);
    }
    std::lock_guard<std::mutex> lk(mutex_);
    ++counters_.mins_restarts;
  }
  mins_writer_ = n.publication;
  if (!last_nav_ns_ || n.s.stamp_ns > *last_nav_ns_ || restarted) last_nav_ns_ = n.s.stamp_ns;
  // History for sensors that start later: only solutions the Aligner would accept, in order.
  const bool in_order = nav_history_.empty() || n.s.stamp_ns > nav_history_.back().stamp_ns;
  const bool finite = std::isfinite(n.s.lat_rad) && std::isfinite(n.s.lon_rad) && std::isfinite(n.s.h_m) &&
                      n.s.vel_n_mps.allFinite() && n.s.q_an.coeffs().allFinite() && n.s.omega_ia_a_radps.allFinite() &&
                      n.s.f_a_mps2.allFinite();
  if (in_order && finite) {
    nav_history_.push_back(n.s);
    // In seconds: the stamps of two solutions may be further apart than a TimeNs holds.
    while (!nav_history_.empty() &&
           core::ns_to_s(nav_history_.back().stamp_ns) - core::ns_to_s(nav_history_.front().stamp_ns) >
               cfg_.nav_history_s)
      nav_history_.pop_front();
  }
  for (auto& [id, s] : sensors_) s.aligner->push_nav(n.s);
  std::lock_guard<std::mutex> lk(mutex_);
  for (auto& [id, s] : sensors_) aligner_counters_[id] = s.aligner->counters();
}

bool AlignmentNode::Impl::writer_allowed(const ImuItem& m) {
  const auto key = std::make_pair(m.publication, m.sensor_id);
  auto it = writer_verdict_.find(key);
  if (it == writer_verdict_.end()) {
    const std::string want = cfg_.sensor_identity(m.sensor_id);
    const auto subject = participant_->remote_subject(m.publication);
    eprosima::fastrtps::rtps::GUID_t writer;
    eprosima::fastrtps::rtps::iHandle2GUID(writer, m.publication);
    if (!subject) {
      // Not authenticated (yet): refused, asked again with the next sample.
      {
        std::lock_guard<std::mutex> lk(mutex_);
        ++counters_.foreign_writer;
      }
      if (unverified_logged_.insert(key).second)
        log(pipeline::LogLevel::kWarn,
            fmt::format("alignment node: topic '{}': sensor {}: samples of writer {} refused: its participant is not "
                        "authenticated (only '{}' may publish this sensor)",
                        imu_topic(m.sensor_id), m.sensor_id, fmt::streamed(writer), want));
      return false;
    }
    const bool ok = subject_common_name(*subject) == want;
    it = writer_verdict_.emplace(key, ok).first;
    if (!ok)
      log(pipeline::LogLevel::kWarn,
          fmt::format("alignment node: topic '{}': sensor {}: samples of writer {} ({}) refused: only the writer "
                      "authenticated as '{}' may publish this sensor",
                      imu_topic(m.sensor_id), m.sensor_id, fmt::streamed(writer), *subject, want));
  }
  if (!it->second) {
    std::lock_guard<std::mutex> lk(mutex_);
    ++counters_.foreign_writer;
  }
  return it->second;
}

void AlignmentNode::Impl::handle(const ImuItem& m) {
  // DDS-Security: only the writer authenticated as this sensor's identity reaches its alignment.
  if (cfg_.sensor_identity && !writer_allowed(m)) return;
  // A sensor found unknown once stays unknown: the installation is not searched again for every sample.
  Sensor* s = unknown_logged_.count(m.sensor_id) ? nullptr : sensor(m.sensor_id, m.s.stamp_ns);
  if (s == nullptr) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++counters_.unknown_sensor;
    }
    // Logged once per id, outside the lock (the callback may call back into the node).
    if (unknown_logged_.insert(m.sensor_id).second) {
      log(pipeline::LogLevel::kWarn,
          fmt::format("alignment node: topic '{}': sensor_id {} is not aligned here; its samples are skipped",
                      imu_topic(m.sensor_id), m.sensor_id));
    }
    return;
  }
  if (s->publication != fdds::InstanceHandle_t{} && m.publication != s->publication &&
      m.arrival_ns - s->last_sample_ns < kWriterTakeoverNs && imu_matched(m.sensor_id, s->publication)) {
    // Two writers of one sensor_id (two `tadds simu` for one station, a misconfigured pylon): the
    // first keeps the station while it delivers; the other's samples are dropped, said once.
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++counters_.duplicate_writer;
    }
    if (s->duplicates_reported.insert(m.publication).second) {
      log(pipeline::LogLevel::kError,
          fmt::format("alignment node: sensor {}: a second writer publishes sensor_id {} on '{}': {} while {} "
                      "does; its samples are dropped (the first writer keeps the station until silent for {} s). "
                      "Two SIMU publishers with one --sensor-id?",
                      m.sensor_id, m.sensor_id, imu_topic(m.sensor_id), writer_origin(m.publication),
                      writer_origin(s->publication), kWriterTakeoverNs / 1'000'000'000));
    }
    return;
  }
  if (s->publication != fdds::InstanceHandle_t{} && m.publication != s->publication) {
    // A different DataWriter now publishes this sensor after the first fell silent (a restarted
    // SIMU): a new stream.
    s->seq_base = s->latest ? s->latest->seq + 1 : s->seq_base;
    log(pipeline::LogLevel::kWarn,
        fmt::format("alignment node: sensor {}: new publisher on '{}'; the alignment restarts", m.sensor_id,
                    imu_topic(m.sensor_id)));
    new_aligner(m.sensor_id, *s, m.s.stamp_ns, false);
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++counters_.publisher_restarts;
    }
    if (!s->aligner) {
      sensors_.erase(m.sensor_id);
      return;
    }
  }
  s->instance = m.instance;
  s->publication = m.publication;
  s->last_sample_ns = m.arrival_ns;
  if (node_deadline_ && std::isfinite(m.s.dt_s) && m.s.dt_s > 0.0) {
    s->last_arrival_ns = m.arrival_ns;
    s->limit_ns = static_cast<std::int64_t>(cfg_.imu_deadline_periods * m.s.dt_s * 1e9);
    s->silent = false;
    next_deadline_check_ns_ = std::min(next_deadline_check_ns_, s->last_arrival_ns + s->limit_ns);
  }
  if (s->deadline_pending) {
    s->deadline_pending = false;
    s->aligner->raise_health(pipeline::kHealthDeadlineMissed);
  }
  s->aligner->push_imu(m.s);
  std::lock_guard<std::mutex> lk(mutex_);
  aligner_counters_[m.sensor_id] = s->aligner->counters();
}

void AlignmentNode::Impl::handle(const DeadlineItem& d) {
  // Raised with the sensor's next sample: estimates advance with SIMU samples only, and a stream
  // that simply ended (its last sample is always followed by a missed deadline) is not degraded.
  for (auto& [id, s] : sensors_) {
    if (!d.imu || s.instance == d.instance) s.deadline_pending = true;
  }
}

void AlignmentNode::Impl::check_node_deadlines(std::int64_t now_ns) {
  // Like a reader's requested deadline, per sensor (instance), but reported once per silence.
  std::int64_t next = INT64_MAX;
  std::vector<std::pair<std::uint32_t, std::int64_t>> missed;  // sensor, silence [ns]
  for (auto& [id, s] : sensors_) {
    if (s.limit_ns <= 0 || s.silent) continue;
    const std::int64_t due = s.last_arrival_ns + s.limit_ns;
    if (now_ns >= due) {
      s.silent = true;
      s.deadline_pending = true;
      missed.emplace_back(id, now_ns - s.last_arrival_ns);
    } else {
      next = std::min(next, due);
    }
  }
  next_deadline_check_ns_ = next;
  if (missed.empty()) return;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    counters_.deadline_missed += missed.size();
  }
  for (const auto& [id, silence_ns] : missed) {
    log(pipeline::LogLevel::kWarn,
        fmt::format("alignment node: topic '{}': sensor {}: no sample for {:.1f} ms, over the deadline of {:g} "
                    "sample periods (supervised by the node: the reader profile has none)",
                    imu_topic(id), id, static_cast<double>(silence_ns) * 1e-6, cfg_.imu_deadline_periods));
  }
}

void AlignmentNode::Impl::handle(const FinishItem&) {
  for (auto& [id, s] : sensors_) s.aligner->finish();
  std::lock_guard<std::mutex> lk(mutex_);
  for (auto& [id, s] : sensors_) aligner_counters_[id] = s.aligner->counters();
}

void AlignmentNode::Impl::note_item_times(const Item& item) {
  const std::int64_t now = steady_ns();
  if (const auto* imu = std::get_if<ImuItem>(&item)) {
    current_ = {false, imu->arrival_ns, now};
    recent_imu_.push_back({imu->sensor_id, imu->s.stamp_ns, imu->arrival_ns, now});
    if (recent_imu_.size() > 1024) recent_imu_.pop_front();
  } else if (const auto* nav = std::get_if<NavItem>(&item)) {
    current_ = {true, nav->arrival_ns, now};
  } else {
    current_ = {false, 0, now};
  }
}

void AlignmentNode::Impl::stage_times(std::uint32_t id, const pipeline::AlignmentEstimate& e, std::int64_t start,
                                      std::int64_t done) const {
  StageTimes t;
  t.stamp_ns = e.stamp_ns;
  for (auto it = recent_imu_.rbegin(); it != recent_imu_.rend(); ++it) {
    if (it->sensor_id == id && it->stamp_ns == e.stamp_ns) {
      t.imu_taken_ns = it->taken_ns;
      t.imu_dequeued_ns = it->dequeued_ns;
      break;
    }
  }
  t.after_mins = current_.nav;
  t.trigger_taken_ns = current_.taken_ns;
  t.trigger_dequeued_ns = current_.dequeued_ns;
  t.write_start_ns = start;
  t.write_done_ns = done;
  cfg_.on_stage_times(id, t);
}

void AlignmentNode::Impl::publish(std::uint32_t id, const pipeline::AlignmentEstimate& e_in) {
  const std::int64_t start_ns = cfg_.on_stage_times ? steady_ns() : 0;
  pipeline::AlignmentEstimate e = e_in;
  auto it = sensors_.find(id);
  if (it != sensors_.end()) {
    e.seq += it->second.seq_base;
    it->second.latest = e;
  }
  bool ok = true;
  std::int64_t done_ns = 0;
  if (state_writer_) {
    tadds::AlignmentState m = to_msg(e);
    m.producer(node_name_);
    ok = state_writer_->write(m);
    if (cfg_.on_stage_times) done_ns = steady_ns();
  }
  {
    std::lock_guard<std::mutex> lk(mutex_);
    latest_[id] = e;
    if (state_writer_) ++(ok ? counters_.states_published : counters_.write_failures);
  }
  if (cfg_.on_stage_times && ok && state_writer_) stage_times(id, e, start_ns, done_ns);
  if (!ok) log(pipeline::LogLevel::kWarn, fmt::format("alignment node: sensor {}: AlignmentState write failed", id));
  if (cfg_.on_state) cfg_.on_state(e);
}

bool AlignmentNode::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  return !impl_->state_writer_ || impl_->state_writer_->wait_for_acknowledgments(timeout);
}

std::vector<std::uint32_t> AlignmentNode::sensors() const {
  std::lock_guard<std::mutex> lk(impl_->mutex_);
  std::vector<std::uint32_t> ids;
  for (const auto& [id, c] : impl_->aligner_counters_) ids.push_back(id);
  return ids;
}

std::optional<pipeline::AlignmentEstimate> AlignmentNode::latest(std::uint32_t sensor_id) const {
  std::lock_guard<std::mutex> lk(impl_->mutex_);
  auto it = impl_->latest_.find(sensor_id);
  if (it == impl_->latest_.end()) return std::nullopt;
  return it->second;
}

std::optional<pipeline::AlignerCounters> AlignmentNode::aligner_counters(std::uint32_t sensor_id) const {
  std::lock_guard<std::mutex> lk(impl_->mutex_);
  auto it = impl_->aligner_counters_.find(sensor_id);
  if (it == impl_->aligner_counters_.end()) return std::nullopt;
  return it->second;
}

AlignmentNodeCounters AlignmentNode::counters() const {
  std::lock_guard<std::mutex> lk(impl_->mutex_);
  return impl_->counters_;
}

std::int32_t AlignmentNode::imu_writers() const {
  std::int32_t n = impl_->imu_reader_ ? impl_->imu_reader_->matched() : 0;
  for (const auto& [id, r] : impl_->imu_streams_) n += r->matched();
  return n;
}
std::int32_t AlignmentNode::nav_writers() const {
  return impl_->nav_reader_ ? impl_->nav_reader_->matched() : 0;
}
std::string sensor_filter_expression(std::vector<std::uint32_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<std::string> terms;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    terms.push_back(j == i ? fmt::format("{}", ids[i]) : fmt::format("{}-{}", ids[i], ids[j]));
    i = j + 1;
  }
  return fmt::format("{}", fmt::join(terms, ","));
}

Participant& AlignmentNode::participant() {
  return *impl_->participant_;
}
bool AlignmentNode::publishers_gone() const {
  return impl_->any_sample_ && imu_writers() == 0 && nav_writers() == 0;
}

}  // namespace tadds::dds
