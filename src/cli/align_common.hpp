#pragma once
// What `tadds align` (offline and live) and `tadds run` share: the options, the Aligner
// configuration of a scenario station, the alignment state CSV and the summary printout.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dds_options.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/scenario.hpp"

namespace tadds::cli {

struct AlignOptions {
  bool offline = false;
  std::string mins_path, simu_path, out_path, scenario_path;
  std::string variant = "vatt";
  std::string flex = "gm";                 ///< V&ATT flexure model: gm, rw (21 states), gm2 (24), wing (30)
  std::optional<std::uint32_t> sensor_id;  ///< offline: the station (default: the first)
  double output_rate_hz = 10.0;
  double vel_rate_hz = 1.0;
  double att_rate_hz = 20.0;
  double propagation_step_s = 0.0;
  double mins_wait_s = 1.0;
  bool strict = false;
  // live
  std::vector<std::uint32_t> sensor_ids;  ///< live: the stations aligned (default: every station)
  std::string out_dir;                    ///< live: align_<sensor_id>.csv per sensor
  bool exit_when_done = false;
  double duration_s = 0.0;
  std::optional<std::uint32_t> mins_source_id;
  double imu_deadline_periods = 3.0;  ///< live: the node's own IMU deadline [sample periods] (0: off)
  DdsOptions dds;
};

/// The Aligner configuration of scenario station `station` with the options' variant and rates.
pipeline::AlignerConfig aligner_config(const AlignOptions& o, const sim::Scenario& sc, std::size_t station);

const std::vector<std::string>& state_columns();
void write_row(io::CsvWriter& w, const pipeline::AlignmentEstimate& e);
std::string health_text(std::uint32_t health);
/// The Aligner's / AlignmentNode's log lines to the tadds logger at their level.
void log_to_spdlog(pipeline::LogLevel level, const std::string& message);
/// The final estimate in readable units (several lines, each indented by two spaces).
std::string summary_text(const pipeline::AlignmentEstimate& e, const std::string& variant);

/// Live mode (DDS); in a build without DDS it says so and returns kExitNotImplemented.
int run_align_live(const AlignOptions& o);

}  // namespace tadds::cli
