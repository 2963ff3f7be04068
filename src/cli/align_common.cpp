#include "align_common.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/scenario.hpp"

namespace tadds::cli {

void add_align_config_options(CLI::App& sub, AlignOptions& o) {
  sub.add_option("--installation", o.installation_path,
                 "Installation file: the MINS and each SIMU station's lever arm, mounting, tolerances, sensor grade, "
                 "structure and filter settings (docs/installation.md)");
  sub.add_option("--scenario", o.scenario_path,
                 "Or a simulation scenario, for the installation it refers to (simulated data only)");
  sub.add_option("--variant", o.model,
                 "Filter model for every station (overrides the installation's filter.model): " + config::model_names())
      ->check(CLI::IsMember([] {
        std::vector<std::string> n;
        for (const auto& m : config::model_choices()) n.push_back(m.name);
        return n;
      }()));
  sub.add_option("--denoise", o.denoise,
                 "Wavelet denoising for every station: off, on, or auto (decided from the first seconds of data; "
                 "docs/denoise.md). Default: the installation's filter.denoise, else the model's")
      ->check(CLI::IsMember({"off", "on", "auto"}));
  sub.add_option("--match-noise", o.match_noise,
                 "R of the velocity and attitude matches for every station: installation (its vibration modes) or "
                 "measured (the vibration the data shows, where it exceeds them; docs/filter.md)")
      ->check(CLI::IsMember({"installation", "measured"}));
  sub.add_option("--att-match", o.att_match,
                 "attitude match for every station: point (the interval's last sample), mean (the interval's "
                 "mean: vibration at the match rate does not alias into it) or auto (point, at every MINS solution "
                 "when the measured vibration folds about att_rate_hz; needs --match-noise measured; docs/filter.md)")
      ->check(CLI::IsMember({"point", "mean", "auto"}));
  sub.add_option("--vibration-states", o.vibration_states,
                 "for every station: on carries its structure's first angular vibration mode as filter states "
                 "(vatt24/vatt30, a rigid structure, point matching; docs/filter.md) instead of as match noise; "
                 "measured the mode the data shows on each axis (with --match-noise measured)")
      ->check(CLI::IsMember({"off", "on", "measured"}));
  sub.add_option("--vibration-source", o.vibration_source,
                 "for every station: motion (the SIMU vibrates: what denoising removes is given back to its "
                 "reported attitude) or sensor (the SIMU's outputs carry the resonance: with --vibration-states "
                 "on|measured or --match-noise measured it is reported in the attitude error, not the mounting); "
                 "unstated: neither")
      ->check(CLI::IsMember({"unstated", "motion", "sensor"}));
  sub.add_option("--output-rate", o.output_rate_hz, "Estimates per second of SIMU time (overrides the installation)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--vel-rate", o.vel_rate_hz, "Velocity-matching rate [Hz] (overrides the installation)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--att-rate", o.att_rate_hz, "Attitude-matching rate [Hz] (overrides the installation)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--propagation-step", o.propagation_step_s,
                 "Covariance propagation step [s] (0: every sample; overrides the installation)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--mins-wait", o.mins_wait_s,
                 "SIMU data waits this long [s of SIMU time] for MINS data before the filter coasts (overrides the "
                 "installation)")
      ->check(CLI::PositiveNumber);
  sub.add_option_function<std::vector<std::string>>(
         "--sensor-id",
         [&o](const std::vector<std::string>& v) {
           for (const auto& spec : v) {
             const auto ids = parse_sensor_ids(spec);
             o.sensor_ids.insert(o.sensor_ids.end(), ids.begin(), ids.end());
           }
         },
         "Station(s) to align: ID, FIRST-LAST or a comma list of them (repeatable; default: every station live, "
         "the first offline); live, only these sensors' IMU data is delivered (a content-filtered topic)")
      ->delimiter(',');
  sub.add_option("--warm-start", o.warm_start_path,
                 "Start from the mounting and lever arm of an earlier alignment's calibration.yaml (1-sigma times "
                 "--warm-start-inflation) instead of the installation's tolerances");
  sub.add_option("--warm-start-inflation", o.warm_start_inflation,
                 "Factor on the calibration's 1-sigma for the warm start (time, temperature, handling)")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  sub.add_option("--calibration", o.calibration_path,
                 "Where the calibration (calibration.yaml) is written at the end (default: next to --out offline, in "
                 "--out-dir live, else the current directory; '' for none)");
}

std::vector<std::uint32_t> parse_sensor_ids(const std::string& spec) {
  const auto number = [&](const std::string& t) -> std::uint32_t {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos)
      throw CLI::ValidationError("--sensor-id", "'" + spec + "' is not ID or FIRST-LAST (non-negative integers)");
    return static_cast<std::uint32_t>(std::stoul(t));
  };
  const auto dash = spec.find('-');
  if (dash == std::string::npos) return {number(spec)};
  const std::uint32_t a = number(spec.substr(0, dash)), b = number(spec.substr(dash + 1));
  if (b < a || b - a >= 4096)
    throw CLI::ValidationError("--sensor-id", "range '" + spec + "' must go up and hold at most 4096 ids");
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = a; i <= b; ++i) ids.push_back(i);
  return ids;
}

config::Installation installation_of(const AlignOptions& o) {
  if (!o.installation_path.empty() && !o.scenario_path.empty())
    throw Error("give --installation or --scenario, not both (a scenario refers to its own installation)");
  if (o.installation_path.empty() && o.scenario_path.empty())
    throw Error(
        "tadds align needs the installation: --installation FILE (the MINS and each SIMU station's lever arm, "
        "mounting, tolerances, sensor grade and structure; examples/aircraft/*.yaml, docs/installation.md), or "
        "--scenario FILE for simulated data");
  config::Installation inst = o.installation_path.empty() ? sim::load_scenario(o.scenario_path).installation
                                                          : config::load_installation(o.installation_path);
  for (config::StationSpec& s : inst.stations) {
    config::FilterSettings& f = s.filter;
    if (o.model) f.model = *o.model;
    if (o.denoise) f.denoise = config::denoise_setting_from_string(*o.denoise);
    if (o.match_noise) f.match_noise_measured = *o.match_noise == "measured";
    if (o.att_match) f.att_match = config::att_match_from_string(*o.att_match);
    if (o.vibration_states) f.vibration_states = config::vibration_states_from_string(*o.vibration_states);
    if (o.vibration_source) f.vibration_source = config::vibration_source_from_string(*o.vibration_source);
    if (o.output_rate_hz) f.output_rate_hz = *o.output_rate_hz;
    if (o.vel_rate_hz) f.vel_rate_hz = *o.vel_rate_hz;
    if (o.att_rate_hz) f.att_rate_hz = *o.att_rate_hz;
    if (o.propagation_step_s) f.propagation_step_s = *o.propagation_step_s;
    if (o.mins_wait_s) f.mins_wait_s = *o.mins_wait_s;
  }
  inst.validate();
  for (std::uint32_t id : o.sensor_ids) inst.station(id);  // throws naming the ids it has
  return inst;
}

std::map<std::uint32_t, config::StationPrior> warm_start_of(const AlignOptions& o, const config::Installation& inst) {
  std::map<std::uint32_t, config::StationPrior> out;
  if (o.warm_start_path.empty()) return out;
  const config::Calibration cal = config::load_calibration(o.warm_start_path);
  for (const config::StationCalibration& c : cal.stations) {
    const config::StationSpec* st = inst.find(c.sensor_id);
    if (!st)
      throw Error(fmt::format("{}: calibrates sensor_id {}, which installation {} does not have (it has {})",
                              o.warm_start_path, c.sensor_id, inst.source, fmt::join(inst.sensor_ids(), ", ")));
    config::StationPrior p = config::warm_start_prior(c, *st, o.warm_start_inflation);
    p.origin = o.warm_start_path + " (" + p.origin + ")";
    out.emplace(c.sensor_id, p);
  }
  return out;
}

std::string calibration_path_of(const AlignOptions& o) {
  if (o.calibration_path) return *o.calibration_path;
  namespace fs = std::filesystem;
  if (o.offline && !o.out_path.empty()) return (fs::path(o.out_path).parent_path() / "calibration.yaml").string();
  if (!o.offline && !o.out_dir.empty()) return (fs::path(o.out_dir) / "calibration.yaml").string();
  return "calibration.yaml";
}

void write_calibration_file(const std::string& path, const config::Installation& inst,
                            const std::map<std::uint32_t, pipeline::AlignmentEstimate>& finals,
                            const std::map<std::uint32_t, double>& aligned_s) {
  if (path.empty() || finals.empty()) return;
  config::Calibration cal;
  cal.installation = inst.name;
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  cal.written_utc = buf;
  for (const auto& [id, e] : finals) {
    const config::StationSpec& st = inst.station(id);
    const auto a = aligned_s.find(id);
    cal.stations.push_back(config::calibration_of(e, st, st.filter.model, a == aligned_s.end() ? 0.0 : a->second));
  }
  config::write_calibration(path, cal);
  std::cout << fmt::format("calibration of {} station(s) -> {}\n", cal.stations.size(), path);
}

std::string health_text(std::uint32_t h) {
  static const char* names[] = {"converged", "degraded",        "mins_stale", "imu_gap",   "cov_fault",
                                "gated",     "deadline_missed", "bad_input",  "warm_start"};
  std::string s;
  for (int i = 0; i < 9; ++i) {
    if (h & (1u << i)) s += (s.empty() ? "" : ",") + std::string(names[i]);
  }
  return s.empty() ? "none" : s;
}

void log_to_spdlog(pipeline::LogLevel level, const std::string& message) {
  if (level == pipeline::LogLevel::kInfo) {
    spdlog::info("{}", message);
  } else if (level == pipeline::LogLevel::kWarn) {
    spdlog::warn("{}", message);
  } else {
    spdlog::error("{}", message);
  }
}

std::string summary_text(const pipeline::AlignmentEstimate& last, const std::string& model) {
  const auto am = [](double r) { return units::to_arcmin(r); };
  const double dph = units::kDegPerHour_radps, ug = units::kMicroG_mps2;
  std::string s;
  s += fmt::format("  model {}  t = {:.3f} s  health {}\n", model, core::ns_to_s(last.stamp_ns),
                   health_text(last.health));
  s += fmt::format("  mounting roll/pitch/yaw [deg]  {:.4f} {:.4f} {:.4f}\n", units::to_deg(last.mount_rpy_rad.x()),
                   units::to_deg(last.mount_rpy_rad.y()), units::to_deg(last.mount_rpy_rad.z()));
  s += fmt::format("  zeta [arcmin]  {:.3f} {:.3f} {:.3f}  (1 sigma {:.3f} {:.3f} {:.3f})\n", am(last.zeta_rad.x()),
                   am(last.zeta_rad.y()), am(last.zeta_rad.z()), am(last.zeta_sigma_rad.x()),
                   am(last.zeta_sigma_rad.y()), am(last.zeta_sigma_rad.z()));
  s +=
      fmt::format("  zeta_stat (boresight) [arcmin]  {:.3f} {:.3f} {:.3f}  (1 sigma {:.3f} {:.3f} {:.3f})\n",
                  am(last.zeta_stat_rad.x()), am(last.zeta_stat_rad.y()), am(last.zeta_stat_rad.z()),
                  am(last.zeta_stat_sigma_rad.x()), am(last.zeta_stat_sigma_rad.y()), am(last.zeta_stat_sigma_rad.z()));
  s += fmt::format("  gyro bias [deg/h]  {:.3f} {:.3f} {:.3f}  (1 sigma {:.3f} {:.3f} {:.3f})\n",
                   last.gyro_bias_b_radps.x() / dph, last.gyro_bias_b_radps.y() / dph, last.gyro_bias_b_radps.z() / dph,
                   last.gyro_bias_sigma_b_radps.x() / dph, last.gyro_bias_sigma_b_radps.y() / dph,
                   last.gyro_bias_sigma_b_radps.z() / dph);
  s += fmt::format("  accel bias [ug]  {:.1f} {:.1f} {:.1f}  (1 sigma {:.1f} {:.1f} {:.1f})\n",
                   last.accel_bias_b_mps2.x() / ug, last.accel_bias_b_mps2.y() / ug, last.accel_bias_b_mps2.z() / ug,
                   last.accel_bias_sigma_b_mps2.x() / ug, last.accel_bias_sigma_b_mps2.y() / ug,
                   last.accel_bias_sigma_b_mps2.z() / ug);
  s += fmt::format("  updates vel {} (rejected {})  att {} (rejected {})  imu gaps {}  bad samples {}\n",
                   last.vel_updates, last.vel_rejected, last.att_updates, last.att_rejected, last.imu_gaps,
                   last.bad_samples);
  return s;
}

}  // namespace tadds::cli
