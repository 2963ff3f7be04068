// tadds align (live): the DDS alignment participant. A dds::AlignmentNode with one Aligner per
// SIMU sensor_id of the scenario (all stations, or those given with --sensor-id), publishing
// AlignmentState per sensor; optional CSV per sensor (the columns of --offline), a progress line
// every few seconds, a summary per sensor at the end. Stops on Ctrl-C / SIGTERM, after
// --duration, or with --exit-when-done once the publishers have gone; it always finishes the
// alignments first (flush, final state published).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "align_common.hpp"
#include "dds_security.hpp"
#include "scenario_source.hpp"
#include "signals.hpp"
#include "tadds/core/units.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/participant.hpp"

namespace tadds::cli {

int run_align_live(const AlignOptions& o) {
  const sim::Scenario sc = o.scenario_path.empty() ? sim::default_scenario() : sim::load_scenario(o.scenario_path);
  std::set<std::uint32_t> selected;
  for (std::uint32_t id : o.sensor_ids) {
    station_of(sc, id);  // throws naming the scenario for an unknown id
    selected.insert(id);
  }
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);

  std::map<std::uint32_t, std::unique_ptr<io::CsvWriter>> csv;  // worker thread only
  dds::AlignmentNodeConfig cfg;
  cfg.topics = o.dds.topics;
  cfg.profiles = o.dds.profiles;
  cfg.mins_source_id = o.mins_source_id;
  cfg.imu_deadline_periods = o.imu_deadline_periods;
  cfg.config_for = [&](std::uint32_t id) -> std::optional<pipeline::AlignerConfig> {
    if (!selected.empty() && selected.count(id) == 0) return std::nullopt;
    std::size_t st = 0;
    try {
      st = station_of(sc, id);
    } catch (const std::exception&) {
      return std::nullopt;  // not a station of this scenario: the node counts and logs it
    }
    return aligner_config(o, sc, st);
  };
  cfg.on_state = [&](const pipeline::AlignmentEstimate& e) {
    if (o.out_dir.empty()) return;
    auto& w = csv[e.sensor_id];
    if (!w) {
      const std::string path = (std::filesystem::path(o.out_dir) / fmt::format("align_{}.csv", e.sensor_id)).string();
      w = std::make_unique<io::CsvWriter>(
          path, state_columns(),
          std::vector<std::string>{
              fmt::format("tadds align (live over DDS): variant {}, sensor_id {}, topics '{}' '{}'", o.variant,
                          e.sensor_id, o.dds.topics.nav, o.dds.topics.imu),
              fmt::format("scenario {}; frames and conventions: idl/AlignmentState.idl", sc.source)});
    }
    write_row(*w, e);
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
  spdlog::info("align: domain {}, '{}' + '{}' -> '{}' (profiles {}, {}, {}), variant {}, sensors {}", o.dds.domain,
               o.dds.topics.nav, o.dds.topics.imu, o.dds.topics.alignment, o.dds.profiles.nav_reader,
               o.dds.profiles.imu_reader, o.dds.profiles.alignment_writer, o.variant,
               selected.empty() ? std::string("all of the scenario") : fmt::format("{}", fmt::join(selected, ",")));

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
      "source {}, publisher restarts {}, deadline missed {}, incompatible QoS {}, samples lost {}\n",
      why, o.out_dir.empty() ? "no files" : "state files in " + o.out_dir, c.imu_received, c.nav_received,
      c.states_published, c.unknown_sensor, c.nav_other_source, c.publisher_restarts, c.deadline_missed,
      c.incompatible_qos, c.samples_lost);
  if (part.secure()) {
    const auto s = part.security_counters();
    std::cout << fmt::format(
        "tadds align: DDS-Security: {} participants authenticated, {} refused, {} endpoints denied by access "
        "control, {} IMU samples from a writer not authenticated as their sensor refused\n",
        s.authenticated, s.authentication_failures, s.access_denied, c.foreign_writer);
  }
  bool any = false;
  for (std::uint32_t id : node.sensors()) {
    const auto e = node.latest(id);
    if (!e) continue;
    any = true;
    std::cout << fmt::format("sensor {}:\n", id) << summary_text(*e, o.variant);
  }
  if (!any) {
    std::cerr << "tadds align: no alignment estimate (no SIMU data covered by MINS data arrived)\n";
    return 1;
  }
  return 0;
}

}  // namespace tadds::cli
