// tadds record: a flight recorder for a tadds network. Subscribes to the navigation, IMU and
// alignment topics and writes exactly the files the rest of the CLI reads: mins_nav.csv (the
// first NavSolution source; others as mins_nav_<source_id>.csv), simu_<id>_imu.csv per SIMU and
// align_<id>.csv per aligned sensor, so `tadds align --offline` and `tadds mins/simu --replay`
// work on a recorded flight. Every row is one write of a complete line (a killed recorder leaves
// complete rows); a sample that does not follow the last one of its file (in time; states: in
// seq) is counted and skipped, so every file stays readable. A summary per topic and key at the end: samples, gaps
// (sequence jumps), out of order, and the samples the readers report lost.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <variant>

#include "align_common.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "signals.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/state_csv.hpp"

namespace tadds::cli {

namespace {

struct RecordOptions {
  std::string out_dir = "recording";
  double duration_s = 0.0;
  bool exit_when_done = false;
  std::vector<std::string> topics = {"nav", "imu", "alignment"};
  DdsOptions dds;
};

/// One output file and what went into it.
struct Track {
  std::unique_ptr<io::CsvAppender> file;
  std::uint64_t samples = 0, gaps = 0, out_of_order = 0;
  core::TimeNs first_ns = 0, last_ns = 0;
  std::uint64_t last_seq = 0;
  bool any = false;

  /// True if the sample (stamp, seq) may follow the last one written: a later stamp (navigation and
  /// IMU files must increase in time), or for states a later seq (a health change may republish a
  /// stamp). Counts gaps in seq.
  bool accept(core::TimeNs t, std::uint64_t seq, bool by_seq = false) {
    if (any && (by_seq ? seq <= last_seq : t <= last_ns)) {
      ++out_of_order;
      return false;
    }
    if (any && seq != last_seq + 1) ++gaps;
    if (!any) first_ns = t;
    any = true;
    last_ns = t;
    last_seq = seq;
    ++samples;
    return true;
  }
};

class Recorder {
 public:
  explicit Recorder(const RecordOptions& o) : o_(o), dir_(o.out_dir) {}

  struct Nav {
    core::NavSample s;
    std::uint32_t source;
  };
  struct Imu {
    core::ImuIncrement s;
    std::uint32_t sensor;
  };
  struct State {
    pipeline::AlignmentEstimate e;
  };
  using Item = std::variant<Nav, Imu, State>;

  void push(Item it) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      q_.push_back(std::move(it));
    }
    cv_.notify_one();
  }

  /// The writer loop (one thread: files need no lock).
  void run() {
    std::unique_lock<std::mutex> lk(mu_);
    for (;;) {
      cv_.wait(lk, [&] { return stop_ || !q_.empty(); });
      if (q_.empty() && stop_) return;
      Item it = std::move(q_.front());
      q_.pop_front();
      lk.unlock();
      try {
        std::visit([this](const auto& x) { write(x); }, it);
      } catch (const Error& e) {
        if (failure_.empty()) failure_ = e.what();
      }
      lk.lock();
    }
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stop_ = true;
    }
    cv_.notify_all();
  }

  void lost(const std::string& topic, std::int32_t total) {
    std::lock_guard<std::mutex> lk(mu_);
    lost_[topic] = static_cast<std::uint64_t>(total);
  }

  const std::string& failure() const { return failure_; }

  std::string summary() const {
    std::string s = fmt::format("{:<28} {:>9} {:>10} {:>10} {:>6} {:>8}\n", "file", "samples", "first [s]", "last [s]",
                                "gaps", "skipped");
    const auto line = [&](const std::string& name, const Track& t) {
      s += fmt::format("{:<28} {:>9} {:>10.3f} {:>10.3f} {:>6} {:>8}\n", name, t.samples, core::ns_to_s(t.first_ns),
                       core::ns_to_s(t.last_ns), t.gaps, t.out_of_order);
    };
    for (const auto& [src, t] : nav_) line(nav_name(src), t);
    for (const auto& [id, t] : imu_) line(fmt::format("simu_{}_imu.csv", id), t);
    for (const auto& [id, t] : state_) line(fmt::format("align_{}.csv", id), t);
    for (const auto& [topic, n] : lost_)
      s += fmt::format("topic '{}': {} samples reported lost by the reader\n", topic, n);
    return s;
  }

  std::uint64_t total() const {
    std::uint64_t n = 0;
    for (const auto* m : {&nav_, &imu_, &state_})
      for (const auto& [k, t] : *m) n += t.samples;
    return n;
  }

 private:
  std::string nav_name(std::uint32_t source) const {
    return source == first_source_ ? std::string("mins_nav.csv") : fmt::format("mins_nav_{}.csv", source);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> comments(const std::string& what) const {
    return {fmt::format("tadds record: {} from domain {}", what, o_.dds.domain)};
  }

  void write(const Nav& n) {
    if (nav_.empty()) first_source_ = n.source;
    Track& t = nav_[n.source];
    if (!t.accept(n.s.stamp_ns, n.s.seq)) return;
    if (!t.file)
      t.file = std::make_unique<io::CsvAppender>(
          path(nav_name(n.source)), io::nav_csv_columns(),
          comments(fmt::format("MINS NavSolution source_id {} on '{}'", n.source, o_.dds.topics.nav)));
    io::nav_csv_row(n.s, row_);
    t.file->row(row_);
  }
  void write(const Imu& m) {
    Track& t = imu_[m.sensor];
    if (!t.accept(m.s.stamp_ns, m.s.seq)) return;
    if (!t.file)
      t.file = std::make_unique<io::CsvAppender>(
          path(fmt::format("simu_{}_imu.csv", m.sensor)), io::imu_csv_columns(),
          comments(fmt::format("SIMU ImuSample sensor_id {} on '{}'", m.sensor, o_.dds.topics.imu)));
    io::imu_csv_row(m.s, row_);
    t.file->row(row_);
  }
  void write(const State& st) {
    Track& t = state_[st.e.sensor_id];
    if (!t.accept(st.e.stamp_ns, st.e.seq, true)) return;
    if (!t.file)
      t.file = std::make_unique<io::CsvAppender>(
          path(fmt::format("align_{}.csv", st.e.sensor_id)), io::state_csv_columns(),
          comments(fmt::format("AlignmentState sensor_id {} on '{}'", st.e.sensor_id, o_.dds.topics.alignment)));
    io::state_csv_row(st.e, row_);
    t.file->row(row_);
  }

  const RecordOptions& o_;
  std::filesystem::path dir_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> q_;
  bool stop_ = false;
  std::map<std::string, std::uint64_t> lost_;
  // writer thread
  std::map<std::uint32_t, Track> nav_, imu_, state_;
  std::uint32_t first_source_ = 0;
  std::vector<double> row_;
  std::string failure_;
};

int run_record(const RecordOptions& o) {
  for (const std::string& t : o.topics)
    if (t != "nav" && t != "imu" && t != "alignment")
      throw CLI::ValidationError("--topics", "'" + t + "' is not one of nav, imu, alignment");
  std::filesystem::create_directories(o.out_dir);
  for (const auto& f : std::filesystem::directory_iterator(o.out_dir)) {
    if (f.path().extension() == ".csv")
      throw Error(fmt::format("{}: holds recorded files already ({}); record into an empty directory", o.out_dir,
                              f.path().filename().string()));
  }
  const auto has = [&](const char* t) { return std::find(o.topics.begin(), o.topics.end(), t) != o.topics.end(); };

  Recorder rec(o);
  std::thread writer([&] { rec.run(); });
  std::atomic<bool> any{false};
  ScopedStopSignals signals;
  const auto qos = load_qos(o.dds);
  const char* why = "stopped by signal";
  {
    dds::Participant part(qos, o.dds.profiles.participant, o.dds.domain);
    const auto on_event = [&](const dds::EndpointEvent& e) {
      if (e.kind == dds::EndpointEvent::Kind::sample_lost) rec.lost(e.topic, e.count);
      if (e.kind == dds::EndpointEvent::Kind::incompatible_qos || e.kind == dds::EndpointEvent::Kind::sample_lost)
        spdlog::warn("record: {}", e.message);
    };
    std::unique_ptr<dds::Reader<tadds::NavSolution>> nav;
    std::unique_ptr<dds::Reader<tadds::ImuSample>> imu;
    std::unique_ptr<dds::Reader<tadds::AlignmentState>> states;
    if (has("nav"))
      nav = std::make_unique<dds::Reader<tadds::NavSolution>>(
          part, o.dds.topics.nav, o.dds.profiles.nav_reader,
          [&](const tadds::NavSolution& m, const dds::fdds::SampleInfo&) {
            any = true;
            rec.push(Recorder::Nav{dds::from_msg(m), m.source_id()});
          },
          on_event);
    if (has("imu"))
      imu = std::make_unique<dds::Reader<tadds::ImuSample>>(
          part, o.dds.topics.imu, o.dds.profiles.imu_reader,
          [&](const tadds::ImuSample& m, const dds::fdds::SampleInfo&) {
            any = true;
            rec.push(Recorder::Imu{dds::from_msg(m), m.sensor_id()});
          },
          on_event);
    if (has("alignment"))
      states = std::make_unique<dds::Reader<tadds::AlignmentState>>(
          part, o.dds.topics.alignment, o.dds.profiles.alignment_reader,
          [&](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) {
            any = true;
            rec.push(Recorder::State{dds::from_msg(m)});
          },
          on_event);
    spdlog::info("record: domain {}, topics {} -> {}", o.dds.domain, fmt::join(o.topics, ","), o.out_dir);
    const auto writers = [&] {
      return (nav ? nav->matched() : 0) + (imu ? imu->matched() : 0) + (states ? states->matched() : 0);
    };
    const auto t0 = std::chrono::steady_clock::now();
    while (!stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (o.duration_s > 0.0 && std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(o.duration_s)) {
        why = "duration reached";
        break;
      }
      if (o.exit_when_done && any && writers() == 0) {
        why = "publishers done";
        break;
      }
    }
    // Readers go first (no new samples), then the queue is drained.
    states.reset();
    imu.reset();
    nav.reset();
  }
  rec.stop();
  writer.join();
  std::cout << fmt::format("tadds record: {}; {} samples in {}\n", why, rec.total(), o.out_dir) << rec.summary();
  if (!rec.failure().empty()) {
    std::cerr << "tadds record: " << rec.failure() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void register_record(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RecordOptions>();
  auto* sub = app.add_subcommand("record",
                                 "Record the tadds topics into the files the CLI reads (mins_nav.csv, "
                                 "simu_<id>_imu.csv, align_<id>.csv)");
  sub->add_option("--out", o->out_dir, "Output directory (new or without recorded files)")->capture_default_str();
  sub->add_option("--duration", o->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_flag("--exit-when-done", o->exit_when_done, "Stop once every writer has gone (after data came)");
  sub->add_option("--topics", o->topics, "Which topics: nav, imu, alignment")->delimiter(',')->capture_default_str();
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-nav-reader", o->dds.profiles.nav_reader, "NavSolution reader");
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "ImuSample reader");
  add_profile_option(*sub, "--qos-alignment-reader", o->dds.profiles.alignment_reader, "AlignmentState reader");
  sub->callback([o, &ctx] { ctx.exit_code = run_record(*o); });
}

}  // namespace tadds::cli
