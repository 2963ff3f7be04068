// The installation file: defaults (the paper's pylon), validation and the YAML format
// (docs/installation.md).
#include "tadds/config/installation.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "installation_yaml.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "yaml_reader.hpp"

namespace tadds::config {

using units::kArcminToRad;
using units::kDegPerHour_radps;
using units::kDegToRad;
using units::kMicroG_mps2;

namespace {
constexpr double kMilliG_mps2 = 1e-3 * units::kG0_mps2;

// The physically possible ranges, in the file's units (one table for the reader and validate()).
struct Limit {
  double lo, hi;
};
constexpr Limit kRateHz{1e-3, 2000.0};
constexpr Limit kLeverArmM{-100.0, 100.0};
constexpr Limit kLeverArmSigmaM{0.0, 10.0};
constexpr Limit kMountingDeg{-360.0, 360.0};
constexpr Limit kMountingSigmaDeg{0.0, 10.0};  // the error model is a small-angle one
constexpr Limit kAccelUg{0.0, 1e6};            // up to 1 g of bias / noise density
constexpr Limit kGyroDph{0.0, 1e5};
constexpr Limit kScalePpm{0.0, 1e5};
constexpr Limit kQuantum{0.0, 1.0};
constexpr Limit kFlexAngArcmin{0.0, 300.0};  // 5°
constexpr Limit kFlexLinM{0.0, 1.0};
constexpr Limit kTauS{0.0, 1e4};
constexpr Limit kVibArcmin{0.0, 60.0};
constexpr Limit kVibMg{0.0, 1e5};
constexpr Limit kDamping{1e-6, 5.0};
constexpr Limit kMinsAttArcmin{0.0, 600.0};
constexpr Limit kMinsVelMps{0.0, 100.0};

bool in(double v, Limit l) {
  return std::isfinite(v) && v >= l.lo && v <= l.hi;
}
std::string range_text(Limit l) {
  return fmt::format("[{:g}, {:g}]", l.lo, l.hi);
}
}  // namespace

FlexureSpec FlexureSpec::none() {
  FlexureSpec f;
  f.angular_sigma_rad.setZero();
  f.linear_sigma_m.setZero();
  return f;
}

Mat3 StationSpec::c_ab_nominal() const {
  return core::euler_to_dcm(mounting_rpy_rad).transpose();
}

StationSpec default_station() {
  StationSpec s;
  s.sensor_id = 1;
  s.name = "wing_pylon";
  s.rate_hz = 200.0;
  s.lever_arm_a_m = Vec3(-2.0, 4.5, 0.5);
  // grade, flexure: the struct defaults (Table 4; σ = 3', τ = 0.5 s; 5/5/10 mm, 1 s).
  VibrationMode a1, a2, l1, l2;
  a1.frequency_hz = 8.0;
  a1.damping = 0.1;
  a1.sigma = Vec3::Constant(0.2 * kArcminToRad);
  a2.frequency_hz = 20.0;
  a2.damping = 0.05;
  a2.sigma = Vec3::Constant(0.1 * kArcminToRad);
  l1.frequency_hz = 12.0;
  l1.damping = 0.1;
  l1.sigma = Vec3::Constant(20.0 * kMilliG_mps2);
  l2.frequency_hz = 25.0;
  l2.damping = 0.05;
  l2.sigma = Vec3::Constant(20.0 * kMilliG_mps2);
  s.vibration.angular = {a1, a2};
  s.vibration.linear = {l1, l2};
  return s;
}

Installation default_installation() {
  Installation i;
  i.name = "paper_pylon";
  i.source = "built-in default_installation()";
  i.stations = {default_station()};
  return i;
}

const StationSpec* Installation::find(std::uint32_t sensor_id) const {
  for (const StationSpec& s : stations)
    if (s.sensor_id == sensor_id) return &s;
  return nullptr;
}

std::vector<std::uint32_t> Installation::sensor_ids() const {
  std::vector<std::uint32_t> ids;
  for (const StationSpec& s : stations) ids.push_back(s.sensor_id);
  return ids;
}

const StationSpec& Installation::station(std::uint32_t sensor_id) const {
  if (const StationSpec* s = find(sensor_id)) return *s;
  throw Error(fmt::format("installation {}: no station with sensor_id {} (it has sensor_id {})", source, sensor_id,
                          stations.empty() ? std::string("none") : fmt::format("{}", fmt::join(sensor_ids(), ", "))));
}

std::string to_string(DenoiseSetting d) {
  switch (d) {
    case DenoiseSetting::kOff:
      return "off";
    case DenoiseSetting::kOn:
      return "on";
    case DenoiseSetting::kAuto:
      return "auto";
  }
  return "?";
}

DenoiseSetting denoise_setting_from_string(const std::string& s) {
  if (s == "off" || s == "false") return DenoiseSetting::kOff;
  if (s == "on" || s == "true") return DenoiseSetting::kOn;
  if (s == "auto") return DenoiseSetting::kAuto;
  throw Error(fmt::format("denoise '{}': one of off, on, auto", s));
}

std::string to_string(VibrationStates v) {
  switch (v) {
    case VibrationStates::kOff:
      return "off";
    case VibrationStates::kOn:
      return "on";
    case VibrationStates::kMeasured:
      return "measured";
  }
  return "?";
}

VibrationStates vibration_states_from_string(const std::string& s) {
  if (s == "off") return VibrationStates::kOff;
  if (s == "on") return VibrationStates::kOn;
  if (s == "measured") return VibrationStates::kMeasured;
  throw Error(fmt::format("vibration_states '{}': one of off, on, measured", s));
}

std::string to_string(VibrationSource v) {
  switch (v) {
    case VibrationSource::kUnstated:
      return "unstated";
    case VibrationSource::kMotion:
      return "motion";
    case VibrationSource::kSensor:
      return "sensor";
  }
  return "?";
}

std::string to_string(AttMatch m) {
  switch (m) {
    case AttMatch::kPoint:
      return "point";
    case AttMatch::kMean:
      return "mean";
    case AttMatch::kAuto:
      return "auto";
  }
  return "?";
}

AttMatch att_match_from_string(const std::string& s) {
  if (s == "point") return AttMatch::kPoint;
  if (s == "mean") return AttMatch::kMean;
  if (s == "auto") return AttMatch::kAuto;
  throw Error(fmt::format("att_match '{}': one of point, mean, auto", s));
}

VibrationSource vibration_source_from_string(const std::string& s) {
  if (s == "unstated") return VibrationSource::kUnstated;
  if (s == "motion") return VibrationSource::kMotion;
  if (s == "sensor") return VibrationSource::kSensor;
  throw Error(fmt::format("vibration_source '{}': one of unstated, motion, sensor", s));
}

// ---- validation (SI in memory; the messages give the file's key and unit) ---------------------------

namespace {

void validate_filter(const FilterSettings& f, double rate_hz, const std::string& at) {
  const auto fail = [&](const std::string& key, double v, const std::string& range) {
    throw Error(fmt::format("{}.{} = {:g} must be in {}", at, key, v, range));
  };
  const double r = rate_hz;
  if (!(f.vel_rate_hz >= 0.0 && f.vel_rate_hz <= r))
    fail("vel_rate_hz", f.vel_rate_hz, fmt::format("[0, {:g}] (the SIMU rate)", r));
  if (!(f.att_rate_hz >= 0.0 && f.att_rate_hz <= r))
    fail("att_rate_hz", f.att_rate_hz, fmt::format("[0, {:g}] (the SIMU rate)", r));
  if (!(f.propagation_step_s >= 0.0 && f.propagation_step_s <= 1.0))
    fail("propagation_step_s", f.propagation_step_s, "[0, 1]");
  if (!(f.output_rate_hz >= 0.0 && f.output_rate_hz <= r))
    fail("output_rate_hz", f.output_rate_hz, fmt::format("[0, {:g}]", r));
  if (!(f.vel_gate_nis > 0.0 && f.vel_gate_nis <= 1e9)) fail("vel_gate_nis", f.vel_gate_nis, "(0, 1e9]");
  if (!(f.att_gate_nis > 0.0 && f.att_gate_nis <= 1e9)) fail("att_gate_nis", f.att_gate_nis, "(0, 1e9]");
  if (!(f.mins_wait_s > 0.0 && f.mins_wait_s <= 1e7))
    fail("mins_wait_s", f.mins_wait_s, "(0, 1e7] (1e6 or more: a flat-out replay that never coasts)");
  if (!(f.imu_max_fill_s >= 0.0 && f.imu_max_fill_s <= 60.0)) fail("imu_max_fill_s", f.imu_max_fill_s, "[0, 60]");
  if (!(f.mins_max_gap_s > 0.0 && f.mins_max_gap_s <= 60.0)) fail("mins_max_gap_s", f.mins_max_gap_s, "(0, 60]");
  if (!(f.convergence_sigma_rad > 0.0 && f.convergence_sigma_rad <= units::deg(10.0)))
    fail("convergence_arcmin", units::to_arcmin(f.convergence_sigma_rad), "(0, 600]");
  if (!(f.health_hold_s >= 0.0 && f.health_hold_s <= 3600.0)) fail("health_hold_s", f.health_hold_s, "[0, 3600]");
}

}  // namespace

void check_filter_settings(const StationSpec& s) {
  validate_filter(s.filter, s.rate_hz, "filter");
  check_vibration_states(s);
  check_att_match(s);
}

void check_att_match(const StationSpec& s) {
  const FilterSettings& f = s.filter;
  if (f.att_match != AttMatch::kAuto) return;
  const auto no = [](const std::string& why) { throw Error("filter.att_match: auto needs " + why); };
  if (!f.match_noise_measured) no("match_noise: measured (the vibration meter decides)");
  const auto model = model_choice(f.model).model;
  if (model != pipeline::StateModel::kVAtt21 && model != pipeline::StateModel::kVAtt24 &&
      model != pipeline::StateModel::kVAtt30)
    no(fmt::format("a model with a flexure state (vatt, vatt24, vatt30), not {}", f.model));
  if (!(f.att_rate_hz > 0.0)) no("an attitude match (att_rate_hz > 0)");
}

void check_vibration_states(const StationSpec& s) {
  const VibrationStates v = s.filter.vibration_states;
  if (v == VibrationStates::kOff && s.filter.vibration_source == VibrationSource::kSensor &&
      !s.filter.match_noise_measured)
    throw Error(
        "filter.vibration_source: sensor needs vibration_states: on or measured, or match_noise: measured (the "
        "vibration it describes)");
  if (v == VibrationStates::kOff) return;
  const auto model = model_choice(s.filter.model).model;
  const auto no = [&](const std::string& why) {
    throw Error(fmt::format("filter.vibration_states: {} needs {}", to_string(v), why));
  };
  if (model != pipeline::StateModel::kVAtt24 && model != pipeline::StateModel::kVAtt30)
    no(fmt::format("a model with the second-order ζ_flex block (vatt24, vatt30), not {}", s.filter.model));
  if (!s.flexure.rigid()) no("a rigid structure (that block is the wing's flexure on a flexible one)");
  if (v == VibrationStates::kOn && s.vibration.angular.empty())
    no("an angular mode in structure.vibration.angular (the mode it carries)");
  if (v == VibrationStates::kMeasured && !s.filter.match_noise_measured)
    no("match_noise: measured (the vibration meter finds the mode)");
  if (s.filter.att_match != AttMatch::kPoint)
    no("att_match: point (the interval mean's lag model is the flexure's; a mode in states wants every MINS "
       "solution, att_rate_hz)");
}

void Installation::validate() const {
  const std::string src = "installation " + source;
  const auto check = [&](bool ok, const std::string& where, const std::string& key, double v_file, Limit l) {
    if (!ok || !in(v_file, l))
      throw Error(fmt::format("{}: {}.{} = {:g} must be in {}", src, where, key, v_file, range_text(l)));
  };
  check(true, "mins", "rate_hz", mins.rate_hz, kRateHz);
  check(true, "mins", "attitude_sigma_arcmin", units::to_arcmin(mins.attitude_sigma_rad), kMinsAttArcmin);
  check(true, "mins", "attitude_noise_arcmin", units::to_arcmin(mins.attitude_noise_rad), kMinsAttArcmin);
  check(true, "mins", "velocity_noise_mps", mins.velocity_noise_mps, kMinsVelMps);
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const StationSpec& s = stations[i];
    const std::string at = fmt::format("stations[{}] (sensor_id {})", i, s.sensor_id);
    if (!ids.insert(s.sensor_id).second) throw Error(fmt::format("{}: {}: sensor_id is not unique", src, at));
    check(true, at, "rate_hz", s.rate_hz, kRateHz);
    for (int a = 0; a < 3; ++a) {
      check(true, at, "lever_arm_m", s.lever_arm_a_m[a], kLeverArmM);
      check(true, at, "lever_arm_sigma_m", s.lever_arm_sigma_a_m[a], kLeverArmSigmaM);
      check(true, at, "mounting_rpy_deg", units::to_deg(s.mounting_rpy_rad[a]), kMountingDeg);
      check(true, at, "mounting_sigma_deg", units::to_deg(s.mounting_sigma_rad[a]), kMountingSigmaDeg);
    }
    const SensorGrade& g = s.grade;
    check(true, at, "grade.accel_bias_ug", g.accel_bias_sigma_mps2 / kMicroG_mps2, kAccelUg);
    check(true, at, "grade.accel_noise_ug_rthz", g.accel_noise_mps2_rthz / kMicroG_mps2, kAccelUg);
    check(true, at, "grade.gyro_bias_dph", g.gyro_bias_sigma_radps / kDegPerHour_radps, kGyroDph);
    check(true, at, "grade.gyro_noise_dph_rthz", g.gyro_noise_radps_rthz / kDegPerHour_radps, kGyroDph);
    check(true, at, "grade.accel_scale_factor_ppm", g.accel_scale_sigma / 1e-6, kScalePpm);
    check(true, at, "grade.gyro_scale_factor_ppm", g.gyro_scale_sigma / 1e-6, kScalePpm);
    check(true, at, "grade.accel_quantum_mps", g.accel_quantum_mps, kQuantum);
    check(true, at, "grade.gyro_quantum_rad", g.gyro_quantum_rad, kQuantum);
    const FlexureSpec& f = s.flexure;
    const Limit tau{4.0 / s.rate_hz, kTauS.hi};  // the Markov processes need a few samples per correlation time
    for (int a = 0; a < 3; ++a) {
      check(true, at, "structure.angular_flexure_sigma_arcmin", units::to_arcmin(f.angular_sigma_rad[a]),
            kFlexAngArcmin);
      check(true, at, "structure.linear_flexure_sigma_m", f.linear_sigma_m[a], kFlexLinM);
      if (f.angular_sigma_rad[a] > 0.0) check(true, at, "structure.angular_flexure_tau_s", f.angular_tau_s[a], tau);
      if (f.linear_sigma_m[a] > 0.0) check(true, at, "structure.linear_flexure_tau_s", f.linear_tau_s[a], tau);
    }
    for (int kind = 0; kind < 2; ++kind) {
      const bool ang = kind == 0;
      const auto& modes = ang ? s.vibration.angular : s.vibration.linear;
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const VibrationMode& m = modes[k];
        const std::string mk = fmt::format("structure.vibration.{}[{}]", ang ? "angular" : "linear", k);
        // Sampled vibration needs a few samples per period.
        check(true, at, mk + ".frequency_hz", m.frequency_hz, Limit{1e-3, s.rate_hz / 4.0});
        check(true, at, mk + ".damping", m.damping, kDamping);
        for (int a = 0; a < 3; ++a) {
          if (ang)
            check(true, at, mk + ".sigma_arcmin", units::to_arcmin(m.sigma[a]), kVibArcmin);
          else
            check(true, at, mk + ".sigma_mg", m.sigma[a] / kMilliG_mps2, kVibMg);
        }
      }
    }
    try {
      validate_filter(s.filter, s.rate_hz, at + ".filter");
    } catch (const Error& e) {
      throw Error(src + ": " + e.what());
    }
    try {
      check_vibration_states(s);
      check_att_match(s);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}: {}", src, at, e.what()));
    }
  }
}

// ---- YAML reading ----------------------------------------------------------------------------------

namespace detail {

namespace {

const std::vector<std::string> kFilterKeys = {"model",
                                              "denoise",
                                              "match_noise",
                                              "att_match",
                                              "vibration_states",
                                              "vibration_source",
                                              "vel_rate_hz",
                                              "att_rate_hz",
                                              "propagation_step_s",
                                              "output_rate_hz",
                                              "vel_gate_nis",
                                              "att_gate_nis",
                                              "max_consecutive_rejects",
                                              "mins_wait_s",
                                              "imu_max_fill_s",
                                              "mins_max_gap_s",
                                              "convergence_arcmin",
                                              "health_hold_s"};

class InstallationReader {
 public:
  explicit InstallationReader(const YamlReader& r) : r_(r) {}

  /// What an integrator must state (no silent default for geometry, grade or structure).
  void require(const YAML::Node& n, const std::string& p, const std::vector<std::string>& keys,
               const std::string& why) const {
    for (const std::string& k : keys)
      if (!n[k]) r_.fail(n, p, fmt::format("missing key '{}' ({})", k, why));
  }

  /// A number in file units, range-checked there, returned in SI (× scale).
  double num(const YAML::Node& m, const std::string& p, const std::string& key, double cur_si, double scale,
             Limit l) const {
    if (!m[key]) return cur_si;
    const double v = r_.number(m[key], YamlReader::join(p, key));
    if (!in(v, l)) r_.fail(m[key], YamlReader::join(p, key), fmt::format("{:g} must be in {}", v, range_text(l)));
    return v * scale;
  }
  Vec3 num3(const YAML::Node& m, const std::string& p, const std::string& key, const Vec3& cur_si, double scale,
            Limit l) const {
    if (!m[key]) return cur_si;
    const Vec3 v = r_.get3(m, p, key, Vec3::Zero());
    for (int a = 0; a < 3; ++a)
      if (!in(v[a], l))
        r_.fail(m[key], YamlReader::join(p, key), fmt::format("{:g} must be in {}", v[a], range_text(l)));
    return v * scale;
  }

  void filter(const YAML::Node& n, const std::string& p, FilterSettings& f) const {
    r_.check_keys(n, p, kFilterKeys);
    f.model = r_.get_string(n, p, "model", f.model);
    if (n["model"]) {
      try {
        model_choice(f.model);
      } catch (const Error& e) {
        r_.fail(n["model"], YamlReader::join(p, "model"), e.what());
      }
    }
    if (n["match_noise"]) {
      const std::string m = r_.get_string(n, p, "match_noise", "");
      if (m != "installation" && m != "measured")
        r_.fail(n["match_noise"], YamlReader::join(p, "match_noise"),
                fmt::format("match_noise '{}': one of installation, measured", m));
      f.match_noise_measured = m == "measured";
    }
    if (n["att_match"]) {
      try {
        f.att_match = att_match_from_string(r_.get_string(n, p, "att_match", ""));
      } catch (const Error& e) {
        r_.fail(n["att_match"], YamlReader::join(p, "att_match"), e.what());
      }
    }
    if (n["vibration_states"]) {
      try {
        f.vibration_states = vibration_states_from_string(r_.get_string(n, p, "vibration_states", ""));
      } catch (const Error& e) {
        r_.fail(n["vibration_states"], YamlReader::join(p, "vibration_states"), e.what());
      }
    }
    if (n["vibration_source"]) {
      try {
        f.vibration_source = vibration_source_from_string(r_.get_string(n, p, "vibration_source", ""));
      } catch (const Error& e) {
        r_.fail(n["vibration_source"], YamlReader::join(p, "vibration_source"), e.what());
      }
    }
    if (n["denoise"]) {
      try {
        f.denoise = denoise_setting_from_string(r_.get_string(n, p, "denoise", ""));
      } catch (const Error& e) {
        r_.fail(n["denoise"], YamlReader::join(p, "denoise"), e.what());
      }
    }
    f.vel_rate_hz = num(n, p, "vel_rate_hz", f.vel_rate_hz, 1.0, {0.0, 2000.0});
    f.att_rate_hz = num(n, p, "att_rate_hz", f.att_rate_hz, 1.0, {0.0, 2000.0});
    f.propagation_step_s = num(n, p, "propagation_step_s", f.propagation_step_s, 1.0, {0.0, 1.0});
    f.output_rate_hz = num(n, p, "output_rate_hz", f.output_rate_hz, 1.0, {0.0, 2000.0});
    f.vel_gate_nis = num(n, p, "vel_gate_nis", f.vel_gate_nis, 1.0, {1e-6, 1e9});
    f.att_gate_nis = num(n, p, "att_gate_nis", f.att_gate_nis, 1.0, {1e-6, 1e9});
    f.max_consecutive_rejects = r_.get_uint32(n, p, "max_consecutive_rejects", f.max_consecutive_rejects);
    f.mins_wait_s = num(n, p, "mins_wait_s", f.mins_wait_s, 1.0, {1e-6, 1e7});
    f.imu_max_fill_s = num(n, p, "imu_max_fill_s", f.imu_max_fill_s, 1.0, {0.0, 60.0});
    f.mins_max_gap_s = num(n, p, "mins_max_gap_s", f.mins_max_gap_s, 1.0, {1e-6, 60.0});
    f.convergence_sigma_rad = num(n, p, "convergence_arcmin", f.convergence_sigma_rad, kArcminToRad, {1e-6, 600.0});
    f.health_hold_s = num(n, p, "health_hold_s", f.health_hold_s, 1.0, {0.0, 3600.0});
  }

  std::vector<VibrationMode> modes(const YAML::Node& n, const std::string& p, bool angular) const {
    if (!n.IsSequence()) r_.fail(n, p, "expected a list of modes");
    std::vector<VibrationMode> out;
    const std::string sig = angular ? "sigma_arcmin" : "sigma_mg";
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string pi = fmt::format("{}[{}]", p, i);
      r_.check_keys(n[i], pi, {"frequency_hz", "damping", sig});
      if (!n[i]["frequency_hz"] || !n[i][sig])
        r_.fail(n[i], pi, fmt::format("a mode needs 'frequency_hz' and '{}'", sig));
      VibrationMode m;
      m.frequency_hz = num(n[i], pi, "frequency_hz", 0.0, 1.0, {1e-3, 1e4});
      m.damping = num(n[i], pi, "damping", 0.1, 1.0, kDamping);
      m.sigma = angular ? num3(n[i], pi, sig, Vec3::Zero(), kArcminToRad, kVibArcmin)
                        : num3(n[i], pi, sig, Vec3::Zero(), kMilliG_mps2, kVibMg);
      out.push_back(m);
    }
    return out;
  }

  void vibration(const YAML::Node& v, const std::string& q, VibrationSpec& out) const {
    r_.check_keys(v, q, {"angular", "linear"});
    if (v["angular"]) out.angular = modes(v["angular"], YamlReader::join(q, "angular"), true);
    if (v["linear"]) out.linear = modes(v["linear"], YamlReader::join(q, "linear"), false);
  }

  void structure(const YAML::Node& n, const std::string& p, FlexureSpec& f, VibrationSpec& vib) const {
    r_.check_keys(n, p,
                  {"model", "angular_flexure_sigma_arcmin", "angular_flexure_tau_s", "linear_flexure_sigma_m",
                   "linear_flexure_tau_s", "vibration"});
    require(n, p, {"model"}, "rigid or flexible");
    const std::string model = r_.get_string(n, p, "model", "flexible");
    if (model == "rigid") {
      for (const char* k :
           {"angular_flexure_sigma_arcmin", "angular_flexure_tau_s", "linear_flexure_sigma_m", "linear_flexure_tau_s"})
        if (n[k]) r_.fail(n[k], YamlReader::join(p, k), "a rigid structure has no flexure (model: rigid)");
      f = FlexureSpec::none();
    } else if (model == "flexible") {
      require(
          n, p,
          {"angular_flexure_sigma_arcmin", "angular_flexure_tau_s", "linear_flexure_sigma_m", "linear_flexure_tau_s"},
          "a flexible structure states its flexure");
      f.angular_sigma_rad =
          num3(n, p, "angular_flexure_sigma_arcmin", f.angular_sigma_rad, kArcminToRad, kFlexAngArcmin);
      f.angular_tau_s = num3(n, p, "angular_flexure_tau_s", f.angular_tau_s, 1.0, kTauS);
      f.linear_sigma_m = num3(n, p, "linear_flexure_sigma_m", f.linear_sigma_m, 1.0, kFlexLinM);
      f.linear_tau_s = num3(n, p, "linear_flexure_tau_s", f.linear_tau_s, 1.0, kTauS);
    } else {
      r_.fail(n["model"], YamlReader::join(p, "model"),
              fmt::format("unknown structural model '{}' (rigid, flexible)", model));
    }
    if (n["vibration"]) vibration(n["vibration"], YamlReader::join(p, "vibration"), vib);
  }

  void grade(const YAML::Node& n, const std::string& q, SensorGrade& e) const {
    r_.check_keys(n, q,
                  {"accel_bias_ug", "accel_noise_ug_rthz", "gyro_bias_dph", "gyro_noise_dph_rthz",
                   "accel_scale_factor_ppm", "gyro_scale_factor_ppm", "accel_quantum_mps", "gyro_quantum_rad"});
    require(n, q, {"accel_bias_ug", "accel_noise_ug_rthz", "gyro_bias_dph", "gyro_noise_dph_rthz"},
            "the sensor grade of the data sheet");
    e.accel_bias_sigma_mps2 = num(n, q, "accel_bias_ug", e.accel_bias_sigma_mps2, kMicroG_mps2, kAccelUg);
    e.accel_noise_mps2_rthz = num(n, q, "accel_noise_ug_rthz", e.accel_noise_mps2_rthz, kMicroG_mps2, kAccelUg);
    e.gyro_bias_sigma_radps = num(n, q, "gyro_bias_dph", e.gyro_bias_sigma_radps, kDegPerHour_radps, kGyroDph);
    e.gyro_noise_radps_rthz = num(n, q, "gyro_noise_dph_rthz", e.gyro_noise_radps_rthz, kDegPerHour_radps, kGyroDph);
    e.accel_scale_sigma = num(n, q, "accel_scale_factor_ppm", e.accel_scale_sigma, 1e-6, kScalePpm);
    e.gyro_scale_sigma = num(n, q, "gyro_scale_factor_ppm", e.gyro_scale_sigma, 1e-6, kScalePpm);
    e.accel_quantum_mps = num(n, q, "accel_quantum_mps", e.accel_quantum_mps, 1.0, kQuantum);
    e.gyro_quantum_rad = num(n, q, "gyro_quantum_rad", e.gyro_quantum_rad, 1.0, kQuantum);
  }

  StationSpec station(const YAML::Node& n, const std::string& p, std::size_t index, const FilterSettings& defaults,
                      const StationSpec& base) const {
    r_.check_keys(n, p,
                  {"sensor_id", "name", "rate_hz", "lever_arm_m", "lever_arm_sigma_m", "mounting_rpy_deg",
                   "mounting_sigma_deg", "mounting_sigma_arcmin", "grade", "structure", "filter"});
    StationSpec s = base;
    s.filter = defaults;
    require(n, p, {"sensor_id"}, "the ImuSample key of its SIMU");
    require(n, p, {"rate_hz", "lever_arm_m", "lever_arm_sigma_m", "mounting_rpy_deg", "grade", "structure"},
            "from the installation drawing and the data sheet");
    if (!n["mounting_sigma_deg"] && !n["mounting_sigma_arcmin"])
      r_.fail(n, p, "missing key 'mounting_sigma_deg' or 'mounting_sigma_arcmin' (the mounting tolerance)");
    s.sensor_id = r_.get_uint32(n, p, "sensor_id", static_cast<std::uint32_t>(index + 1));
    s.name = r_.get_string(n, p, "name", fmt::format("simu{}", s.sensor_id));
    s.rate_hz = num(n, p, "rate_hz", s.rate_hz, 1.0, kRateHz);
    s.lever_arm_a_m = num3(n, p, "lever_arm_m", s.lever_arm_a_m, 1.0, kLeverArmM);
    s.lever_arm_sigma_a_m = num3(n, p, "lever_arm_sigma_m", s.lever_arm_sigma_a_m, 1.0, kLeverArmSigmaM);
    s.mounting_rpy_rad = num3(n, p, "mounting_rpy_deg", s.mounting_rpy_rad, kDegToRad, kMountingDeg);
    if (n["mounting_sigma_deg"] && n["mounting_sigma_arcmin"])
      r_.fail(n["mounting_sigma_arcmin"], YamlReader::join(p, "mounting_sigma_arcmin"),
              "give one of 'mounting_sigma_deg' and 'mounting_sigma_arcmin', not both");
    s.mounting_sigma_rad = num3(n, p, "mounting_sigma_deg", s.mounting_sigma_rad, kDegToRad, kMountingSigmaDeg);
    s.mounting_sigma_rad =
        num3(n, p, "mounting_sigma_arcmin", s.mounting_sigma_rad, kArcminToRad, {0.0, kMountingSigmaDeg.hi * 60.0});
    if (n["grade"]) grade(n["grade"], YamlReader::join(p, "grade"), s.grade);
    if (n["structure"]) structure(n["structure"], YamlReader::join(p, "structure"), s.flexure, s.vibration);
    if (n["filter"]) filter(n["filter"], YamlReader::join(p, "filter"), s.filter);
    // Checks that need the whole station (rates against the SIMU rate, τ against the sample step).
    try {
      Installation one;
      one.source = r_.source();
      one.stations = {s};
      one.validate();
    } catch (const Error& e) {
      r_.fail(n, p, e.what());
    }
    return s;
  }

  void mins(const YAML::Node& m, MinsSpec& x) const {
    r_.check_keys(m, "mins",
                  {"source_id", "rate_hz", "attitude_sigma_arcmin", "attitude_noise_arcmin", "velocity_noise_mps"});
    if (m["source_id"]) x.source_id = r_.get_uint32(m, "mins", "source_id", 0);
    x.rate_hz = num(m, "mins", "rate_hz", x.rate_hz, 1.0, kRateHz);
    x.attitude_sigma_rad = num(m, "mins", "attitude_sigma_arcmin", x.attitude_sigma_rad, kArcminToRad, kMinsAttArcmin);
    x.attitude_noise_rad = num(m, "mins", "attitude_noise_arcmin", x.attitude_noise_rad, kArcminToRad, kMinsAttArcmin);
    x.velocity_noise_mps = num(m, "mins", "velocity_noise_mps", x.velocity_noise_mps, 1.0, kMinsVelMps);
  }

 private:
  const YamlReader& r_;
};

}  // namespace

void read_structure(const YamlReader& r, const YAML::Node& n, const std::string& path, FlexureSpec& f,
                    VibrationSpec& v) {
  InstallationReader(r).structure(n, path, f, v);
}

Installation read_installation(const YamlReader& r, const YAML::Node& root, const std::string& prefix) {
  Installation inst;
  inst.source = r.source();
  const InstallationReader ir(r);
  const auto path = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  r.check_keys(root, prefix, {"name", "mins", "filter", "stations"});
  inst.name = r.get_string(root, prefix, "name", inst.name);
  if (root["mins"]) ir.mins(root["mins"], inst.mins);
  if (root["filter"]) ir.filter(root["filter"], path("filter"), inst.filter);
  const YAML::Node sl = root["stations"];
  if (!sl) r.fail(root, prefix.empty() ? "stations" : path("stations"), "missing key 'stations' (the SIMU stations)");
  if (!sl.IsSequence() || sl.size() == 0) r.fail(sl, path("stations"), "expected a non-empty list of SIMU stations");
  StationSpec base;  // struct defaults: no vibration modes unless given
  for (std::size_t i = 0; i < sl.size(); ++i)
    inst.stations.push_back(ir.station(sl[i], fmt::format("{}[{}]", path("stations"), i), i, inst.filter, base));
  try {
    inst.validate();
  } catch (const Error& e) {
    r.fail(sl, path("stations"), e.what());
  }
  return inst;
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open {}: {}", path, what, std::strerror(errno)));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(fmt::format("{}: read error in {}: {}", path, what, std::strerror(errno)));
  return ss.str();
}

}  // namespace detail

Installation parse_installation(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::YamlReader::load(yaml_text, source);
  const detail::YamlReader r(source);
  if (!root || root.IsNull()) throw Error(source + ": empty installation file (it needs 'stations')");
  return detail::read_installation(r, root, "");
}

Installation load_installation(const std::string& path) {
  return parse_installation(detail::read_text_file(path, "installation file"), path);
}

// ---- YAML writing ------------------------------------------------------------------------------------

namespace detail {

namespace {
void emit3(YAML::Emitter& e, const char* key, const Vec3& v, double scale = 1.0) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() / scale << v.y() / scale
    << v.z() / scale << YAML::EndSeq;
}

void emit_filter(YAML::Emitter& e, const FilterSettings& f) {
  e << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value << f.model;
  if (f.denoise) e << YAML::Key << "denoise" << YAML::Value << to_string(*f.denoise);
  if (f.match_noise_measured) e << YAML::Key << "match_noise" << YAML::Value << "measured";
  if (f.att_match != AttMatch::kPoint) e << YAML::Key << "att_match" << YAML::Value << to_string(f.att_match);
  if (f.vibration_states != VibrationStates::kOff)
    e << YAML::Key << "vibration_states" << YAML::Value << to_string(f.vibration_states);
  if (f.vibration_source != VibrationSource::kUnstated)
    e << YAML::Key << "vibration_source" << YAML::Value << to_string(f.vibration_source);
  e << YAML::Key << "vel_rate_hz" << YAML::Value << f.vel_rate_hz;
  e << YAML::Key << "att_rate_hz" << YAML::Value << f.att_rate_hz;
  e << YAML::Key << "propagation_step_s" << YAML::Value << f.propagation_step_s;
  e << YAML::Key << "output_rate_hz" << YAML::Value << f.output_rate_hz;
  e << YAML::Key << "vel_gate_nis" << YAML::Value << f.vel_gate_nis;
  e << YAML::Key << "att_gate_nis" << YAML::Value << f.att_gate_nis;
  e << YAML::Key << "max_consecutive_rejects" << YAML::Value << f.max_consecutive_rejects;
  e << YAML::Key << "mins_wait_s" << YAML::Value << f.mins_wait_s;
  e << YAML::Key << "imu_max_fill_s" << YAML::Value << f.imu_max_fill_s;
  e << YAML::Key << "mins_max_gap_s" << YAML::Value << f.mins_max_gap_s;
  e << YAML::Key << "convergence_arcmin" << YAML::Value << units::to_arcmin(f.convergence_sigma_rad);
  e << YAML::Key << "health_hold_s" << YAML::Value << f.health_hold_s;
  e << YAML::EndMap;
}
}  // namespace

void emit_vibration(YAML::Emitter& e, const VibrationSpec& v) {
  e << YAML::BeginMap;
  for (int kind = 0; kind < 2; ++kind) {
    const bool angular = kind == 0;
    e << YAML::Key << (angular ? "angular" : "linear") << YAML::Value << YAML::BeginSeq;
    for (const VibrationMode& m : angular ? v.angular : v.linear) {
      e << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "frequency_hz" << YAML::Value << m.frequency_hz;
      e << YAML::Key << "damping" << YAML::Value << m.damping;
      emit3(e, angular ? "sigma_arcmin" : "sigma_mg", m.sigma, angular ? kArcminToRad : kMilliG_mps2);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

void emit_flexure_keys(YAML::Emitter& e, const FlexureSpec& fx) {
  emit3(e, "angular_flexure_sigma_arcmin", fx.angular_sigma_rad, kArcminToRad);
  emit3(e, "angular_flexure_tau_s", fx.angular_tau_s);
  emit3(e, "linear_flexure_sigma_m", fx.linear_sigma_m);
  emit3(e, "linear_flexure_tau_s", fx.linear_tau_s);
}

void emit_installation(YAML::Emitter& e, const Installation& inst) {
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << inst.name;
  e << YAML::Key << "mins" << YAML::Value << YAML::BeginMap;
  if (inst.mins.source_id) e << YAML::Key << "source_id" << YAML::Value << *inst.mins.source_id;
  e << YAML::Key << "rate_hz" << YAML::Value << inst.mins.rate_hz;
  e << YAML::Key << "attitude_sigma_arcmin" << YAML::Value << units::to_arcmin(inst.mins.attitude_sigma_rad);
  e << YAML::Key << "attitude_noise_arcmin" << YAML::Value << units::to_arcmin(inst.mins.attitude_noise_rad);
  e << YAML::Key << "velocity_noise_mps" << YAML::Value << inst.mins.velocity_noise_mps;
  e << YAML::EndMap;
  e << YAML::Key << "filter" << YAML::Value;
  emit_filter(e, inst.filter);
  e << YAML::Key << "stations" << YAML::Value << YAML::BeginSeq;
  for (const StationSpec& s : inst.stations) {
    e << YAML::BeginMap;
    e << YAML::Key << "sensor_id" << YAML::Value << s.sensor_id;
    e << YAML::Key << "name" << YAML::Value << s.name;
    e << YAML::Key << "rate_hz" << YAML::Value << s.rate_hz;
    emit3(e, "lever_arm_m", s.lever_arm_a_m);
    emit3(e, "lever_arm_sigma_m", s.lever_arm_sigma_a_m);
    emit3(e, "mounting_rpy_deg", s.mounting_rpy_rad, kDegToRad);
    emit3(e, "mounting_sigma_deg", s.mounting_sigma_rad, kDegToRad);
    const SensorGrade& g = s.grade;
    e << YAML::Key << "grade" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "accel_bias_ug" << YAML::Value << g.accel_bias_sigma_mps2 / kMicroG_mps2;
    e << YAML::Key << "accel_noise_ug_rthz" << YAML::Value << g.accel_noise_mps2_rthz / kMicroG_mps2;
    e << YAML::Key << "gyro_bias_dph" << YAML::Value << g.gyro_bias_sigma_radps / kDegPerHour_radps;
    e << YAML::Key << "gyro_noise_dph_rthz" << YAML::Value << g.gyro_noise_radps_rthz / kDegPerHour_radps;
    e << YAML::Key << "accel_scale_factor_ppm" << YAML::Value << g.accel_scale_sigma / 1e-6;
    e << YAML::Key << "gyro_scale_factor_ppm" << YAML::Value << g.gyro_scale_sigma / 1e-6;
    e << YAML::Key << "accel_quantum_mps" << YAML::Value << g.accel_quantum_mps;
    e << YAML::Key << "gyro_quantum_rad" << YAML::Value << g.gyro_quantum_rad;
    e << YAML::EndMap;
    e << YAML::Key << "structure" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "model" << YAML::Value << (s.flexure.rigid() ? "rigid" : "flexible");
    if (!s.flexure.rigid()) emit_flexure_keys(e, s.flexure);
    e << YAML::Key << "vibration" << YAML::Value;
    emit_vibration(e, s.vibration);
    e << YAML::EndMap;
    e << YAML::Key << "filter" << YAML::Value;
    emit_filter(e, s.filter);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
}

}  // namespace detail

std::string installation_to_yaml(const Installation& inst) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  detail::emit_installation(e, inst);
  return std::string(e.c_str()) + "\n";
}

}  // namespace tadds::config
