#pragma once
// What `tadds align` (offline and live) and `tadds run` share: the options, the installation the
// alignment is configured from (with the command line's filter overrides), the warm start, the
// calibration file and the summary printout.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dds_options.hpp"
#include "tadds/config/calibration.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/pipeline/aligner.hpp"

namespace CLI {
class App;
}

namespace tadds::cli {

struct AlignOptions {
  bool offline = false;
  std::string mins_path, simu_path, out_path;
  std::string installation_path;  ///< the installation file (what the filter knows)
  std::string scenario_path;      ///< or a scenario, for its installation (simulated data)
  // Overrides of the installation's filter section (every station).
  std::optional<std::string> model;
  std::optional<std::string> denoise;           // off | on | auto
  std::optional<std::string> match_noise;       // installation | measured
  std::optional<std::string> att_match;         // point | mean | auto
  std::optional<std::string> vibration_states;  // off | on | measured
  std::optional<std::string> vibration_source;  // unstated | motion | sensor
  std::optional<double> output_rate_hz, vel_rate_hz, att_rate_hz, propagation_step_s, mins_wait_s;
  bool strict = false;
  std::vector<std::uint32_t> sensor_ids;  ///< the stations aligned (default: every station live, the first offline)
  std::string warm_start_path;            ///< calibration.yaml of an earlier alignment
  double warm_start_inflation = config::kWarmStartInflation;
  std::optional<std::string> calibration_path;  ///< where calibration.yaml goes (see calibration_path_of)
  // live
  std::string out_dir;  ///< align_<sensor_id>.csv per sensor (appended to by a restarted aligner)
  bool exit_when_done = false;
  bool reliable = false;  ///< live: lossless reader profiles and an unbounded MINS wait (replays)
  double duration_s = 0.0;
  std::optional<std::uint32_t> mins_source_id;
  double imu_deadline_periods = 3.0;  ///< the node's own IMU deadline [sample periods] (0: off)
  bool resume = true;                 ///< resume from the latest state of each sensor (network, --out-dir)
  double resume_max_age_s = 60.0;
  std::string node_name;  ///< live: --node-name, the producer of the states ("": host:pid)
  std::string stage_times_path;
  bool sensor_content_filter = true;  ///< live: --no-sensor-filter turns the content filter off  ///< live:
                                      ///< --stage-times, a CSV of where each state's latency went
  DdsOptions dds;
};

/// The options shared by the offline and the live alignment (installation, overrides, warm start,
/// calibration output).
void add_align_config_options(CLI::App& sub, AlignOptions& o);

/// The installation named by --installation (or --scenario's), with the filter overrides applied
/// to every station. Throws tadds::Error saying what to pass when neither is given.
config::Installation installation_of(const AlignOptions& o);

/// "--sensor-id" values: "ID" or "FIRST-LAST" (CLI::ValidationError otherwise).
std::vector<std::uint32_t> parse_sensor_ids(const std::string& spec);
/// The warm-start priors per sensor (empty without --warm-start); calibrations of stations the
/// installation does not have are an error naming them.
std::map<std::uint32_t, config::StationPrior> warm_start_of(const AlignOptions& o, const config::Installation& inst);
/// Where calibration.yaml goes: --calibration, else next to --out (offline) or in --out-dir (live),
/// else the current directory; "" (--calibration '') writes none.
std::string calibration_path_of(const AlignOptions& o);
/// Writes the calibration of the final estimates (atomically) and says so on stdout.
void write_calibration_file(const std::string& path, const config::Installation& inst,
                            const std::map<std::uint32_t, pipeline::AlignmentEstimate>& finals,
                            const std::map<std::uint32_t, double>& aligned_s);

std::string health_text(std::uint32_t health);
/// The Aligner's / AlignmentNode's log lines to the tadds logger at their level.
void log_to_spdlog(pipeline::LogLevel level, const std::string& message);
/// The final estimate in readable units (several lines, each indented by two spaces).
std::string summary_text(const pipeline::AlignmentEstimate& e, const std::string& model);

/// Live mode (DDS); in a build without DDS it says so and returns kExitNotImplemented.
int run_align_live(const AlignOptions& o);

}  // namespace tadds::cli
