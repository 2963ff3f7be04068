// Scenario files: the shipped examples, the default, round trips, and errors that name the file,
// the line and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

using namespace tadds;
using namespace tadds::sim;
namespace fs = std::filesystem;

namespace {
const std::string kExamples = std::string(TADDS_SOURCE_DIR) + "/examples/scenarios/";

// Two emitted scenarios agree: the same text except numbers, which agree to 1e-14 relative
// (a value in file units times its unit and divided back may move by an ulp).
void expect_same_yaml(const std::string& a, const std::string& b) {
  const std::regex num(R"(-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?)");
  EXPECT_EQ(std::regex_replace(a, num, "#"), std::regex_replace(b, num, "#"));
  auto ia = std::sregex_iterator(a.begin(), a.end(), num), ib = std::sregex_iterator(b.begin(), b.end(), num);
  const auto end = std::sregex_iterator();
  for (; ia != end && ib != end; ++ia, ++ib) {
    const double x = std::stod(ia->str()), y = std::stod(ib->str());
    EXPECT_NEAR(x, y, 1e-14 * std::max(1.0, std::abs(x))) << ia->str() << " vs " << ib->str();
  }
}

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "test.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, ExampleFileIsTheDefaultScenario) {
  const Scenario f = load_scenario(kExamples + "c_manoeuvre.yaml");
  Scenario d = default_scenario();
  d.source = f.source;
  EXPECT_EQ(scenario_to_yaml(f), scenario_to_yaml(d));
  // Same bytes out of the simulator (spot checks over the whole run).
  SimOptions lean;
  lean.simu_truth = false;
  lean.imu_ideal = false;
  const SimResult a = simulate(f, 5, lean), b = simulate(default_scenario(), 5, lean);
  ASSERT_EQ(a.simu[0].imu.size(), b.simu[0].imu.size());
  for (std::size_t k = 0; k < a.simu[0].imu.size(); k += 211) {
    ASSERT_EQ(a.simu[0].imu[k].dtheta_b_rad, b.simu[0].imu[k].dtheta_b_rad) << k;
    ASSERT_EQ(a.simu[0].imu[k].dv_b_mps, b.simu[0].imu[k].dv_b_mps) << k;
  }
}

TEST(Scenario, AllExamplesLoadAndRun) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kExamples)) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const Scenario s = load_scenario(e.path().string());
    EXPECT_EQ(s.source, e.path().string());
    EXPECT_NO_THROW(s.validate()) << e.path();
    EXPECT_GE(s.flight.duration_s(), 60.0) << e.path();
  }
  EXPECT_GE(n, 4);
  const Scenario t = load_scenario(kExamples + "accuracy_target.yaml");
  int turns = 0;
  for (const Segment& g : t.flight.segments)
    if (g.type == Segment::Type::kTurn) {
      ++turns;
      EXPECT_NEAR(units::to_deg(g.turn_rate_radps), 3.0, 1e-12);
      EXPECT_NEAR(units::to_deg(std::atan(200.0 * g.turn_rate_radps / units::kG0_mps2)), 46.9, 0.05);
    }
  EXPECT_EQ(turns, 2);
  EXPECT_NEAR(units::to_arcmin(t.simu[0].flexure.angular_sigma_rad.x()), 3.0, 1e-12);
  EXPECT_NEAR(t.simu[0].flexure.angular_tau_s.z(), 0.5, 0);
  EXPECT_TRUE(t.simu[0].vibration.angular.empty());
  const Scenario r = load_scenario(kExamples + "c_manoeuvre_rigid.yaml");
  EXPECT_EQ(r.simu[0].flexure.angular_sigma_rad.norm(), 0.0);
  EXPECT_EQ(r.simu[0].flexure.linear_sigma_m.norm(), 0.0);
  EXPECT_TRUE(r.simu[0].vibration.linear.empty());
  const Scenario two = load_scenario(kExamples + "two_stations.yaml");
  ASSERT_EQ(two.simu.size(), 2u);
  EXPECT_EQ(two.simu[1].sensor_id, 2u);
  EXPECT_DOUBLE_EQ(two.simu[1].rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(two.simu[1].time_offset_s, 0.0037);
  EXPECT_EQ(two.installation.stations[1].name, "left_tip");
}

TEST(Scenario, TruthFollowsTheInstallationUnlessFixed) {
  const Scenario s = parse_scenario(R"(
start: {lat_deg: 30, speed_mps: 150}
installation:
  stations:
    - sensor_id: 4
      rate_hz: 200
      lever_arm_m: [1, 2, 3]
      lever_arm_sigma_m: [0.01, 0.02, 0.03]
      mounting_rpy_deg: [0, 0, 90]
      mounting_sigma_arcmin: 20
      grade: {accel_bias_ug: 100, accel_noise_ug_rthz: 40, gyro_bias_dph: 2, gyro_noise_dph_rthz: 2}
      structure: {model: rigid, vibration: {linear: [{frequency_hz: 9, sigma_mg: 5}]}}
truth:
  - sensor_id: 4
    misalignment_deg: [0.1, 0.2, 0.3]
    sensors: {gyro_bias_value_dph: [1, -1, 0.5], accel_noise_ug_rthz: 10, accel_scale_factor_ppm: 50}
    structure: {model: flexible, angular_flexure_sigma_arcmin: [1, 2, 3], angular_flexure_tau_s: 0.5,
                linear_flexure_sigma_m: 0.002, linear_flexure_tau_s: 2}
)",
                                    "inline");
  EXPECT_DOUBLE_EQ(s.flight.start.lat_rad, 30.0 * units::kDegToRad);
  EXPECT_DOUBLE_EQ(s.flight.start.speed_mps, 150.0);
  ASSERT_EQ(s.installation.stations.size(), 1u);
  const SimuSpec& u = s.simu[0];
  EXPECT_EQ(u.sensor_id, 4u);
  // fixed by the truth
  EXPECT_EQ(u.misalignment_rad, core::Vec3(0.1, 0.2, 0.3) * units::kDegToRad);
  EXPECT_EQ(u.misalignment_sigma_rad, core::Vec3::Zero());
  ASSERT_TRUE(u.sensors.gyro_bias_radps.has_value());
  EXPECT_DOUBLE_EQ(u.sensors.gyro_bias_radps->y(), -units::kDegPerHour_radps);
  EXPECT_DOUBLE_EQ(u.sensors.accel_noise_mps2_rthz, 10.0 * units::kMicroG_mps2);
  EXPECT_DOUBLE_EQ(u.sensors.accel_scale_sigma, 50e-6);
  EXPECT_DOUBLE_EQ(u.flexure.angular_sigma_rad.z(), 3.0 * units::kArcminToRad);
  EXPECT_DOUBLE_EQ(u.flexure.linear_tau_s.y(), 2.0);
  // from the installation: tolerances become the random parts, the grade the error levels
  EXPECT_EQ(u.lever_arm_error_m, core::Vec3::Zero());
  EXPECT_EQ(u.lever_arm_error_sigma_m, core::Vec3(0.01, 0.02, 0.03));
  EXPECT_DOUBLE_EQ(u.sensors.gyro_bias_sigma_radps, 2.0 * units::kDegPerHour_radps);
  EXPECT_DOUBLE_EQ(u.sensors.accel_bias_sigma_mps2, 100.0 * units::kMicroG_mps2);
  ASSERT_EQ(u.vibration.linear.size(), 1u);  // the truth's structure keeps the installation's vibration
  EXPECT_DOUBLE_EQ(u.vibration.linear[0].sigma.x(), 5e-3 * units::kG0_mps2);
  // the filter's installation is untouched by the truth
  EXPECT_TRUE(s.installation.stations[0].flexure.rigid());
  EXPECT_NEAR(s.installation.stations[0].mounting_sigma_rad.x(), units::arcmin(20), 1e-15);
  // without a truth entry everything is drawn from the installation
  const Scenario d = parse_scenario("installation: ../aircraft/four_station.yaml\n", kExamples + "inline.yaml");
  ASSERT_EQ(d.simu.size(), 4u);
  EXPECT_EQ(d.simu[2].misalignment_rad, core::Vec3::Zero());
  EXPECT_NEAR(d.simu[2].misalignment_sigma_rad.x(), units::deg(1.0), 1e-15);
  EXPECT_EQ(d.mins.rate_hz, d.installation.mins.rate_hz);
  // An empty file is the default scenario.
  EXPECT_EQ(scenario_to_yaml(parse_scenario("", "x")), scenario_to_yaml([] {
              Scenario x = default_scenario();
              x.source = "x";
              return x;
            }()));
}

TEST(Scenario, DrawnTruthIsWithinTheTolerances) {
  // Over many seeds, ζ_stat and δr drawn for an unfixed station have the installation's 1σ.
  Scenario sc = load_scenario(kExamples + "four_stations.yaml");
  SimOptions lean;
  lean.simu_truth = false;
  lean.imu_ideal = false;
  sc.flight.segments = {sc.flight.segments.front()};  // only the constants matter here
  sc.flight.segments.front().duration_s = 1.0;
  double z2 = 0, r2 = 0;
  const int n = 150;
  for (int seed = 1; seed <= n; ++seed) {
    const SimResult r = simulate(sc, static_cast<std::uint64_t>(seed), lean);
    z2 += r.simu[2].zeta_stat_rad.squaredNorm() / 3.0;
    r2 += r.simu[2].dlever_stat_m.squaredNorm() / 3.0;
  }
  EXPECT_NEAR(std::sqrt(z2 / n), units::deg(1.0), 0.1 * units::deg(1.0));  // 450 draws: ±3.3 % 1σ
  EXPECT_NEAR(std::sqrt(r2 / n), 0.02, 0.1 * 0.02);
}

TEST(Scenario, YamlRoundTrip) {
  for (const char* f : {"c_manoeuvre.yaml", "two_stations.yaml", "s_weave_climb.yaml", "four_stations.yaml"}) {
    const Scenario a = load_scenario(kExamples + f);
    const std::string y = scenario_to_yaml(a);
    const Scenario b = parse_scenario(y, "roundtrip");
    expect_same_yaml(scenario_to_yaml(b), y);
    EXPECT_NEAR(b.flight.duration_s(), a.flight.duration_s(), 1e-9) << f;
    EXPECT_EQ(b.simu.size(), a.simu.size());
  }
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  std::string e = error_of("start:\n  lat_deg: 45\n  speeed_mps: 200\n");
  EXPECT_NE(e.find("test.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("start.speeed_mps"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'speeed_mps'"), std::string::npos) << e;
  EXPECT_NE(e.find("speed_mps"), std::string::npos) << e;  // lists the allowed keys

  e = error_of("truth:\n  - sensor_id: 1\n    sensors:\n      gyro_bias_dph: lots\n");
  EXPECT_NE(e.find("test.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("truth[0].sensors.gyro_bias_dph"), std::string::npos) << e;
  EXPECT_NE(e.find("not a number"), std::string::npos) << e;

  e = error_of("truth:\n  - sensor_id: 5\n");
  EXPECT_NE(e.find("test.yaml:2:16: truth[0].sensor_id: the installation built-in default_installation() has no "
                   "station 5 (it has sensor_id 1)"),
            std::string::npos)
      << e;

  e = error_of("truth:\n  - {sensor_id: 1}\n  - {sensor_id: 1}\n");
  EXPECT_NE(e.find("truth[1].sensor_id: a second truth for the same station"), std::string::npos) << e;

  e = error_of("simu:\n  - {sensor_id: 1}\n");
  EXPECT_NE(e.find("unknown key 'simu'"), std::string::npos) << e;  // the stations are the installation's

  e = error_of("installation: no_such_aircraft.yaml\n");
  EXPECT_NE(e.find("test.yaml:1:15: installation: no_such_aircraft.yaml: cannot open installation file"),
            std::string::npos)
      << e;

  e = error_of("installation:\n  stations:\n    - {sensor_id: 1}\n");
  EXPECT_NE(e.find("test.yaml:3:7: installation.stations[0]: missing key"), std::string::npos) << e;

  e = error_of("flight:\n  segments:\n    - {type: loop, duration_s: 3}\n");
  EXPECT_NE(e.find("flight.segments[0].type"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown segment type 'loop'"), std::string::npos) << e;

  e = error_of("flight:\n  segments:\n    - {type: turn, turn_rate_dps: 3, heading_change_deg: 90, duration_s: 30}\n");
  EXPECT_NE(e.find("exactly one of"), std::string::npos) << e;

  e = error_of("flight:\n  segments:\n    - {type: straight, duration_s: 10, roll_s: 3}\n");
  EXPECT_NE(e.find("unknown key 'roll_s'"), std::string::npos) << e;

  e = error_of("truth:\n  - {sensor_id: 1, lever_arm_error_m: [1, 2]}\n");
  EXPECT_NE(e.find("truth[0].lever_arm_error_m"), std::string::npos) << e;
  EXPECT_NE(e.find("[x, y, z]"), std::string::npos) << e;

  e = error_of("start: {lat_deg: .nan}\n");
  EXPECT_NE(e.find("must be finite"), std::string::npos) << e;

  e = error_of("start: [1, 2\n");
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;

  e = error_of("seed: -3\n");
  EXPECT_NE(e.find("seed"), std::string::npos) << e;

  // Semantic errors after parsing name the scenario and the field.
  e = error_of("flight:\n  segments:\n    - {type: turn, turn_rate_dps: 20, duration_s: 30}\n");
  EXPECT_NE(e.find("segment 0 (turn)"), std::string::npos) << e;
  EXPECT_NE(e.find("bank angle"), std::string::npos) << e;

  try {
    load_scenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}
