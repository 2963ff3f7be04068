// The installation file: the examples load, the built-in one is the paper's file, the YAML round
// trip is exact, and every bad input names the file, line, column and key.
#include <gtest/gtest.h>

#include <string>

#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"

using namespace tadds;
using namespace tadds::config;

namespace {

const std::string kDir = std::string(TADDS_SOURCE_DIR) + "/examples/aircraft/";

/// The error message of parsing `text`, or "" if it parsed.
std::string error_of(const std::string& text) {
  try {
    parse_installation(text, "test.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(
stations:
  - sensor_id: 3
    rate_hz: 100
    lever_arm_m: [1, 2, 3]
    lever_arm_sigma_m: 0.01
    mounting_rpy_deg: [0, 0, 90]
    mounting_sigma_arcmin: 20
    grade: {accel_bias_ug: 100, accel_noise_ug_rthz: 40, gyro_bias_dph: 2, gyro_noise_dph_rthz: 2}
    structure: {model: rigid}
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(Installation, PaperFileIsTheBuiltInOne) {
  const Installation f = load_installation(kDir + "paper_pylon.yaml");
  Installation d = default_installation();
  d.source = f.source;
  EXPECT_EQ(installation_to_yaml(f), installation_to_yaml(d));
  EXPECT_EQ(f.stations.size(), 1u);
  EXPECT_EQ(f.stations[0].filter.model, "vatt30");
}

TEST(Installation, FourStationAircraft) {
  const Installation a = load_installation(kDir + "four_station.yaml");
  ASSERT_EQ(a.sensor_ids(), (std::vector<std::uint32_t>{11, 12, 21, 22}));
  EXPECT_EQ(*a.mins.source_id, 1u);
  EXPECT_NEAR(a.mins.attitude_sigma_rad, units::arcmin(0.3), 1e-15);
  const StationSpec& tip = a.station(11);
  const StationSpec& pylon = a.station(22);
  EXPECT_NEAR(tip.mounting_sigma_rad.x(), units::arcmin(30), 1e-15);
  EXPECT_NEAR(pylon.grade.gyro_bias_sigma_radps, 3.0 * units::kDegPerHour_radps, 1e-18);
  EXPECT_NEAR(pylon.grade.gyro_scale_sigma, 100e-6, 1e-18);
  EXPECT_NEAR(pylon.mounting_rpy_rad.x(), units::deg(180), 1e-15);
  EXPECT_EQ(pylon.rate_hz, 100.0);
  EXPECT_EQ(tip.vibration.angular.size(), 1u);
  EXPECT_TRUE(pylon.vibration.angular.empty());
  EXPECT_NEAR(tip.flexure.angular_tau_s.z(), 2.0, 0);
  const Installation rigid = load_installation(kDir + "paper_pylon_rigid.yaml");
  EXPECT_TRUE(rigid.stations[0].flexure.rigid());
}

TEST(Installation, YamlRoundTripIsExact) {
  for (const char* f : {"paper_pylon.yaml", "four_station.yaml", "paper_pylon_rigid.yaml"}) {
    const Installation a = load_installation(kDir + f);
    const std::string y = installation_to_yaml(a);
    const Installation b = parse_installation(y, a.source);
    EXPECT_EQ(installation_to_yaml(b), y) << f;
  }
}

TEST(Installation, StationFilterOverridesTheDefaults) {
  const Installation a = parse_installation(
      std::string("filter: {model: vatt, vel_rate_hz: 2}\n") +
          with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {att_rate_hz: 10}"),
      "t.yaml");
  const FilterSettings& f = a.stations[0].filter;
  EXPECT_EQ(f.model, "vatt");
  EXPECT_EQ(f.vel_rate_hz, 2.0);
  EXPECT_EQ(f.att_rate_hz, 10.0);
  EXPECT_EQ(f.propagation_step_s, FilterSettings{}.propagation_step_s);
  EXPECT_EQ(a.filter.att_rate_hz, 20.0);  // the default section itself is unchanged
}

TEST(Installation, DenoiseIsOffOnOrAutoPerStation) {
  const Installation a =
      parse_installation(std::string("filter: {model: vatt, denoise: auto}\n") +
                             with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {denoise: off}"),
                         "t.yaml");
  EXPECT_EQ(a.filter.denoise, DenoiseSetting::kAuto);
  EXPECT_EQ(a.stations[0].filter.denoise, DenoiseSetting::kOff);
  // written back as the words, read again the same
  const std::string y = installation_to_yaml(a);
  EXPECT_NE(y.find("denoise: off"), std::string::npos) << y;
  EXPECT_EQ(parse_installation(y, "t.yaml").stations[0].filter.denoise, DenoiseSetting::kOff);
  // YAML's booleans are read as the words they stand for
  EXPECT_EQ(parse_installation(
                with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {denoise: true}"), "t.yaml")
                .stations[0]
                .filter.denoise,
            DenoiseSetting::kOn);
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {denoise: maybe}")),
            "test.yaml:11:23: stations[0].filter.denoise: denoise 'maybe': one of off, on, auto");
}

TEST(Installation, MatchNoiseIsInstallationOrMeasured) {
  EXPECT_FALSE(parse_installation(kMinimal, "t.yaml").stations[0].filter.match_noise_measured);
  const Installation a = parse_installation(
      with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {match_noise: measured}"), "t.yaml");
  EXPECT_TRUE(a.stations[0].filter.match_noise_measured);
  EXPECT_TRUE(parse_installation(installation_to_yaml(a), "t.yaml").stations[0].filter.match_noise_measured);
  EXPECT_TRUE(config::aligner_config(a, 3).match_noise_from_data);
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {match_noise: guessed}")),
            "test.yaml:11:27: stations[0].filter.match_noise: match_noise 'guessed': one of installation, measured");
}

TEST(Installation, AttitudeMatchIsPointMeanOrAuto) {
  EXPECT_EQ(parse_installation(kMinimal, "t.yaml").stations[0].filter.att_match, AttMatch::kPoint);
  const Installation a = parse_installation(
      with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {att_match: mean}"), "t.yaml");
  EXPECT_EQ(a.stations[0].filter.att_match, AttMatch::kMean);
  EXPECT_EQ(parse_installation(installation_to_yaml(a), "t.yaml").stations[0].filter.att_match, AttMatch::kMean);
  EXPECT_TRUE(config::aligner_config(a, 3).att_match_mean);
  EXPECT_EQ(config::aligner_config(a, 3).att_rate_folded_hz, 0.0);
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {att_match: average}")),
            "test.yaml:11:25: stations[0].filter.att_match: att_match 'average': one of point, mean, auto");
  // auto: a point match whose rate the vibration meter chooses, up to the MINS rate
  const Installation b = parse_installation(
      with("structure: {model: rigid}",
           "structure: {model: rigid}\n    filter: {att_match: auto, match_noise: measured, model: vatt30}"),
      "t.yaml");
  EXPECT_EQ(b.stations[0].filter.att_match, AttMatch::kAuto);
  EXPECT_EQ(parse_installation(installation_to_yaml(b), "t.yaml").stations[0].filter.att_match, AttMatch::kAuto);
  const pipeline::AlignerConfig ab = config::aligner_config(b, 3);
  EXPECT_FALSE(ab.att_match_mean);
  EXPECT_EQ(ab.att_rate_folded_hz, b.mins.rate_hz);
  EXPECT_NE(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {att_match: auto}"))
                .find("stations[0] (sensor_id 3): filter.att_match: auto needs match_noise: measured"),
            std::string::npos);
  EXPECT_NE(error_of(with("{model: rigid}",
                          "{model: rigid}\n    filter: {att_match: auto, match_noise: measured, model: vatt18}"))
                .find("filter.att_match: auto needs a model with a flexure state (vatt, vatt24, vatt30), not vatt18"),
            std::string::npos);
}

TEST(Installation, VibrationStatesAreOffOnOrMeasured) {
  EXPECT_EQ(parse_installation(kMinimal, "t.yaml").stations[0].filter.vibration_states, config::VibrationStates::kOff);
  const Installation a = parse_installation(
      with("structure: {model: rigid}",
           "structure: {model: rigid}\n    filter: {match_noise: measured, vibration_states: measured}"),
      "t.yaml");
  EXPECT_EQ(a.stations[0].filter.vibration_states, config::VibrationStates::kMeasured);
  EXPECT_EQ(parse_installation(installation_to_yaml(a), "t.yaml").stations[0].filter.vibration_states,
            config::VibrationStates::kMeasured);
  EXPECT_TRUE(config::aligner_config(a, 3).vibration_mode_from_data);
  EXPECT_FALSE(config::aligner_config(a, 3).filter.process.flex2_damping.isZero());  // the token block until then
  EXPECT_FALSE(config::aligner_config(a, 3).vibration_is_sensor_output);
  const Installation s = parse_installation(with("structure: {model: rigid}",
                                                 "structure: {model: rigid}\n    filter: {match_noise: measured, "
                                                 "vibration_states: measured, vibration_source: sensor}"),
                                            "t.yaml");
  EXPECT_EQ(parse_installation(installation_to_yaml(s), "t.yaml").stations[0].filter.vibration_source,
            config::VibrationSource::kSensor);
  EXPECT_TRUE(config::aligner_config(s, 3).vibration_is_sensor_output);
  EXPECT_FALSE(config::aligner_config(s, 3).denoised_motion_restored);
  // `motion`: the motion denoising removes goes back to the reported attitude; the default states neither
  const Installation mo = parse_installation(
      with("structure: {model: rigid}", "structure: {model: rigid}\n    filter: {vibration_source: motion}"), "t.yaml");
  EXPECT_EQ(parse_installation(installation_to_yaml(mo), "t.yaml").stations[0].filter.vibration_source,
            config::VibrationSource::kMotion);
  EXPECT_TRUE(config::aligner_config(mo, 3).denoised_motion_restored);
  EXPECT_FALSE(config::aligner_config(mo, 3).vibration_is_sensor_output);
  EXPECT_EQ(a.stations[0].filter.vibration_source, config::VibrationSource::kUnstated);
  EXPECT_EQ(installation_to_yaml(a).find("vibration_source"), std::string::npos);
  EXPECT_FALSE(config::aligner_config(a, 3).denoised_motion_restored);
  EXPECT_NE(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {vibration_source: gyro}"))
                .find("vibration_source 'gyro': one of unstated, motion, sensor"),
            std::string::npos);
  EXPECT_EQ(
      error_of(with("{model: rigid}", "{model: rigid}\n    filter: {vibration_states: guessed}")),
      "test.yaml:11:32: stations[0].filter.vibration_states: vibration_states 'guessed': one of off, on, measured");
  const std::string e = error_of(with("{model: rigid}", "{model: rigid}\n    filter: {vibration_states: measured}"));
  EXPECT_NE(e.find("stations[0] (sensor_id 3): filter.vibration_states: measured needs match_noise: measured"),
            std::string::npos)
      << e;
}

TEST(Installation, BadInputNamesFileLineAndKey) {
  EXPECT_EQ(error_of(kMinimal), "");
  EXPECT_EQ(error_of(with("rate_hz: 100", "rate_hz: 100\n    colour: red")),
            "test.yaml:5:5: stations[0].colour: unknown key 'colour' (allowed here: sensor_id, name, rate_hz, "
            "lever_arm_m, lever_arm_sigma_m, mounting_rpy_deg, mounting_sigma_deg, mounting_sigma_arcmin, grade, "
            "structure, filter)");
  EXPECT_EQ(error_of(with("rate_hz: 100", "rate_hz: 100\n    [colour]: red")),
            "test.yaml:5:5: stations[0]: expected a key name, not a list or mapping");
  EXPECT_EQ(error_of("{[stations]: 1}"), "test.yaml:1:2: (top level): expected a key name, not a list or mapping");
  EXPECT_EQ(error_of("? {a: 1}\n: 2\n"), "test.yaml:1:3: (top level): expected a key name, not a list or mapping");
  EXPECT_EQ(error_of(with("gyro_bias_dph: 2", "gyro_bias_dph: -2")),
            "test.yaml:9:73: stations[0].grade.gyro_bias_dph: -2 must be in [0, 100000]");
  EXPECT_EQ(error_of(with("gyro_bias_dph: 2, ", "")),
            "test.yaml:9:12: stations[0].grade: missing key 'gyro_bias_dph' (the sensor grade of the data sheet)");
  EXPECT_EQ(error_of(with("    lever_arm_sigma_m: 0.01\n", "")),
            "test.yaml:3:5: stations[0]: missing key 'lever_arm_sigma_m' (from the installation drawing and the data "
            "sheet)");
  EXPECT_EQ(error_of(with("mounting_sigma_arcmin: 20", "mounting_sigma_arcmin: 20\n    mounting_sigma_deg: 1")),
            "test.yaml:8:28: stations[0].mounting_sigma_arcmin: give one of 'mounting_sigma_deg' and "
            "'mounting_sigma_arcmin', not both");
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: rigid, angular_flexure_sigma_arcmin: 3}")),
            "test.yaml:10:61: stations[0].structure.angular_flexure_sigma_arcmin: a rigid structure has no flexure "
            "(model: rigid)");
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: stiff}")),
            "test.yaml:10:24: stations[0].structure.model: unknown structural model 'stiff' (rigid, flexible)");
  EXPECT_EQ(error_of(with("lever_arm_m: [1, 2, 3]", "lever_arm_m: [1, 2, .nan]")),
            "test.yaml:5:25: stations[0].lever_arm_m[2]: must be finite");
  EXPECT_EQ(error_of(with("lever_arm_m: [1, 2, 3]", "lever_arm_m: [1, 2, nan]")),
            "test.yaml:5:25: stations[0].lever_arm_m[2]: 'nan' is not a number");
  EXPECT_NE(error_of(with("rate_hz: 100", "rate_hz: 100\n    filter: {vel_rate_hz: 400}"))
                .find("stations[0] (sensor_id 3).filter.vel_rate_hz = 400 must be in [0, 100] (the SIMU rate)"),
            std::string::npos);
  EXPECT_EQ(error_of(with("{model: rigid}", "{model: rigid}\n    filter: {model: fast}")),
            "test.yaml:11:21: stations[0].filter.model: unknown filter model 'fast' (one of v, vatt, vatt-rw, vatt18, "
            "vatt24, vatt30, vatt-wavelet)");
  // two stations with one id
  const std::string two = std::string(kMinimal) + std::string(kMinimal).substr(std::string(kMinimal).find("  - "));
  EXPECT_NE(error_of(two).find("stations[1] (sensor_id 3): sensor_id is not unique"), std::string::npos)
      << error_of(two);
  EXPECT_EQ(error_of("stations: []"), "test.yaml:1:11: stations: expected a non-empty list of SIMU stations");
  EXPECT_EQ(error_of(""), "test.yaml: empty installation file (it needs 'stations')");
  EXPECT_EQ(error_of("stations: [{sensor_id: 1"), "test.yaml:1:1: YAML syntax error: end of map flow not found");
  try {
    load_installation(kDir + "missing.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml: cannot open installation file: No such file or directory"),
              std::string::npos)
        << e.what();
  }
}

TEST(Installation, StationLookupNamesTheIdsItHas) {
  const Installation a = load_installation(kDir + "four_station.yaml");
  EXPECT_EQ(a.find(5), nullptr);
  try {
    a.station(5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no station with sensor_id 5 (it has sensor_id 11, 12, 21, 22)"),
              std::string::npos)
        << e.what();
  }
}
