// tadds align (live): the DDS alignment participant. A dds::AlignmentNode with one Aligner per
// SIMU station of the installation (all stations, or those given with --sensor-id), publishing
// AlignmentState per sensor; optional CSV per sensor in --out-dir (the columns of --offline,
// appended to by a restarted aligner, which resumes from their last rows), a progress line every
// few seconds, a summary per sensor and calibration.yaml at the end. Stops on Ctrl-C / SIGTERM,
// after --duration, or with --exit-when-done once the publishers have gone; it always finishes
// the alignments first (flush, final state published).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "align_common.hpp"
#include "dds_security.hpp"
#include "signals.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/units.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/io/state_csv.hpp"

namespace tadds::cli {

namespace {

/// The live alignment: the node's configuration (installation, warm start, resume from the state
/// files), the state files, the wait for the end, the report and the calibration.
class AlignLive {
 public:
  explicit AlignLive(const AlignOptions& o) : o_(o), inst_(installation_of(o)) {}

  int operator()() {
    if (!o_.out_dir.empty()) std::filesystem::create_directories(o_.out_dir);
    configure();
    ScopedStopSignals signals;
    DdsOptions dopt = o_.dds;
    const auto qos = load_role_profiles(dopt, "align");
    cfg_.profiles.participant = dopt.profiles.participant;
    dds::Participant part(qos, dopt.profiles.participant, dopt.domain, log_security_events("align"));
    if (part.secure()) {
      // Permissions grant the IMU topic, not a sensor_id: sensor N only from the writer of simu-N.
      cfg_.sensor_identity = [](std::uint32_t id) { return fmt::format("simu-{}", id); };
      spdlog::info("align: sensor N is accepted only from a writer authenticated as simu-N (DDS-Security)");
    }
    dds::AlignmentNode node(part, cfg_);
    spdlog::info("align: {}", qos.discovery_text(dopt.profiles.participant));
    hint_ = no_match_hint(qos, dopt, dopt.profiles.participant);
    spdlog::info("align: domain {}, '{}' + '{}' -> '{}' (profiles {}, {}, {}), installation {}, sensors {}",
                 o_.dds.domain, o_.dds.topics.nav, o_.dds.topics.imu, o_.dds.topics.alignment,
                 o_.dds.profiles.nav_reader, o_.dds.profiles.imu_reader, o_.dds.profiles.alignment_writer, inst_.source,
                 fmt::join(o_.sensor_ids.empty() ? inst_.sensor_ids() : o_.sensor_ids, ","));
    const char* why = run_until_done(node);
    node.finish();
    if (!node.wait_for_acknowledgments(std::chrono::seconds(2)))
      spdlog::warn("align: not every AlignmentState reader acknowledged the final states within 2 s");
    for (auto& [id, w] : csv_) w->close();
    if (!o_.stage_times_path.empty()) {
      core::write_file_atomic(o_.stage_times_path, std::string(dds::kStageTimesCsvHeader) + "\n" + stage_rows_,
                              "stage times");
    }
    return report(node, part, why);
  }

 private:
  std::string hint_;  ///< what to check when nothing matches (no_match_hint)
  bool warned_silent_ = false;

  std::string state_path(std::uint32_t id) const {
    return (std::filesystem::path(o_.out_dir) / fmt::format("align_{}.csv", id)).string();
  }

  void configure() {
    cfg_.topics = o_.dds.topics;
    cfg_.profiles = o_.dds.profiles;
    cfg_.installation = inst_;
    cfg_.sensor_ids = o_.sensor_ids;
    cfg_.sensor_content_filter = o_.sensor_content_filter;
    cfg_.mins_source_id = o_.mins_source_id;
    cfg_.imu_deadline_periods = o_.imu_deadline_periods;
    cfg_.warm_start = warm_start_of(o_, inst_);
    cfg_.resume = o_.resume;
    cfg_.resume_max_age_s = o_.resume_max_age_s;
    cfg_.node_name = o_.node_name;
    // A restarted aligner resumes from the last complete row of its own state files.
    if (o_.resume && !o_.out_dir.empty()) {
      for (std::uint32_t id : inst_.sensor_ids()) {
        const std::string path = state_path(id);
        if (!std::filesystem::exists(path)) continue;
        io::StateCsvReader r(path, id);
        std::optional<pipeline::AlignmentEstimate> last;
        while (auto e = r.next()) last = e;  // a torn last line is warned about and skipped
        if (last) cfg_.resume_states.emplace(id, *last);
      }
    }
    cfg_.on_state = [this](const pipeline::AlignmentEstimate& e) { on_state(e); };
    cfg_.on_log = log_to_spdlog;
    if (!o_.stage_times_path.empty()) {
      cfg_.on_stage_times = [this](std::uint32_t id, const dds::StageTimes& t) {
        stage_rows_ += dds::stage_times_csv_row(id, t) + "\n";
      };
    }
  }

  /// Worker thread of the node. A file that cannot be written is reported once (the alignment and
  /// its publication go on).
  void on_state(const pipeline::AlignmentEstimate& e) {
    first_ns_.emplace(e.sensor_id, e.stamp_ns);
    if (o_.out_dir.empty() || failed_.count(e.sensor_id)) return;
    try {
      write_state(e);
    } catch (const std::exception& x) {
      failed_.insert(e.sensor_id);
      spdlog::error("align: sensor {}: the state file is not written any more: {}", e.sensor_id, x.what());
    }
  }

  void write_state(const pipeline::AlignmentEstimate& e) {
    auto& w = csv_[e.sensor_id];
    if (!w) {
      // Continue the file only where this alignment continues it (resumed: seq follows its last
      // row); otherwise the old file is kept under another name, never mixed with a new alignment.
      const std::string path = state_path(e.sensor_id);
      const auto r = cfg_.resume_states.find(e.sensor_id);
      const bool continues = r != cfg_.resume_states.end() && e.seq == r->second.seq + 1;
      if (!continues && std::filesystem::exists(path)) {
        const std::time_t now = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
        const std::string old =
            (std::filesystem::path(o_.out_dir) / fmt::format("align_{}.{}.csv", e.sensor_id, stamp)).string();
        std::filesystem::rename(path, old);
        spdlog::info("align: {} belongs to an earlier alignment; kept as {}", path, old);
      }
      w = std::make_unique<io::CsvAppender>(
          path, io::state_csv_columns(),
          std::vector<std::string>{
              fmt::format("tadds align (live over DDS): sensor_id {}, topics '{}' '{}'", e.sensor_id, o_.dds.topics.nav,
                          o_.dds.topics.imu),
              fmt::format("installation {}; frames and conventions: idl/AlignmentState.idl", inst_.source)});
    }
    io::state_csv_row(e, row_);
    w->row(row_);
  }

  /// Until Ctrl-C / SIGTERM, --duration, or --exit-when-done; a progress line every 2 s. Returns why.
  const char* run_until_done(dds::AlignmentNode& node) {
    const auto t0 = std::chrono::steady_clock::now();
    auto next_report = t0 + std::chrono::seconds(2);
    while (!stop_requested()) {
      // The stop flag is set by a signal handler, which cannot notify: it is looked at every 50 ms.
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = std::chrono::steady_clock::now();
      if (o_.duration_s > 0.0 && now - t0 >= std::chrono::duration<double>(o_.duration_s)) return "duration reached";
      if (o_.exit_when_done && node.publishers_gone()) return "publishers done";
      if (!warned_silent_ && now - t0 >= std::chrono::seconds(10)) {
        const auto c = node.counters();
        if (c.imu_received == 0 && c.nav_received == 0) {
          warned_silent_ = true;
          spdlog::warn("align: no MINS or SIMU sample in 10 s: no publisher has matched; {}", hint_);
        }
      }
      if (now >= next_report) {
        next_report = now + std::chrono::seconds(2);
        for (std::uint32_t id : node.sensors()) {
          const auto e = node.latest(id);
          if (!e) continue;
          spdlog::info("align: sensor {} t={:.1f} s zeta sigma [arcmin] {:.2f} {:.2f} {:.2f} health {}", id,
                       core::ns_to_s(e->stamp_ns), units::to_arcmin(e->zeta_sigma_rad.x()),
                       units::to_arcmin(e->zeta_sigma_rad.y()), units::to_arcmin(e->zeta_sigma_rad.z()),
                       health_text(e->health));
        }
      }
    }
    return "stopped by signal";
  }

  int report(const dds::AlignmentNode& node, dds::Participant& part, const char* why) {
    const auto c = node.counters();
    std::cout << fmt::format(
        "tadds align: {} ({}), {} IMU and {} MINS samples taken, {} states published; unknown sensor {}, other MINS "
        "source {}, publisher restarts {}, duplicate-writer samples dropped {}, MINS restarts {}, other aligners {}, "
        "resumed {}, deadline missed {}, "
        "incompatible QoS {}, samples lost {}\n",
        why, o_.out_dir.empty() ? "no files" : "state files in " + o_.out_dir, c.imu_received, c.nav_received,
        c.states_published, c.unknown_sensor, c.nav_other_source, c.publisher_restarts, c.duplicate_writer,
        c.mins_restarts, c.other_aligners, c.resumed, c.deadline_missed, c.incompatible_qos, c.samples_lost);
    if (part.secure()) {
      const auto s = part.security_counters();
      std::cout << fmt::format(
          "tadds align: DDS-Security: {} participants authenticated, {} refused, {} endpoints denied by access "
          "control, {} IMU samples from a writer not authenticated as their sensor refused\n",
          s.authenticated, s.authentication_failures, s.access_denied, c.foreign_writer);
    }
    std::map<std::uint32_t, pipeline::AlignmentEstimate> finals;
    std::map<std::uint32_t, double> aligned_s;
    for (std::uint32_t id : node.sensors()) {
      const auto e = node.latest(id);
      if (!e) continue;
      finals.emplace(id, *e);
      const auto f = first_ns_.find(id);
      aligned_s[id] = f == first_ns_.end() ? 0.0 : core::ns_to_s(e->stamp_ns - f->second);
      std::cout << fmt::format("sensor {}:\n", id) << summary_text(*e, inst_.station(id).filter.model);
    }
    if (finals.empty()) {
      std::cerr << "tadds align: no alignment estimate (no SIMU data covered by MINS data arrived)\n";
      return 1;
    }
    write_calibration_file(calibration_path_of(o_), inst_, finals, aligned_s);
    return 0;
  }

  const AlignOptions& o_;
  const config::Installation inst_;
  dds::AlignmentNodeConfig cfg_;
  // worker thread only (the node's on_state)
  std::map<std::uint32_t, std::unique_ptr<io::CsvAppender>> csv_;
  std::map<std::uint32_t, core::TimeNs> first_ns_;
  std::vector<double> row_;
  std::set<std::uint32_t> failed_;
  std::string stage_rows_;  // --stage-times, written at the end
};

}  // namespace

int run_align_live(const AlignOptions& o) {
  return AlignLive(o)();
}

}  // namespace tadds::cli
