// tadds align: transfer alignment of SIMUs to the MINS.
//   live (default): the DDS alignment participant (dds::AlignmentNode, cmd_align_live.cpp): one
//   Aligner per SIMU sensor_id, AlignmentState published per sensor.
//   --offline: from a MINS navigation file and a SIMU IMU file (io/nav_csv.hpp, io/imu_csv.hpp),
//   merged by time stamp into pipeline::Aligner — the same code path the live mode drives.
// What the filter knows comes from the installation file (--installation; or the installation a
// --scenario refers to, for simulated data): config::aligner_config turns each station into the
// filter's tuning (docs/installation.md). At the end the estimates are written as calibration.yaml,
// which --warm-start takes back.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "align_common.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "scenario_source.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/state_csv.hpp"
#include "tadds/pipeline/aligner.hpp"

namespace tadds::cli {

namespace {

/// Reads one file row by row; a bad row is skipped with a warning (or rethrown with --strict).
template <class Reader, class Sample>
std::optional<Sample> next_row(Reader& r, bool strict, std::size_t& skipped) {
  for (;;) {
    try {
      return r.next();
    } catch (const ReadError&) {
      throw;  // the file cannot be read any further: reading again would fail again
    } catch (const Error& e) {
      if (strict) throw;
      ++skipped;
      spdlog::warn("skipped: {}", e.what());
    }
  }
}

int run_offline(const AlignOptions& o) {
  const config::Installation inst = installation_of(o);
  const std::uint32_t sensor_id = o.sensor_ids.empty() ? inst.stations.front().sensor_id : o.sensor_ids.front();
  const config::StationSpec& station = inst.station(sensor_id);
  const auto warm = warm_start_of(o, inst);
  const auto prior = warm.find(sensor_id);
  const pipeline::AlignerConfig cfg =
      config::aligner_config(inst, sensor_id, prior == warm.end() ? nullptr : &prior->second);
  if (prior != warm.end()) spdlog::info("sensor {}: warm start from {}", sensor_id, prior->second.origin);

  pipeline::Aligner aligner(cfg);
  io::NavCsvReader nav(o.mins_path);  // the inputs first: an output that is one of them is refused at once
  io::ImuCsvReader imu(o.simu_path);
  std::vector<std::string> comments = {
      fmt::format("tadds align --offline: model {}, MINS {}, SIMU {}", station.filter.model, o.mins_path, o.simu_path),
      fmt::format("installation {} station {} (sensor_id {}); frames and conventions: idl/AlignmentState.idl",
                  inst.source, station.name, sensor_id)};
  if (station.filter.vibration_states != config::VibrationStates::kOff &&
      station.filter.vibration_source == config::VibrationSource::kSensor)
    comments.push_back(fmt::format(
        "filter.vibration_states {}, vibration_source sensor: the tracked resonance of the SIMU's outputs is "
        "taken out of its attitude and counted in phi's sigma; zeta is the static mounting",
        config::to_string(station.filter.vibration_states)));
  else if (station.filter.vibration_states != config::VibrationStates::kOff)
    comments.push_back(fmt::format(
        "filter.vibration_states {}: zeta_flex is the vibration angle, zeta the instantaneous mounting (score it "
        "with tadds evaluate --zeta-with-vibration)",
        config::to_string(station.filter.vibration_states)));
  if (station.filter.vibration_source == config::VibrationSource::kMotion)
    comments.push_back(
        "filter.vibration_source motion: what denoising removes from the SIMU's increments is given back to its "
        "attitude (and, with vibration_states, to zeta)");
  io::StateCsvWriter out(o.out_path, comments);
  pipeline::AlignmentEstimate last;
  bool any = false;
  std::optional<core::TimeNs> first_ns;
  aligner.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) {
    out.write(e);
    if (!first_ns) first_ns = e.stamp_ns;
    last = e;
    any = true;
  });
  aligner.set_log_callback(log_to_spdlog);

  std::size_t skipped = 0;
  std::optional<core::NavSample> n = next_row<io::NavCsvReader, core::NavSample>(nav, o.strict, skipped);
  std::optional<core::ImuIncrement> m = next_row<io::ImuCsvReader, core::ImuIncrement>(imu, o.strict, skipped);
  std::size_t n_nav = 0, n_imu = 0;
  while (n || m) {
    if (n && (!m || n->stamp_ns <= m->stamp_ns)) {
      aligner.push_nav(*n);
      ++n_nav;
      n = next_row<io::NavCsvReader, core::NavSample>(nav, o.strict, skipped);
    } else {
      aligner.push_imu(*m);
      ++n_imu;
      m = next_row<io::ImuCsvReader, core::ImuIncrement>(imu, o.strict, skipped);
    }
  }
  aligner.finish();
  out.close();
  if (!any) {
    std::cerr << "tadds align: no alignment estimate: no MINS solution with position, velocity, attitude and body "
                 "rate covered the SIMU data ("
              << n_nav << " MINS rows, " << n_imu << " SIMU rows)\n";
    return 1;
  }
  std::cout << fmt::format("tadds align: {} MINS and {} SIMU samples, {} rows skipped, {} estimates -> {}\n", n_nav,
                           n_imu, skipped, aligner.counters().estimates, o.out_path)
            << summary_text(last, station.filter.model);
  write_calibration_file(calibration_path_of(o), inst, {{sensor_id, last}},
                         {{sensor_id, core::ns_to_s(last.stamp_ns - *first_ns)}});
  return 0;
}

}  // namespace

void register_align(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<AlignOptions>();
  auto* sub = app.add_subcommand("align", "Transfer alignment of SIMUs to the MINS (--offline: on files)");
  sub->add_flag("--offline", o->offline, "Align from files instead of DDS (needs --mins, --simu, --out)");
  sub->add_option("--mins", o->mins_path, "MINS navigation file (CSV, io/nav_csv.hpp)");
  sub->add_option("--simu", o->simu_path, "SIMU IMU file (CSV, io/imu_csv.hpp)");
  sub->add_option("--out", o->out_path, "Alignment state output file (CSV, estimates and 1-sigma over time)");
  add_align_config_options(*sub, *o);
  sub->add_option("--out-dir", o->out_dir,
                  "live: write align_<sensor_id>.csv per sensor into this directory (a restarted aligner continues "
                  "its files and resumes from their last state)");
  auto* reliable = sub->add_flag(
      "--reliable", o->reliable,
      "live: for replays from any publisher (e.g. --speed max): the lossless reader profiles "
      "(tadds.imu.reliable.reader, tadds.nav.lossless.reader) and SIMU data waits for the MINS as long as it takes "
      "(--mins-wait 1e6); the publishers must offer reliable writers");
  sub->add_flag("--exit-when-done", o->exit_when_done,
                "live: finish and exit once the MINS and SIMU publishers have gone (after data came)");
  sub->add_option("--duration", o->duration_s, "live: finish and exit after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--node-name", o->node_name,
                  "live: this aligner's name in every AlignmentState it publishes (producer; default host:pid)");
  sub->add_flag("!--no-sensor-filter", o->sensor_content_filter,
                "live, with --sensor-id: subscribe to every sensor's IMU data and drop the others here, instead of "
                "the content-filtered topic (to measure what the filter saves)");
  sub->add_option("--stage-times", o->stage_times_path,
                  "live: write FILE (CSV, steady clock ns) with, per state published, when its SIMU sample was "
                  "taken and dequeued, what released it, and when it was written (tadds latency pipeline "
                  "--breakdown)");
  sub->add_option("--mins-source", o->mins_source_id,
                  "live: follow this NavSolution source_id (default: the installation's mins.source_id, else the "
                  "first seen)");
  sub->add_option("--imu-deadline-periods", o->imu_deadline_periods,
                  "live: report a SIMU silent for this many sample periods as a missed deadline, where the IMU "
                  "reader profile is best effort without a QoS deadline, like the default (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_flag("!--no-resume", o->resume,
                "live: do not resume a sensor from its latest state (on the network or in --out-dir)");
  sub->add_option("--resume-max-age", o->resume_max_age_s,
                  "live: resume only from a state at most this much SIMU time [s] before the sensor's first sample")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "live: ImuSample reader");
  add_profile_option(*sub, "--qos-nav-reader", o->dds.profiles.nav_reader, "live: NavSolution reader");
  add_profile_option(*sub, "--qos-alignment-writer", o->dds.profiles.alignment_writer, "live: AlignmentState writer");
  add_profile_option(*sub, "--qos-alignment-reader", o->dds.profiles.alignment_reader,
                     "live: AlignmentState reader (resume from the network)");
  sub->add_flag("--strict", o->strict, "Stop at the first bad input row instead of skipping it");
  sub->callback([o, &ctx, reliable, sub] {
    if (o->offline && *reliable) throw CLI::ValidationError("--reliable", "is for the live mode (files lose nothing)");
    if (o->reliable && (sub->count("--qos-imu-reader") > 0 || sub->count("--qos-nav-reader") > 0))
      throw CLI::ValidationError("--reliable",
                                 "chooses the reader profiles: give it or --qos-imu/nav-reader, not both");
    if (o->reliable) {
      o->dds.profiles.imu_reader = "tadds.imu.reliable.reader";
      o->dds.profiles.nav_reader = "tadds.nav.lossless.reader";
      if (!o->mins_wait_s) o->mins_wait_s = 1e6;
    }
    if (!o->offline) {
      ctx.exit_code = run_align_live(*o);
      return;
    }
    if (o->sensor_ids.size() > 1) throw CLI::ValidationError("--sensor-id", "--offline aligns one station");
    if (o->mins_path.empty() || o->simu_path.empty() || o->out_path.empty()) {
      throw CLI::RequiredError("--offline needs --mins, --simu and --out");
    }
    ctx.exit_code = run_offline(*o);
  });
}

}  // namespace tadds::cli
