// tadds align: transfer alignment of SIMUs to the MINS.
//   live (default): the DDS alignment participant (dds::AlignmentNode, cmd_align_live.cpp): one
//   Aligner per SIMU sensor_id, AlignmentState published per sensor.
//   --offline: from a MINS navigation file and a SIMU IMU file (io/nav_csv.hpp, io/imu_csv.hpp),
//   merged by time stamp into pipeline::Aligner — the same code path the live mode drives.
// The stations' sensor specification, nominal mounting and lever arm come from --scenario (the
// built-in default scenario otherwise); study::aligner_config_for turns them into the filter
// tuning (docs/filter.md).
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
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/study/tuning.hpp"

namespace tadds::cli {

namespace {

/// Reads one file row by row; a bad row is skipped with a warning (or rethrown with --strict).
template <class Reader, class Sample>
std::optional<Sample> next_row(Reader& r, bool strict, std::size_t& skipped) {
  for (;;) {
    try {
      return r.next();
    } catch (const Error& e) {
      if (strict) throw;
      ++skipped;
      spdlog::warn("skipped: {}", e.what());
    }
  }
}

int run_offline(const AlignOptions& o) {
  const sim::Scenario sc = o.scenario_path.empty() ? sim::default_scenario() : sim::load_scenario(o.scenario_path);
  const std::size_t station = o.sensor_id ? station_of(sc, *o.sensor_id) : 0;
  const pipeline::AlignerConfig cfg = aligner_config(o, sc, station);

  pipeline::Aligner aligner(cfg);
  io::CsvWriter out(
      o.out_path, state_columns(),
      {fmt::format("tadds align --offline: variant {}, MINS {}, SIMU {}", o.variant, o.mins_path, o.simu_path),
       fmt::format("scenario {} station {} (sensor_id {}); frames and conventions: idl/AlignmentState.idl", sc.source,
                   station, sc.simu[station].sensor_id)});
  pipeline::AlignmentEstimate last;
  bool any = false;
  aligner.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) {
    write_row(out, e);
    last = e;
    any = true;
  });
  aligner.set_log_callback(log_to_spdlog);

  io::NavCsvReader nav(o.mins_path);
  io::ImuCsvReader imu(o.simu_path);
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
            << summary_text(last, o.variant);
  return 0;
}

}  // namespace

void register_align(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<AlignOptions>();
  auto* sub = app.add_subcommand("align", "Transfer alignment of a SIMU to the MINS (--offline: on files)");
  sub->add_flag("--offline", o->offline, "Align from files instead of DDS (needs --mins, --simu, --out)");
  sub->add_option("--mins", o->mins_path, "MINS navigation file (CSV, io/nav_csv.hpp)");
  sub->add_option("--simu", o->simu_path, "SIMU IMU file (CSV, io/imu_csv.hpp)");
  sub->add_option("--out", o->out_path, "Alignment state output file (CSV, estimates and 1-sigma over time)");
  sub->add_option("--variant", o->variant, "Filter variant")
      ->check(CLI::IsMember({"v", "vatt", "vatt-wavelet"}))
      ->capture_default_str();
  sub->add_option("--scenario", o->scenario_path,
                  "Scenario file with the station's sensor spec, mounting and lever arm (default: built-in)");
  sub->add_option("--sensor-id", o->sensor_ids,
                  "SIMU station(s) of the scenario to align (repeatable; default: every station live, the first "
                  "offline)");
  sub->add_option("--mins-wait", o->mins_wait_s,
                  "SIMU data waits this long [s of SIMU time] for MINS data before the filter coasts")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--out-dir", o->out_dir, "live: write align_<sensor_id>.csv per sensor into this directory");
  sub->add_flag("--exit-when-done", o->exit_when_done,
                "live: finish and exit once the MINS and SIMU publishers have gone (after data came)");
  sub->add_option("--duration", o->duration_s, "live: finish and exit after this many seconds (0: until Ctrl-C)")
      ->capture_default_str();
  sub->add_option("--mins-source", o->mins_source_id, "live: follow this NavSolution source_id (default: the first)");
  sub->add_option("--imu-deadline-periods", o->imu_deadline_periods,
                  "live: report a SIMU silent for this many sample periods as a missed deadline, where the IMU "
                  "reader profile is best effort without a QoS deadline, like the default (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "live: ImuSample reader");
  add_profile_option(*sub, "--qos-nav-reader", o->dds.profiles.nav_reader, "live: NavSolution reader");
  add_profile_option(*sub, "--qos-alignment-writer", o->dds.profiles.alignment_writer, "live: AlignmentState writer");
  sub->add_option("--flex", o->flex,
                  "V&ATT flexure model: gm (21 states, Gauss-Markov), rw (21, the paper's random walk), gm2 (24, "
                  "second-order angular flexure) or wing (30, gm2 plus the lever arm's linear flexure)")
      ->check(CLI::IsMember({"gm", "rw", "gm2", "wing"}))
      ->capture_default_str();
  sub->add_option("--output-rate", o->output_rate_hz, "Estimates per second of SIMU time")->capture_default_str();
  sub->add_option("--vel-rate", o->vel_rate_hz, "Velocity-matching rate [Hz]")->capture_default_str();
  sub->add_option("--att-rate", o->att_rate_hz, "Attitude-matching rate [Hz]")->capture_default_str();
  sub->add_option("--propagation-step", o->propagation_step_s, "Covariance propagation step [s] (0: every sample)")
      ->capture_default_str();
  sub->add_flag("--strict", o->strict, "Stop at the first bad input row instead of skipping it");
  sub->callback([o, &ctx] {
    if (!o->sensor_ids.empty()) o->sensor_id = o->sensor_ids.front();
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
