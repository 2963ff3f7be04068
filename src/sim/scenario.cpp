// Scenario defaults (the paper's conditions), validation, and the YAML file format.
#include "tadds/sim/scenario.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "installation_yaml.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/limits.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"

namespace tadds::sim {

using units::kArcminToRad;
using units::kDegPerHour_radps;
using units::kDegToRad;
using units::kMicroG_mps2;

Mat3 SimuSpec::c_ab_nominal() const {
  return core::euler_to_dcm(mounting_rpy_rad).transpose();
}

SensorSpec SensorSpec::of(const config::SensorGrade& g) {
  SensorSpec s;
  s.accel_bias_sigma_mps2 = g.accel_bias_sigma_mps2;
  s.accel_noise_mps2_rthz = g.accel_noise_mps2_rthz;
  s.gyro_bias_sigma_radps = g.gyro_bias_sigma_radps;
  s.gyro_noise_radps_rthz = g.gyro_noise_radps_rthz;
  s.accel_scale_sigma = g.accel_scale_sigma;
  s.gyro_scale_sigma = g.gyro_scale_sigma;
  s.accel_quantum_mps = g.accel_quantum_mps;
  s.gyro_quantum_rad = g.gyro_quantum_rad;
  return s;
}

SimuSpec resolve_station(const config::StationSpec& st, const StationTruth* t) {
  SimuSpec s;
  s.sensor_id = st.sensor_id;
  s.name = st.name;
  s.rate_hz = st.rate_hz;
  s.lever_arm_m = st.lever_arm_a_m;
  s.mounting_rpy_rad = st.mounting_rpy_rad;
  s.sensors = SensorSpec::of(st.grade);
  s.flexure = st.flexure;
  s.vibration = st.vibration;
  s.misalignment_sigma_rad = st.mounting_sigma_rad;
  s.lever_arm_error_sigma_m = st.lever_arm_sigma_a_m;
  if (t == nullptr) return s;
  s.time_offset_s = t->time_offset_s;
  if (t->misalignment_rad) {
    s.misalignment_rad = *t->misalignment_rad;
    s.misalignment_sigma_rad.setZero();
  }
  if (t->lever_arm_error_m) {
    s.lever_arm_error_m = *t->lever_arm_error_m;
    s.lever_arm_error_sigma_m.setZero();
  }
  if (t->sensors) s.sensors = *t->sensors;
  if (t->flexure) s.flexure = *t->flexure;
  if (t->vibration) s.vibration = *t->vibration;
  return s;
}

void add_station(Scenario& s, const config::StationSpec& station, const StationTruth& truth) {
  StationTruth t = truth;
  t.sensor_id = station.sensor_id;
  s.installation.stations.push_back(station);
  s.simu.push_back(resolve_station(station, &t));
}

std::size_t Scenario::station_index(std::uint32_t sensor_id) const {
  for (std::size_t i = 0; i < simu.size(); ++i)
    if (simu[i].sensor_id == sensor_id) return i;
  std::string ids;
  for (const auto& u : simu) ids += (ids.empty() ? "" : ", ") + std::to_string(u.sensor_id);
  throw Error(fmt::format("scenario {}: no SIMU station with sensor_id {} (it has sensor_id {})", source, sensor_id,
                          ids.empty() ? "none" : ids));
}

Scenario default_scenario() {
  Scenario s;
  s.name = "c_manoeuvre";
  s.source = "built-in default_scenario()";
  s.seed = 1;
  s.flight = c_manoeuvre_plan();
  s.installation = config::default_installation();
  s.mins.rate_hz = s.installation.mins.rate_hz;
  StationTruth t;
  t.sensor_id = 1;
  t.misalignment_rad = Vec3(0.5, 1.0, 1.0) * kDegToRad;  // the paper's roll, pitch, yaw
  s.simu = {resolve_station(s.installation.stations[0], &t)};
  return s;
}

// ---- validation ----------------------------------------------------------------------------------

void Scenario::validate() const {
  auto fail = [this](const std::string& what) { throw Error(fmt::format("scenario {}: {}", source, what)); };
  try {
    flight.validate();
  } catch (const Error& e) {
    fail(e.what());
  }
  auto finite3 = [](const Vec3& v) { return v.allFinite(); };
  if (!(mins.rate_hz > 0.0 && mins.rate_hz <= 2000.0)) fail("mins.rate_hz must be in (0, 2000]");
  // The simulator holds every sample of a run in memory: its size follows from the durations and
  // the fastest rate, and is checked before any is taken (core/limits.hpp).
  double rate_hz = mins.rate_hz;
  std::string rate_of = "mins.rate_hz";
  for (const SimuSpec& st : simu)
    if (st.rate_hz > rate_hz) {
      rate_hz = st.rate_hz;
      rate_of = fmt::format("the rate_hz of sensor {}", st.sensor_id);
    }
  double t_end = 0.0;
  for (std::size_t k = 0; k < flight.segments.size(); ++k) {
    t_end += flight.segments[k].duration_s;
    if (t_end * rate_hz > core::limits::kMaxSimulatedSamples)
      fail(
          fmt::format("flight.segments[{}] (duration_s {:g}) brings the flight to {:g} s, {:.3g} samples at {} "
                      "({:g} Hz): more than the simulator's limit of {:.3g} samples per sensor and run "
                      "(core/limits.hpp kMaxSimulatedSamples); shorten the flight or lower the rate",
                      k, flight.segments[k].duration_s, t_end, t_end * rate_hz, rate_of, rate_hz,
                      core::limits::kMaxSimulatedSamples));
  }
  const MinsErrors& me = mins.errors;
  if (!finite3(me.attitude_bias_rad) || !finite3(me.velocity_bias_mps)) fail("mins.errors: biases must be finite");
  for (double v :
       {me.attitude_noise_rad, me.velocity_noise_mps, me.position_noise_m, me.rate_noise_radps, me.accel_noise_mps2})
    if (!(v >= 0.0) || !std::isfinite(v)) fail("mins.errors: noise levels must be finite and >= 0");
  try {
    installation.validate();
  } catch (const Error& e) {
    fail(e.what());
  }
  if (simu.size() != installation.stations.size())
    fail(fmt::format("{} simulated stations for the installation's {}", simu.size(), installation.stations.size()));
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < simu.size(); ++i) {
    if (simu[i].sensor_id != installation.stations[i].sensor_id)
      fail(fmt::format("simulated station {} has sensor_id {}, the installation's station {} has {}", i,
                       simu[i].sensor_id, i, installation.stations[i].sensor_id));
    const SimuSpec& s = simu[i];
    const std::string at = fmt::format("truth of station {} (sensor_id {})", i, s.sensor_id);
    if (!ids.insert(s.sensor_id).second) fail(at + ": sensor_id is not unique");
    if (!(s.rate_hz > 0.0 && s.rate_hz <= 2000.0)) fail(at + ": rate_hz must be in (0, 2000]");
    if (!(s.time_offset_s >= 0.0 && s.time_offset_s < 1.0 / s.rate_hz))
      fail(at + ": time_offset_s must be in [0, 1/rate)");
    if (!finite3(s.lever_arm_m) || !finite3(s.lever_arm_error_m) || !finite3(s.mounting_rpy_rad) ||
        !finite3(s.misalignment_rad))
      fail(at + ": lever arm, mounting and misalignment must be finite");
    if (s.lever_arm_m.norm() > 100.0) fail(at + ": lever_arm_m longer than 100 m");
    if (s.misalignment_rad.norm() > 10.0 * kDegToRad) fail(at + ": misalignment above 10° is not a small angle");
    if (!(s.lever_arm_error_sigma_m.minCoeff() >= 0.0) || !(s.misalignment_sigma_rad.minCoeff() >= 0.0) ||
        !finite3(s.lever_arm_error_sigma_m) || !finite3(s.misalignment_sigma_rad))
      fail(at + ": sigmas must be finite and >= 0");
    const SensorSpec& ss = s.sensors;
    for (double v :
         {ss.accel_bias_sigma_mps2, ss.accel_noise_mps2_rthz, ss.gyro_bias_sigma_radps, ss.gyro_noise_radps_rthz,
          ss.accel_scale_sigma, ss.gyro_scale_sigma, ss.accel_quantum_mps, ss.gyro_quantum_rad})
      if (!(v >= 0.0) || !std::isfinite(v)) fail(at + ": sensor error levels must be finite and >= 0");
    if ((ss.accel_bias_mps2 && !finite3(*ss.accel_bias_mps2)) || (ss.gyro_bias_radps && !finite3(*ss.gyro_bias_radps)))
      fail(at + ": fixed biases must be finite");
    for (const ChannelDisturbance* d : {&ss.disturbance.gyro, &ss.disturbance.accel}) {
      const double max_si =
          d == &ss.disturbance.gyro ? core::limits::kMaxRate_radps : core::limits::kMaxSpecificForce_mps2;
      for (const auto& t : d->tones)
        if (!(t.frequency_hz > 0.0 && t.frequency_hz <= s.rate_hz / 2.0) || !(t.amplitude.minCoeff() >= 0.0) ||
            !(t.amplitude.maxCoeff() <= max_si))
          fail(at +
               ": sensor disturbance tones need a frequency in (0, rate/2] and amplitudes within the physical limits");
      for (const auto& b : d->bands)
        if (!(b.lo_hz >= 0.0 && b.hi_hz > b.lo_hz && b.hi_hz <= s.rate_hz / 2.0) || !(b.rms.minCoeff() >= 0.0) ||
            !(b.rms.maxCoeff() <= max_si))
          fail(at + ": sensor disturbance bands need 0 <= lo_hz < hi_hz <= rate/2 and rms within the physical limits");
    }
    const FlexureSpec& f = s.flexure;
    for (int ax = 0; ax < 3; ++ax) {
      if (!(f.angular_sigma_rad[ax] >= 0.0) || !(f.linear_sigma_m[ax] >= 0.0))
        fail(at + ": flexure sigma must be >= 0");
      if (f.angular_sigma_rad[ax] > 0.0 && !(f.angular_tau_s[ax] >= 4.0 / s.rate_hz && f.angular_tau_s[ax] < 1e4))
        fail(at + ": flexure angular_tau_s must be at least 4 sample intervals");
      if (f.linear_sigma_m[ax] > 0.0 && !(f.linear_tau_s[ax] >= 4.0 / s.rate_hz && f.linear_tau_s[ax] < 1e4))
        fail(at + ": flexure linear_tau_s must be at least 4 sample intervals");
    }
    if (f.angular_sigma_rad.maxCoeff() > 5.0 * kDegToRad) fail(at + ": angular flexure above 5° is not a small angle");
    for (const auto* modes : {&s.vibration.angular, &s.vibration.linear})
      for (const VibrationMode& m : *modes) {
        // The Hermite path between grid points needs a few samples per period.
        if (!(m.frequency_hz > 0.0 && m.frequency_hz <= s.rate_hz / 4.0))
          fail(at +
               fmt::format(": vibration frequency_hz {} must be in (0, rate/4 = {}]", m.frequency_hz, s.rate_hz / 4.0));
        if (!(m.damping > 0.0 && m.damping <= 5.0)) fail(at + ": vibration damping must be in (0, 5]");
        if (!(m.sigma.minCoeff() >= 0.0) || !finite3(m.sigma)) fail(at + ": vibration sigma must be >= 0");
      }
  }
}

// ---- YAML reading ----------------------------------------------------------------------------------

namespace {

using config::detail::YamlReader;

class Reader {
 public:
  explicit Reader(const YamlReader& r) : r_(r) {}

  Segment segment(const YAML::Node& n, const std::string& p) const {
    r_.expect_map(n, p);
    const YAML::Node t = n["type"];
    if (!t) r_.fail(n, p, "missing key 'type' (straight, turn, climb, speed, wing_rock, s_weave)");
    const std::string type = r_.get_string(n, p, "type", "");
    Segment s;
    auto need = [&](const std::string& key) {
      if (!n[key]) r_.fail(n, p, fmt::format("a {} segment needs '{}'", type, key));
      return r_.get(n, p, key, 0.0);
    };
    if (type == "straight") {
      r_.check_keys(n, p, {"type", "duration_s"});
      s.type = Segment::Type::kStraight;
      s.duration_s = need("duration_s");
    } else if (type == "turn") {
      r_.check_keys(n, p, {"type", "turn_rate_dps", "heading_change_deg", "duration_s", "roll_s"});
      s.type = Segment::Type::kTurn;
      s.turn_rate_radps = need("turn_rate_dps") * kDegToRad;
      s.roll_s = r_.get(n, p, "roll_s", 3.0);
      const bool by_heading = static_cast<bool>(n["heading_change_deg"]), by_time = static_cast<bool>(n["duration_s"]);
      if (by_heading == by_time) r_.fail(n, p, "a turn needs exactly one of 'heading_change_deg' and 'duration_s'");
      if (by_heading) {
        const double dpsi = r_.get(n, p, "heading_change_deg", 0.0) * kDegToRad;
        if (!(dpsi > 0.0))
          r_.fail(n["heading_change_deg"], YamlReader::join(p, "heading_change_deg"),
                  "must be > 0 (the sign of turn_rate_dps gives the direction)");
        if (!(std::abs(s.turn_rate_radps) > 0.0))
          r_.fail(n["turn_rate_dps"], YamlReader::join(p, "turn_rate_dps"), "must not be 0 in a turn by heading");
        s.duration_s = dpsi / std::abs(s.turn_rate_radps) + s.roll_s;
      } else {
        s.duration_s = r_.get(n, p, "duration_s", 0.0);
      }
    } else if (type == "climb") {
      r_.check_keys(n, p, {"type", "flight_path_deg", "transition_s", "duration_s"});
      s.type = Segment::Type::kClimb;
      s.flight_path_rad = need("flight_path_deg") * kDegToRad;
      s.transition_s = r_.get(n, p, "transition_s", 3.0);
      s.duration_s = need("duration_s");
    } else if (type == "speed") {
      r_.check_keys(n, p, {"type", "speed_mps", "duration_s"});
      s.type = Segment::Type::kSpeed;
      s.speed_mps = need("speed_mps");
      s.duration_s = need("duration_s");
    } else if (type == "wing_rock") {
      r_.check_keys(n, p, {"type", "amplitude_deg", "frequency_hz", "cycles"});
      s.type = Segment::Type::kWingRock;
      s.amplitude_rad = need("amplitude_deg") * kDegToRad;
      s.frequency_hz = need("frequency_hz");
      s.cycles = r_.get_int(n, p, "cycles", 0);
      if (!(s.frequency_hz > 0.0)) r_.fail(n, p, "frequency_hz must be > 0");
      s.duration_s = s.cycles / s.frequency_hz;
    } else if (type == "s_weave") {
      r_.check_keys(n, p, {"type", "turn_rate_dps", "period_s", "cycles"});
      s.type = Segment::Type::kSWeave;
      s.turn_rate_radps = need("turn_rate_dps") * kDegToRad;
      s.period_s = need("period_s");
      s.cycles = r_.get_int(n, p, "cycles", 0);
      s.duration_s = s.cycles * s.period_s;
    } else {
      r_.fail(t, YamlReader::join(p, "type"),
              fmt::format("unknown segment type '{}' (straight, turn, climb, speed, wing_rock, s_weave)", type));
    }
    return s;
  }

  /// One channel's sensor-level disturbance: tones and bands, amplitudes in `unit` (dps or mps2,
  /// times `scale` to SI), each checked against the physical limit and the Nyquist frequency.
  ChannelDisturbance disturbance(const YAML::Node& n, const std::string& p, const std::string& unit, double scale,
                                 double max_si, double rate_hz) const {
    r_.check_keys(n, p, {"tones", "bands"});
    ChannelDisturbance d;
    const auto amplitude = [&](const YAML::Node& m, const std::string& q, const std::string& key) {
      if (!m[key]) r_.fail(m, q, "missing key '" + key + "'");
      const Vec3 v = r_.get3(m, q, key, Vec3::Zero()) * scale;
      if (!(v.minCoeff() >= 0.0) || !(v.maxCoeff() <= max_si))
        r_.fail(m[key], YamlReader::join(q, key),
                fmt::format("must be in [0, {:g}] {} per axis", max_si / scale, unit == "dps" ? "deg/s" : "m/s^2"));
      return v;
    };
    const auto frequency = [&](const YAML::Node& m, const std::string& q, const std::string& key, bool zero_ok) {
      if (!m[key]) r_.fail(m, q, "missing key '" + key + "'");
      const double f = r_.get(m, q, key, 0.0);
      if (!((zero_ok ? f >= 0.0 : f > 0.0) && f <= rate_hz / 2.0))
        r_.fail(m[key], YamlReader::join(q, key),
                fmt::format("{:g} Hz must be in {}0, rate/2 = {:g}] Hz (what the SIMU's samples can carry)", f,
                            zero_ok ? "[" : "(", rate_hz / 2.0));
      return f;
    };
    if (const YAML::Node tl = n["tones"]) {
      if (!tl.IsSequence())
        r_.fail(tl, YamlReader::join(p, "tones"), "expected a list of {frequency_hz, amplitude_" + unit + "}");
      for (std::size_t i = 0; i < tl.size(); ++i) {
        const std::string q = fmt::format("{}.tones[{}]", p, i);
        r_.check_keys(tl[i], q, {"frequency_hz", "amplitude_" + unit});
        ChannelDisturbance::Tone t;
        t.frequency_hz = frequency(tl[i], q, "frequency_hz", false);
        t.amplitude = amplitude(tl[i], q, "amplitude_" + unit);
        d.tones.push_back(t);
      }
    }
    if (const YAML::Node bl = n["bands"]) {
      if (!bl.IsSequence())
        r_.fail(bl, YamlReader::join(p, "bands"), "expected a list of {lo_hz, hi_hz, rms_" + unit + "}");
      for (std::size_t i = 0; i < bl.size(); ++i) {
        const std::string q = fmt::format("{}.bands[{}]", p, i);
        r_.check_keys(bl[i], q, {"lo_hz", "hi_hz", "rms_" + unit});
        ChannelDisturbance::Band b;
        b.lo_hz = frequency(bl[i], q, "lo_hz", true);
        b.hi_hz = frequency(bl[i], q, "hi_hz", false);
        if (!(b.hi_hz > b.lo_hz)) r_.fail(bl[i]["hi_hz"], q + ".hi_hz", "must be above lo_hz");
        b.rms = amplitude(bl[i], q, "rms_" + unit);
        d.bands.push_back(b);
      }
    }
    return d;
  }

  StationTruth truth(const YAML::Node& n, const std::string& p, const config::Installation& inst) const {
    r_.check_keys(n, p,
                  {"sensor_id", "time_offset_s", "misalignment_deg", "lever_arm_error_m", "sensors",
                   "sensor_disturbance", "structure"});
    if (!n["sensor_id"]) r_.fail(n, p, "missing key 'sensor_id' (the installation station this truth belongs to)");
    StationTruth t;
    t.sensor_id = r_.get_uint32(n, p, "sensor_id", 0);
    const config::StationSpec* st = inst.find(t.sensor_id);
    if (!st)
      r_.fail(n["sensor_id"], YamlReader::join(p, "sensor_id"),
              fmt::format("the installation {} has no station {} (it has sensor_id {})", inst.source, t.sensor_id,
                          fmt::join(inst.sensor_ids(), ", ")));
    t.time_offset_s = r_.get(n, p, "time_offset_s", 0.0);
    if (!(t.time_offset_s >= 0.0 && t.time_offset_s < 1.0 / st->rate_hz))
      r_.fail(n["time_offset_s"], YamlReader::join(p, "time_offset_s"),
              fmt::format("{:g} must be in [0, 1/rate = {:g}) s", t.time_offset_s, 1.0 / st->rate_hz));
    if (n["misalignment_deg"]) {
      t.misalignment_rad = r_.get3(n, p, "misalignment_deg", Vec3::Zero()) * kDegToRad;
      if (t.misalignment_rad->norm() > 10.0 * kDegToRad)
        r_.fail(n["misalignment_deg"], YamlReader::join(p, "misalignment_deg"),
                "above 10° is not a small angle (the error model is a small-angle one)");
    }
    if (n["lever_arm_error_m"]) {
      t.lever_arm_error_m = r_.get3(n, p, "lever_arm_error_m", Vec3::Zero());
      if (t.lever_arm_error_m->norm() > 10.0)
        r_.fail(n["lever_arm_error_m"], YamlReader::join(p, "lever_arm_error_m"), "longer than 10 m");
    }
    if (const YAML::Node ss = n["sensors"]) {
      const std::string q = YamlReader::join(p, "sensors");
      r_.check_keys(ss, q,
                    {"accel_bias_ug", "accel_bias_value_ug", "accel_noise_ug_rthz", "gyro_bias_dph",
                     "gyro_bias_value_dph", "gyro_noise_dph_rthz", "accel_scale_factor_ppm", "gyro_scale_factor_ppm",
                     "accel_quantum_mps", "gyro_quantum_rad"});
      SensorSpec e = SensorSpec::of(st->grade);
      e.accel_bias_sigma_mps2 = r_.getu(ss, q, "accel_bias_ug", e.accel_bias_sigma_mps2, kMicroG_mps2);
      e.accel_noise_mps2_rthz = r_.getu(ss, q, "accel_noise_ug_rthz", e.accel_noise_mps2_rthz, kMicroG_mps2);
      e.gyro_bias_sigma_radps = r_.getu(ss, q, "gyro_bias_dph", e.gyro_bias_sigma_radps, kDegPerHour_radps);
      e.gyro_noise_radps_rthz = r_.getu(ss, q, "gyro_noise_dph_rthz", e.gyro_noise_radps_rthz, kDegPerHour_radps);
      if (auto v = r_.get3_opt(ss, q, "accel_bias_value_ug")) e.accel_bias_mps2 = *v * kMicroG_mps2;
      if (auto v = r_.get3_opt(ss, q, "gyro_bias_value_dph")) e.gyro_bias_radps = *v * kDegPerHour_radps;
      e.accel_scale_sigma = r_.getu(ss, q, "accel_scale_factor_ppm", e.accel_scale_sigma, 1e-6);
      e.gyro_scale_sigma = r_.getu(ss, q, "gyro_scale_factor_ppm", e.gyro_scale_sigma, 1e-6);
      e.accel_quantum_mps = r_.get(ss, q, "accel_quantum_mps", e.accel_quantum_mps);
      e.gyro_quantum_rad = r_.get(ss, q, "gyro_quantum_rad", e.gyro_quantum_rad);
      t.sensors = e;
    }
    if (const YAML::Node sd = n["sensor_disturbance"]) {
      const std::string q = YamlReader::join(p, "sensor_disturbance");
      r_.check_keys(sd, q, {"gyro", "accel"});
      SensorSpec e = t.sensors ? *t.sensors : SensorSpec::of(st->grade);
      if (sd["gyro"])
        e.disturbance.gyro = disturbance(sd["gyro"], YamlReader::join(q, "gyro"), "dps", kDegToRad,
                                         core::limits::kMaxRate_radps, st->rate_hz);
      if (sd["accel"])
        e.disturbance.accel = disturbance(sd["accel"], YamlReader::join(q, "accel"), "mps2", 1.0,
                                          core::limits::kMaxSpecificForce_mps2, st->rate_hz);
      t.sensors = e;
    }
    if (const YAML::Node x = n["structure"]) {
      FlexureSpec f = st->flexure;
      VibrationSpec v = st->vibration;
      config::detail::read_structure(r_, x, YamlReader::join(p, "structure"), f, v);
      t.flexure = f;
      t.vibration = v;
    }
    return t;
  }

  Scenario scenario(const YAML::Node& root) const {
    Scenario s = default_scenario();
    s.source = r_.source();
    if (!root || root.IsNull()) return s;  // an empty file is the default scenario
    r_.check_keys(root, "", {"name", "seed", "installation", "start", "flight", "mins", "truth"});
    s.name = r_.get_string(root, "", "name", s.name);
    s.seed = r_.get_uint(root, "", "seed", s.seed);
    std::vector<StationTruth> truths;
    if (const YAML::Node in = root["installation"]) {
      if (in.IsScalar()) {
        // A path, relative to the scenario file's directory.
        std::filesystem::path ip(in.Scalar());
        if (ip.is_relative()) ip = std::filesystem::path(r_.source()).parent_path() / ip;
        try {
          s.installation = config::load_installation(ip.lexically_normal().string());
        } catch (const Error& e) {
          r_.fail(in, "installation", e.what());
        }
      } else {
        s.installation = config::detail::read_installation(r_, in, "installation");
      }
    } else {
      // The built-in installation keeps the built-in truth (the paper's misalignment).
      truths.push_back(StationTruth{});
      truths.back().misalignment_rad = s.simu[0].misalignment_rad;
    }
    if (const YAML::Node st = root["start"]) {
      r_.check_keys(st, "start", {"time_s", "lat_deg", "lon_deg", "h_m", "heading_deg", "speed_mps"});
      FlightStart& f = s.flight.start;
      f.time_s = r_.get(st, "start", "time_s", f.time_s);
      f.lat_rad = r_.getu(st, "start", "lat_deg", f.lat_rad, kDegToRad);
      f.lon_rad = r_.getu(st, "start", "lon_deg", f.lon_rad, kDegToRad);
      f.h_m = r_.get(st, "start", "h_m", f.h_m);
      f.heading_rad = r_.getu(st, "start", "heading_deg", f.heading_rad, kDegToRad);
      f.speed_mps = r_.get(st, "start", "speed_mps", f.speed_mps);
    }
    if (const YAML::Node fl = root["flight"]) {
      r_.check_keys(fl, "flight", {"angle_of_attack_deg", "segments"});
      s.flight.angle_of_attack_rad =
          r_.getu(fl, "flight", "angle_of_attack_deg", s.flight.angle_of_attack_rad, kDegToRad);
      if (const YAML::Node segs = fl["segments"]) {
        if (!segs.IsSequence() || segs.size() == 0) r_.fail(segs, "flight.segments", "expected a non-empty list");
        s.flight.segments.clear();
        for (std::size_t i = 0; i < segs.size(); ++i)
          s.flight.segments.push_back(segment(segs[i], fmt::format("flight.segments[{}]", i)));
      }
    }
    s.mins = MinsSpec{};
    s.mins.rate_hz = s.installation.mins.rate_hz;
    if (const YAML::Node m = root["mins"]) {
      r_.check_keys(m, "mins", {"imu_output", "errors"});
      s.mins.imu_output = r_.get_bool(m, "mins", "imu_output", s.mins.imu_output);
      if (const YAML::Node e = m["errors"]) {
        const std::string q = "mins.errors";
        r_.check_keys(e, q,
                      {"attitude_bias_deg", "attitude_noise_deg", "velocity_bias_mps", "velocity_noise_mps",
                       "position_noise_m", "rate_noise_dps", "accel_noise_ug"});
        MinsErrors& x = s.mins.errors;
        x.attitude_bias_rad = r_.get3u(e, q, "attitude_bias_deg", x.attitude_bias_rad, kDegToRad);
        x.attitude_noise_rad = r_.getu(e, q, "attitude_noise_deg", x.attitude_noise_rad, kDegToRad);
        x.velocity_bias_mps = r_.get3(e, q, "velocity_bias_mps", x.velocity_bias_mps);
        x.velocity_noise_mps = r_.get(e, q, "velocity_noise_mps", x.velocity_noise_mps);
        x.position_noise_m = r_.get(e, q, "position_noise_m", x.position_noise_m);
        x.rate_noise_radps = r_.getu(e, q, "rate_noise_dps", x.rate_noise_radps, kDegToRad);
        x.accel_noise_mps2 = r_.getu(e, q, "accel_noise_ug", x.accel_noise_mps2, kMicroG_mps2);
      }
    }
    if (const YAML::Node tl = root["truth"]) {
      if (!tl.IsSequence()) r_.fail(tl, "truth", "expected a list of station truths ([] for none)");
      truths.clear();
      std::set<std::uint32_t> seen;
      for (std::size_t i = 0; i < tl.size(); ++i) {
        const std::string p = fmt::format("truth[{}]", i);
        truths.push_back(truth(tl[i], p, s.installation));
        if (!seen.insert(truths.back().sensor_id).second)
          r_.fail(tl[i]["sensor_id"], p + ".sensor_id", "a second truth for the same station");
      }
    }
    s.simu.clear();
    for (const config::StationSpec& st : s.installation.stations) {
      const StationTruth* t = nullptr;
      for (const StationTruth& x : truths)
        if (x.sensor_id == st.sensor_id) t = &x;
      s.simu.push_back(resolve_station(st, t));
    }
    return s;
  }

 private:
  const YamlReader& r_;
};

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = YamlReader::load(yaml_text, source);
  const YamlReader r(source);
  Scenario s = Reader(r).scenario(root);
  s.validate();
  return s;
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(config::detail::read_text_file(path, "scenario file"), path);
}

// ---- YAML writing ------------------------------------------------------------------------------------

namespace {

void emit3(YAML::Emitter& e, const char* key, const Vec3& v, double scale = 1.0) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() / scale << v.y() / scale
    << v.z() / scale << YAML::EndSeq;
}

void emit_disturbance(YAML::Emitter& e, const char* key, const ChannelDisturbance& d, const std::string& unit,
                      double scale) {
  if (d.empty()) return;
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  if (!d.tones.empty()) {
    e << YAML::Key << "tones" << YAML::Value << YAML::BeginSeq;
    for (const auto& t : d.tones) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "frequency_hz" << YAML::Value << t.frequency_hz;
      emit3(e, ("amplitude_" + unit).c_str(), t.amplitude, scale);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  if (!d.bands.empty()) {
    e << YAML::Key << "bands" << YAML::Value << YAML::BeginSeq;
    for (const auto& b : d.bands) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "lo_hz" << YAML::Value << b.lo_hz << YAML::Key << "hi_hz"
        << YAML::Value << b.hi_hz;
      emit3(e, ("rms_" + unit).c_str(), b.rms, scale);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "installation" << YAML::Value;
  config::detail::emit_installation(e, s.installation);
  const FlightStart& f = s.flight.start;
  e << YAML::Key << "start" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "time_s" << YAML::Value << f.time_s;
  e << YAML::Key << "lat_deg" << YAML::Value << f.lat_rad / kDegToRad;
  e << YAML::Key << "lon_deg" << YAML::Value << f.lon_rad / kDegToRad;
  e << YAML::Key << "h_m" << YAML::Value << f.h_m;
  e << YAML::Key << "heading_deg" << YAML::Value << f.heading_rad / kDegToRad;
  e << YAML::Key << "speed_mps" << YAML::Value << f.speed_mps;
  e << YAML::EndMap;
  e << YAML::Key << "flight" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "angle_of_attack_deg" << YAML::Value << s.flight.angle_of_attack_rad / kDegToRad;
  e << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (const Segment& g : s.flight.segments) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value << Segment::type_name(g.type);
    switch (g.type) {
      case Segment::Type::kStraight:
        e << YAML::Key << "duration_s" << YAML::Value << g.duration_s;
        break;
      case Segment::Type::kTurn:
        e << YAML::Key << "turn_rate_dps" << YAML::Value << g.turn_rate_radps / kDegToRad;
        e << YAML::Key << "duration_s" << YAML::Value << g.duration_s;
        e << YAML::Key << "roll_s" << YAML::Value << g.roll_s;
        break;
      case Segment::Type::kClimb:
        e << YAML::Key << "flight_path_deg" << YAML::Value << g.flight_path_rad / kDegToRad;
        e << YAML::Key << "transition_s" << YAML::Value << g.transition_s;
        e << YAML::Key << "duration_s" << YAML::Value << g.duration_s;
        break;
      case Segment::Type::kSpeed:
        e << YAML::Key << "speed_mps" << YAML::Value << g.speed_mps;
        e << YAML::Key << "duration_s" << YAML::Value << g.duration_s;
        break;
      case Segment::Type::kWingRock:
        e << YAML::Key << "amplitude_deg" << YAML::Value << g.amplitude_rad / kDegToRad;
        e << YAML::Key << "frequency_hz" << YAML::Value << g.frequency_hz;
        e << YAML::Key << "cycles" << YAML::Value << g.cycles;
        break;
      case Segment::Type::kSWeave:
        e << YAML::Key << "turn_rate_dps" << YAML::Value << g.turn_rate_radps / kDegToRad;
        e << YAML::Key << "period_s" << YAML::Value << g.period_s;
        e << YAML::Key << "cycles" << YAML::Value << g.cycles;
        break;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  const MinsErrors& me = s.mins.errors;
  e << YAML::Key << "mins" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "imu_output" << YAML::Value << s.mins.imu_output;
  e << YAML::Key << "errors" << YAML::Value << YAML::BeginMap;
  emit3(e, "attitude_bias_deg", me.attitude_bias_rad, kDegToRad);
  e << YAML::Key << "attitude_noise_deg" << YAML::Value << me.attitude_noise_rad / kDegToRad;
  emit3(e, "velocity_bias_mps", me.velocity_bias_mps);
  e << YAML::Key << "velocity_noise_mps" << YAML::Value << me.velocity_noise_mps;
  e << YAML::Key << "position_noise_m" << YAML::Value << me.position_noise_m;
  e << YAML::Key << "rate_noise_dps" << YAML::Value << me.rate_noise_radps / kDegToRad;
  e << YAML::Key << "accel_noise_ug" << YAML::Value << me.accel_noise_mps2 / kMicroG_mps2;
  e << YAML::EndMap << YAML::EndMap;
  e << YAML::Key << "truth" << YAML::Value << YAML::BeginSeq;
  for (const SimuSpec& u : s.simu) {
    e << YAML::BeginMap;
    e << YAML::Key << "sensor_id" << YAML::Value << u.sensor_id;
    e << YAML::Key << "time_offset_s" << YAML::Value << u.time_offset_s;
    // A part with a random share is drawn from the installation's tolerance: only fixed ones are written.
    if (u.misalignment_sigma_rad.isZero()) emit3(e, "misalignment_deg", u.misalignment_rad, kDegToRad);
    if (u.lever_arm_error_sigma_m.isZero()) emit3(e, "lever_arm_error_m", u.lever_arm_error_m);
    const SensorSpec& ss = u.sensors;
    e << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "accel_bias_ug" << YAML::Value << ss.accel_bias_sigma_mps2 / kMicroG_mps2;
    if (ss.accel_bias_mps2) emit3(e, "accel_bias_value_ug", *ss.accel_bias_mps2, kMicroG_mps2);
    e << YAML::Key << "accel_noise_ug_rthz" << YAML::Value << ss.accel_noise_mps2_rthz / kMicroG_mps2;
    e << YAML::Key << "gyro_bias_dph" << YAML::Value << ss.gyro_bias_sigma_radps / kDegPerHour_radps;
    if (ss.gyro_bias_radps) emit3(e, "gyro_bias_value_dph", *ss.gyro_bias_radps, kDegPerHour_radps);
    e << YAML::Key << "gyro_noise_dph_rthz" << YAML::Value << ss.gyro_noise_radps_rthz / kDegPerHour_radps;
    e << YAML::Key << "accel_scale_factor_ppm" << YAML::Value << ss.accel_scale_sigma / 1e-6;
    e << YAML::Key << "gyro_scale_factor_ppm" << YAML::Value << ss.gyro_scale_sigma / 1e-6;
    e << YAML::Key << "accel_quantum_mps" << YAML::Value << ss.accel_quantum_mps;
    e << YAML::Key << "gyro_quantum_rad" << YAML::Value << ss.gyro_quantum_rad;
    e << YAML::EndMap;
    if (!ss.disturbance.empty()) {
      e << YAML::Key << "sensor_disturbance" << YAML::Value << YAML::BeginMap;
      emit_disturbance(e, "gyro", ss.disturbance.gyro, "dps", kDegToRad);
      emit_disturbance(e, "accel", ss.disturbance.accel, "mps2", 1.0);
      e << YAML::EndMap;
    }
    e << YAML::Key << "structure" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "model" << YAML::Value << (u.flexure.rigid() ? "rigid" : "flexible");
    if (!u.flexure.rigid()) config::detail::emit_flexure_keys(e, u.flexure);
    e << YAML::Key << "vibration" << YAML::Value;
    config::detail::emit_vibration(e, u.vibration);
    e << YAML::EndMap;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace tadds::sim
