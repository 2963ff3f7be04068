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
#include "tadds/core/units.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/io/state_csv.hpp"

namespace tadds::cli {

int run_align_live(const AlignOptions& o) {
  const config::Installation inst = installation_of(o);
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  const auto state_path = [&](std::uint32_t id) {
    return (std::filesystem::path(o.out_dir) / fmt::format("align_{}.csv", id)).string();
  };

  dds::AlignmentNodeConfig cfg;
  cfg.topics = o.dds.topics;
  cfg.profiles = o.dds.profiles;
  cfg.installation = inst;
  cfg.sensor_ids = o.sensor_ids;
  cfg.mins_source_id = o.mins_source_id;
  cfg.imu_deadline_periods = o.imu_deadline_periods;
  cfg.warm_start = warm_start_of(o, inst);
  cfg.resume = o.resume;
  cfg.resume_max_age_s = o.resume_max_age_s;
  // A restarted aligner resumes from the last complete row of its own state files.
  if (o.resume && !o.out_dir.empty()) {
    for (std::uint32_t id : inst.sensor_ids()) {
      const std::string path = state_path(id);
      if (!std::filesystem::exists(path)) continue;
      io::StateCsvReader r(path, id);
      std::optional<pipeline::AlignmentEstimate> last;
      while (auto e = r.next()) last = e;
      if (r.torn_final_line()) spdlog::warn("align: {}: the last line is incomplete (a killed writer); ignored", path);
      if (last) cfg.resume_states.emplace(id, *last);
    }
  }

  std::map<std::uint32_t, std::unique_ptr<io::CsvAppender>> csv;  // worker thread only
  std::map<std::uint32_t, core::TimeNs> first_ns;                 // worker thread only
  std::vector<double> row;                                        // worker thread only
  cfg.on_state = [&](const pipeline::AlignmentEstimate& e) {
    first_ns.emplace(e.sensor_id, e.stamp_ns);
    if (o.out_dir.empty()) return;
    auto& w = csv[e.sensor_id];
    if (!w) {
      // Continue the file only where this alignment continues it (resumed: seq follows its last
      // row); otherwise the old file is kept under another name, never mixed with a new alignment.
      const std::string path = state_path(e.sensor_id);
      const auto r = cfg.resume_states.find(e.sensor_id);
      const bool continues = r != cfg.resume_states.end() && e.seq == r->second.seq + 1;
      if (!continues && std::filesystem::exists(path)) {
        const std::time_t now = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
        const std::string old =
            (std::filesystem::path(o.out_dir) / fmt::format("align_{}.{}.csv", e.sensor_id, stamp)).string();
        std::filesystem::rename(path, old);
        spdlog::info("align: {} belongs to an earlier alignment; kept as {}", path, old);
      }
      w = std::make_unique<io::CsvAppender>(
          path, io::state_csv_columns(),
          std::vector<std::string>{
              fmt::format("tadds align (live over DDS): sensor_id {}, topics '{}' '{}'", e.sensor_id, o.dds.topics.nav,
                          o.dds.topics.imu),
              fmt::format("installation {}; frames and conventions: idl/AlignmentState.idl", inst.source)});
    }
    io::state_csv_row(e, row);
    w->row(row);
  };
  cfg.on_log = log_to_spdlog;

  ScopedStopSignals signals;
  DdsOptions dopt = o.dds;
  const auto qos = load_role_profiles(dopt, "align");
  cfg.profiles.participant = dopt.profiles.participant;
  dds::Participant part(qos, dopt.profiles.participant, dopt.domain, log_security_events("align"));
  if (part.secure()) {
    // Permissions grant the IMU topic, not a sensor_id: sensor N only from the writer of simu-N.
    cfg.sensor_identity = [](std::uint32_t id) { return fmt::format("simu-{}", id); };
    spdlog::info("align: sensor N is accepted only from a writer authenticated as simu-N (DDS-Security)");
  }
  dds::AlignmentNode node(part, cfg);
  spdlog::info("align: domain {}, '{}' + '{}' -> '{}' (profiles {}, {}, {}), installation {}, sensors {}", o.dds.domain,
               o.dds.topics.nav, o.dds.topics.imu, o.dds.topics.alignment, o.dds.profiles.nav_reader,
               o.dds.profiles.imu_reader, o.dds.profiles.alignment_writer, inst.source,
               fmt::join(o.sensor_ids.empty() ? inst.sensor_ids() : o.sensor_ids, ","));

  const auto t0 = std::chrono::steady_clock::now();
  auto next_report = t0 + std::chrono::seconds(2);
  const char* why = "stopped by signal";
  while (!stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = std::chrono::steady_clock::now();
    if (o.duration_s > 0.0 && now - t0 >= std::chrono::duration<double>(o.duration_s)) {
      why = "duration reached";
      break;
    }
    if (o.exit_when_done && node.publishers_gone()) {
      why = "publishers done";
      break;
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
  node.finish();
  if (!node.wait_for_acknowledgments(std::chrono::seconds(2)))
    spdlog::warn("align: not every AlignmentState reader acknowledged the final states within 2 s");
  for (auto& [id, w] : csv) w->close();
  const auto c = node.counters();
  std::cout << fmt::format(
      "tadds align: {} ({}), {} IMU and {} MINS samples taken, {} states published; unknown sensor {}, other MINS "
      "source {}, publisher restarts {}, resumed {}, deadline missed {}, incompatible QoS {}, samples lost {}\n",
      why, o.out_dir.empty() ? "no files" : "state files in " + o.out_dir, c.imu_received, c.nav_received,
      c.states_published, c.unknown_sensor, c.nav_other_source, c.publisher_restarts, c.resumed, c.deadline_missed,
      c.incompatible_qos, c.samples_lost);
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
    const auto f = first_ns.find(id);
    aligned_s[id] = f == first_ns.end() ? 0.0 : core::ns_to_s(e->stamp_ns - f->second);
    std::cout << fmt::format("sensor {}:\n", id) << summary_text(*e, inst.station(id).filter.model);
  }
  if (finals.empty()) {
    std::cerr << "tadds align: no alignment estimate (no SIMU data covered by MINS data arrived)\n";
    return 1;
  }
  write_calibration_file(calibration_path_of(o), inst, finals, aligned_s);
  return 0;
}

}  // namespace tadds::cli
