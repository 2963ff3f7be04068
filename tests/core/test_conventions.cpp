// docs/conventions.md, checked. A simulated flight (sim::Trajectory, the C-manoeuvre) in tadds's
// frames (n = NED, bodies FRD) is converted to the ENU navigation frame and right-forward-up body
// axes with include/tadds/core/conventions.hpp and back:
//   - the round trip returns the input;
//   - in ENU/RFU the converted attitude and velocity, propagated one step with the converted
//     increments by ENU equations written here (ENU earth rate, transport rate, gravity up), give
//     the converted truth of the next sample, and conversions that are wrong by a sign or an axis
//     do not;
//   - Euler angles (3-1-2 ENU/RFU yaw = −tadds yaw; 3-2-1 ENU/FLU yaw = π/2 − tadds yaw), φ, ζ and
//     the lever arm (also on the simulator's SIMU truth) convert as documented;
//   - the CSV files' headers are those the page lists, every column's unit is in its name, and
//     t_s reads back exactly to the ns within the documented range.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tadds/core/conventions.hpp"
#include "tadds/core/earth.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/sim_csv.hpp"
#include "tadds/io/state_csv.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/sim/trajectory.hpp"

using namespace tadds;
using namespace tadds::core;
using units::deg;

namespace fs = std::filesystem;

namespace {

constexpr double kPi = units::kPi;
using Vec4 = Eigen::Vector4d;

// ---- the ENU earth model, written from its own formulas (not converted from earth.hpp) ----------

Vec3 omega_ie_enu(double lat_rad) {
  return Vec3(0.0, wgs84::kOmegaIe_radps * std::cos(lat_rad), wgs84::kOmegaIe_radps * std::sin(lat_rad));
}
Vec3 omega_en_enu(double lat_rad, double h_m, const Vec3& v_enu) {
  const EarthRadii r = earth_radii(lat_rad);
  return Vec3(-v_enu.y() / (r.rm_m + h_m), v_enu.x() / (r.rn_m + h_m), v_enu.x() * std::tan(lat_rad) / (r.rn_m + h_m));
}
Vec3 gravity_enu(double lat_rad, double h_m) {
  return Vec3(0.0, 0.0, -normal_gravity(lat_rad, h_m));
}

// ---- a flight in tadds's frames and the same flight converted ----------------------------------

struct Flight {
  std::vector<sim::TruthSample> truth;  ///< truth[0] at the start of imu[0], truth[k + 1] at imu[k]'s stamp
  std::vector<ImuIncrement> imu;        ///< exact increments of the truth, b = FRD
};

const Flight& c_manoeuvre_200hz() {
  static const Flight f = [] {
    const sim::Trajectory traj(sim::c_manoeuvre_plan());
    const double T = 1.0 / 200.0;
    const int n = static_cast<int>(traj.duration_s() / T + 1e-9);
    Flight out;
    out.truth.push_back(traj.at(0.0));
    for (int k = 1; k <= n; ++k) {
      out.imu.push_back(traj.increment((k - 1) * T, k * T));
      out.imu.back().seq = static_cast<std::uint64_t>(k);
      out.truth.push_back(traj.at(k * T));
    }
    return out;
  }();
  return f;
}

/// One truth sample in ENU / RFU.
struct EnuRfu {
  double lat_rad, lon_rad, h_m;
  Vec3 v_enu;
  Mat3 C_bn;  ///< b = RFU -> n = ENU
  Quat q_bn;
  Vec3 w_ib_rfu, f_rfu;
};

EnuRfu to_enu_rfu(const sim::TruthSample& t) {
  return {t.lat_rad,
          t.lon_rad,
          t.h_m,
          vec_ned_to_enu(t.vel_n_mps),
          C_bn_ned_frd_to_enu_rfu(t.q_bn.toRotationMatrix()),
          q_bn_ned_frd_to_enu_rfu(t.q_bn),
          vec_frd_to_rfu(t.omega_ib_b_radps),
          vec_frd_to_rfu(t.f_b_mps2)};
}

struct Increment {
  Vec3 dtheta_rfu, dv_rfu;  ///< [rad], [m/s]
};

/// How the one-step ENU propagation is fed: right, or wrong in one of the ways a user might be.
enum class Feed { kConverted, kIncrementsLeftInFrd, kNedEarthRate, kGravityDown };

struct StepErrors {
  double att_rad = 0.0, vel_mps = 0.0;
};

/// Max over the flight of the one-step errors of an ENU strapdown step (two-sample coning and
/// sculling, earth quantities at the mid point of the two truth samples) against the next truth.
StepErrors enu_step_errors(Feed feed) {
  const Flight& f = c_manoeuvre_200hz();
  const auto inc = [&](std::size_t k) {
    const ImuIncrement& m = f.imu[k];
    if (feed == Feed::kIncrementsLeftInFrd) return Increment{m.dtheta_b_rad, m.dv_b_mps};
    return Increment{vec_frd_to_rfu(m.dtheta_b_rad), vec_frd_to_rfu(m.dv_b_mps)};
  };
  StepErrors worst;
  for (std::size_t k = 1; k < f.imu.size(); ++k) {
    const EnuRfu p = to_enu_rfu(f.truth[k]);      // start of imu[k]
    const EnuRfu c = to_enu_rfu(f.truth[k + 1]);  // end of imu[k]
    const Increment i = inc(k), ip = inc(k - 1);
    const double T = f.imu[k].dt_s;
    const double lat = 0.5 * (p.lat_rad + c.lat_rad), h = 0.5 * (p.h_m + c.h_m);
    const Vec3 v_enu_mid = 0.5 * (p.v_enu + c.v_enu);
    const Vec3 w_ie_enu = feed == Feed::kNedEarthRate ? omega_ie_n(lat) : omega_ie_enu(lat);
    const Vec3 w_en_enu = omega_en_enu(lat, h, v_enu_mid);
    const Vec3 g_enu = feed == Feed::kGravityDown ? gravity_n(lat, h) : gravity_enu(lat, h);
    const Vec3 theta_in_enu = (w_ie_enu + w_en_enu) * T;

    const Mat3 C_bn_pred =
        rotvec_to_dcm(-theta_in_enu) * p.C_bn * rotvec_to_dcm(i.dtheta_rfu + ip.dtheta_rfu.cross(i.dtheta_rfu) / 12.0);
    worst.att_rad = std::max(worst.att_rad, dcm_to_rotvec(C_bn_pred * c.C_bn.transpose()).norm());

    const Vec3 dv_rfu_rot = i.dv_rfu + 0.5 * i.dtheta_rfu.cross(i.dv_rfu) +
                            (ip.dtheta_rfu.cross(i.dv_rfu) + ip.dv_rfu.cross(i.dtheta_rfu)) / 12.0;
    const Vec3 v_enu_pred = p.v_enu + p.C_bn * dv_rfu_rot - 0.5 * theta_in_enu.cross(p.C_bn * i.dv_rfu) +
                            (g_enu - (2.0 * w_ie_enu + w_en_enu).cross(v_enu_mid)) * T;
    worst.vel_mps = std::max(worst.vel_mps, (v_enu_pred - c.v_enu).norm());
  }
  return worst;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::string tmp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tadds_test_conventions_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST(Conventions, AxisChangesAreOneConstantProperRotation) {
  const Mat3 P = C_ned_enu();
  EXPECT_EQ(P, P.transpose());
  EXPECT_EQ(P * P, Mat3::Identity());
  EXPECT_NEAR(P.determinant(), 1.0, 1e-15);
  // 180° about (1, 1, 0)/√2, so φ and ζ keep their sign (a reflection would flip them)
  EXPECT_LT((rotvec_to_dcm(kPi * Vec3(1.0, 1.0, 0.0).normalized()) - P).norm(), 1e-15);
  EXPECT_EQ(C_frd_rfu(), P);
  EXPECT_EQ(C_enu_ned(), P);
  EXPECT_EQ(C_rfu_frd(), P);
  // north is ENU y, east ENU x, down −up; forward is RFU y, right RFU x, down −up
  EXPECT_EQ(vec_ned_to_enu(Vec3(1.0, 0.0, 0.0)), Vec3(0.0, 1.0, 0.0));
  EXPECT_EQ(vec_ned_to_enu(Vec3(0.0, 1.0, 0.0)), Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(vec_ned_to_enu(Vec3(0.0, 0.0, 1.0)), Vec3(0.0, 0.0, -1.0));
  EXPECT_EQ(vec_frd_to_rfu(Vec3(1.0, 0.0, 0.0)), Vec3(0.0, 1.0, 0.0));
  const Vec3 v(0.3, -1.7, 2.9);
  EXPECT_EQ(vec_ned_to_enu(v), P * v);
  EXPECT_EQ(vec_frd_to_rfu(v), P * v);
  EXPECT_EQ(vec_enu_to_ned(v), P * v);
  EXPECT_EQ(vec_rfu_to_frd(v), P * v);
  // the quaternion of P is (0, 1/√2, 1/√2, 0); (w, y, x, −z) is the conjugation by it
  const Quat q_P(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  EXPECT_LT((q_P.toRotationMatrix() - P).norm(), 1e-15);
  const Quat q = Quat(0.3, -0.5, 0.7, 0.2).normalized();
  const Quat by_conjugation = q_P * q * q_P.conjugate();
  EXPECT_LT((by_conjugation.coeffs() - q_bn_ned_frd_to_enu_rfu(q).coeffs()).norm(), 1e-15);
}

TEST(Conventions, RoundTripOfASimulatedFlightReturnsTheInput) {
  const Flight& f = c_manoeuvre_200hz();
  double worst = 0.0, worst_q_vs_C = 0.0;
  for (const sim::TruthSample& t : f.truth) {
    const Mat3 C = t.q_bn.toRotationMatrix();
    const Mat3 C_enu = C_bn_ned_frd_to_enu_rfu(C);
    worst = std::max(worst, (C_bn_enu_rfu_to_ned_frd(C_enu) - C).norm());
    const Quat q_enu = q_bn_ned_frd_to_enu_rfu(t.q_bn);
    worst = std::max(worst, (q_bn_enu_rfu_to_ned_frd(q_enu).coeffs() - t.q_bn.coeffs()).norm());
    worst_q_vs_C = std::max(worst_q_vs_C, (q_enu.toRotationMatrix() - C_enu).norm());
    EXPECT_EQ(q_enu.w(), t.q_bn.w());  // same sign: a quaternion series stays continuous
    worst = std::max(worst, (vec_enu_to_ned(vec_ned_to_enu(t.vel_n_mps)) - t.vel_n_mps).norm());
    worst = std::max(worst, (vec_rfu_to_frd(vec_frd_to_rfu(t.omega_ib_b_radps)) - t.omega_ib_b_radps).norm());
    worst = std::max(worst, (vec_rfu_to_frd(vec_frd_to_rfu(t.f_b_mps2)) - t.f_b_mps2).norm());
    const Vec3 rpy = quat_to_euler(t.q_bn);
    const Vec3 back = pry_enu_rfu_to_rpy_ned_frd(rpy_ned_frd_to_pry_enu_rfu(rpy));
    worst = std::max(worst, Vec3(back.x() - rpy.x(), back.y() - rpy.y(), wrap_pi(back.z() - rpy.z())).norm());
  }
  for (const ImuIncrement& m : f.imu) {
    worst = std::max(worst, (vec_rfu_to_frd(vec_frd_to_rfu(m.dtheta_b_rad)) - m.dtheta_b_rad).norm());
    worst = std::max(worst, (vec_rfu_to_frd(vec_frd_to_rfu(m.dv_b_mps)) - m.dv_b_mps).norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_q_vs_C, 1e-14);
}

TEST(Conventions, ConvertedAttitudeAndVelocityFollowTheConvertedIncrementsInEnu) {
  const StepErrors ok = enu_step_errors(Feed::kConverted);
  std::printf("ENU one-step errors on the C-manoeuvre at 200 Hz: attitude %.3g rad, velocity %.3g m/s\n", ok.att_rad,
              ok.vel_mps);
  EXPECT_LT(ok.att_rad, 1e-10);
  EXPECT_LT(ok.vel_mps, 1e-6);
  // the same step fed the way a wrong convention would feed it fails by orders of magnitude
  const StepErrors frd = enu_step_errors(Feed::kIncrementsLeftInFrd);
  const StepErrors ned_rate = enu_step_errors(Feed::kNedEarthRate);  // omega_ie_n is NED, not ENU
  const StepErrors g_down = enu_step_errors(Feed::kGravityDown);     // gravity_n is +γ down, ENU has −γ up
  std::printf("wrong feeds: increments in FRD %.3g rad, %.3g m/s; NED earth rate %.3g rad; gravity down %.3g m/s\n",
              frd.att_rad, frd.vel_mps, ned_rate.att_rad, g_down.vel_mps);
  EXPECT_GT(frd.att_rad, 1e-4);
  EXPECT_GT(frd.vel_mps, 1e-2);
  EXPECT_GT(ned_rate.att_rad, 1e-7);
  EXPECT_GT(g_down.vel_mps, 0.05);
}

TEST(Conventions, ConvertedVelocityUpIsMinusDown) {
  for (const sim::TruthSample& t : c_manoeuvre_200hz().truth) {
    const Vec3 v_enu = vec_ned_to_enu(t.vel_n_mps);
    ASSERT_EQ(v_enu.x(), t.vel_n_mps.y());   // E
    ASSERT_EQ(v_enu.y(), t.vel_n_mps.x());   // N
    ASSERT_EQ(v_enu.z(), -t.vel_n_mps.z());  // U = −D
  }
  // the flight's gentle climb: up > 0 while tadds's down < 0
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  const sim::TruthSample climb = traj.at(48.0);
  EXPECT_LT(climb.vel_n_mps.z(), -5.0);
  EXPECT_GT(vec_ned_to_enu(climb.vel_n_mps).z(), 5.0);
}

TEST(Conventions, EulerAnglesAtSeveralHeadings) {
  const double roll = deg(10.0), pitch = deg(5.0);
  for (double heading_deg : {-179.9, -135.0, -90.0, -45.0, 0.0, 30.0, 90.0, 135.0, 179.9, 180.0}) {
    const double yaw = deg(heading_deg);
    const Vec3 rpy(roll, pitch, yaw);
    const Mat3 C = euler_to_dcm(rpy);
    const Mat3 C_enu_rfu = C_bn_ned_frd_to_enu_rfu(C);
    // 3-1-2 (PSINS att = [pitch; roll; yaw]): pitch and roll unchanged, yaw = −heading
    const Vec3 pry = dcm_to_euler312(C_enu_rfu);
    EXPECT_NEAR(pry.x(), pitch, 1e-12) << heading_deg;
    EXPECT_NEAR(pry.y(), roll, 1e-12) << heading_deg;
    EXPECT_NEAR(wrap_pi(pry.z() + yaw), 0.0, 1e-12) << heading_deg;
    EXPECT_LT((euler312_to_dcm(rpy_ned_frd_to_pry_enu_rfu(rpy)) - C_enu_rfu).norm(), 1e-14) << heading_deg;
    // the physical meaning, without the formulas: the RFU forward axis in ENU
    const Vec3 fwd = C_enu_rfu * Vec3(0.0, 1.0, 0.0);
    EXPECT_NEAR(wrap_pi(std::atan2(fwd.x(), fwd.y()) - yaw), 0.0, 1e-12) << heading_deg;       // azimuth from N via E
    EXPECT_NEAR(fwd.z(), std::sin(pitch), 1e-12) << heading_deg;                               // nose up
    EXPECT_NEAR(wrap_pi(std::atan2(-fwd.x(), fwd.y()) - pry.z()), 0.0, 1e-12) << heading_deg;  // from N via W
    // 3-2-1 with a forward-left-up body (ENU/FLU): yaw = π/2 − heading, pitch = −pitch, roll = roll
    const Mat3 C_flu_frd = Vec3(1.0, -1.0, -1.0).asDiagonal();
    const Vec3 e_flu = dcm_to_euler(C_ned_enu() * C * C_flu_frd);
    EXPECT_NEAR(e_flu.x(), roll, 1e-12) << heading_deg;
    EXPECT_NEAR(e_flu.y(), -pitch, 1e-12) << heading_deg;
    EXPECT_NEAR(wrap_pi(e_flu.z() - (kPi / 2.0 - yaw)), 0.0, 1e-12) << heading_deg;
  }
  // on the flight: heading 0 -> 90° (east) -> 180°; the ENU/RFU yaw runs 0 -> −90° -> ±180°
  const Flight& f = c_manoeuvre_200hz();
  double worst = 0.0;
  for (const sim::TruthSample& t : f.truth) {
    const Vec3 rpy = quat_to_euler(t.q_bn);
    const Vec3 pry = dcm_to_euler312(q_bn_ned_frd_to_enu_rfu(t.q_bn).toRotationMatrix());
    worst = std::max(worst, Vec3(pry.x() - rpy.y(), pry.y() - rpy.x(), wrap_pi(pry.z() + rpy.z())).norm());
  }
  EXPECT_LT(worst, 1e-12);
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  EXPECT_NEAR(units::to_deg(dcm_to_euler312(C_bn_ned_frd_to_enu_rfu(traj.at(48.0).q_bn.toRotationMatrix())).z()), -90.0,
              0.5);
}

TEST(Conventions, PhiConvertsAsAVectorOfTheNavigationFrame) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Mat3 C = euler_to_dcm(Vec3(u(rng) * 3.1, u(rng) * 1.5, u(rng) * 3.1));
    const Vec3 phi_ned = deg(3.0) * Vec3(u(rng), u(rng), u(rng));
    const Mat3 C_computed = rotvec_to_dcm(-phi_ned) * C;  // tadds: C̃_bn = exp(−[φ×]) C_bn
    const Vec3 phi_enu = vec_ned_to_enu(phi_ned);
    const Mat3 C_enu = C_bn_ned_frd_to_enu_rfu(C), C_computed_enu = C_bn_ned_frd_to_enu_rfu(C_computed);
    // the same definition holds in ENU with the converted φ (= PSINS's qaddphi: q̃ = q(−φ) ⊗ q)
    EXPECT_LT((dcm_to_rotvec(C_enu * C_computed_enu.transpose()) - phi_enu).norm(), 1e-14);
    const Quat q_computed_enu = rotvec_to_quat(-phi_enu) * Quat(C_enu);
    EXPECT_LT((q_computed_enu.toRotationMatrix() - C_computed_enu).norm(), 1e-14);
    // and back
    EXPECT_LT((dcm_to_rotvec(C * C_computed.transpose()) - vec_enu_to_ned(phi_enu)).norm(), 1e-14);
  }
}

TEST(Conventions, MountingZetaConvertsAsAVectorOfTheSimuFrame) {
  // a known mounting: the SIMU upside down and turned −90° (installation convention, C_ba), ζ in b
  const Vec3 mount_rpy(deg(180.0), deg(2.0), deg(-90.0));
  const Mat3 C_ab_nominal = euler_to_dcm(mount_rpy).transpose();
  const Vec3 zeta_frd(deg(0.5), deg(1.0), deg(1.0));
  const Mat3 C_ab_true = rotvec_to_dcm(zeta_frd) * C_ab_nominal;  // tadds: C_ab = exp([ζ×]) C̃_ab
  const Vec3 zeta_rfu = vec_frd_to_rfu(zeta_frd);
  EXPECT_EQ(zeta_rfu, Vec3(deg(1.0), deg(0.5), deg(-1.0)));
  const Mat3 C_ab_nominal_rfu = C_ab_frd_to_rfu(C_ab_nominal), C_ab_true_rfu = C_ab_frd_to_rfu(C_ab_true);
  EXPECT_LT((dcm_to_rotvec(C_ab_true_rfu * C_ab_nominal_rfu.transpose()) - zeta_rfu).norm(), 1e-14);
  EXPECT_LT((rotvec_to_dcm(zeta_rfu) * C_ab_nominal_rfu - C_ab_true_rfu).norm(), 1e-14);
  const Quat q_true_rfu = rotvec_to_quat(zeta_rfu) * q_ab_frd_to_rfu(Quat(C_ab_nominal));
  EXPECT_LT((q_true_rfu.toRotationMatrix() - C_ab_true_rfu).norm(), 1e-14);
  EXPECT_LT((q_ab_rfu_to_frd(q_true_rfu).toRotationMatrix() - C_ab_true).norm(), 1e-14);
  EXPECT_LT((C_ab_rfu_to_frd(C_ab_true_rfu) - C_ab_true).norm(), 1e-15);
  EXPECT_LT((dcm_to_rotvec(C_ab_true * C_ab_nominal.transpose()) - vec_rfu_to_frd(zeta_rfu)).norm(), 1e-14);
  // the mounting angles map like attitude angles: 3-1-2 of C_ba in RFU = (pitch, roll, −yaw)
  const Vec3 pry = dcm_to_euler312(C_ab_true_rfu.transpose());
  const Vec3 rpy = dcm_to_euler(C_ab_true.transpose());
  EXPECT_LT(Vec3(pry.x() - rpy.y(), pry.y() - rpy.x(), wrap_pi(pry.z() + rpy.z())).norm(), 1e-12);

  // the sign: on a level nominal mounting, ζ > 0 about an axis means the true SIMU is turned by −ζ
  // about it (to first order the true mounting angles are the nominal ones minus ζ)
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 z = 0.01 * Vec3::Unit(axis);
    const Vec3 true_rpy = dcm_to_euler((rotvec_to_dcm(z) * Mat3::Identity()).transpose());
    EXPECT_LT((true_rpy + z).norm(), 1e-15) << axis;
  }
  // ζ_z = +0.01 rad: the true SIMU x axis points 0.01 rad to the left of the nominal one
  const Vec3 x_true_a = (rotvec_to_dcm(Vec3(0.0, 0.0, 0.01))).transpose() * Vec3::UnitX();
  EXPECT_NEAR(x_true_a.y(), -std::sin(0.01), 1e-15);
}

TEST(Conventions, SimulatorMountingLeverArmAndSimuAttitudeAsDocumented) {
  sim::Scenario sc = sim::default_scenario();
  sc.flight.segments.resize(2);  // straight, first turn: 43 s
  sc.installation.stations.clear();
  sc.simu.clear();
  config::StationSpec st = config::default_station();
  st.mounting_rpy_rad = Vec3(deg(180.0), deg(2.0), deg(-90.0));
  sim::StationTruth truth;
  truth.misalignment_rad = Vec3(deg(0.5), deg(1.0), deg(1.0));
  sim::add_station(sc, st, truth);
  sim::SimOptions opt;
  opt.imu_ideal = false;
  const sim::SimResult r = sim::simulate(sc, 1, opt);
  const sim::SimuStream& s = r.simu.at(0);
  EXPECT_LT((s.c_ab - euler_to_dcm(st.mounting_rpy_rad).transpose()).norm(), 1e-15);  // C̃_ab = euler_to_dcm(rpy)ᵀ
  const Mat3 C_ab_nominal_rfu = C_ab_frd_to_rfu(s.c_ab);
  double mount = 0.0, mount_rfu = 0.0, parts = 0.0, lever = 0.0, att = 0.0;
  for (std::size_t k = 0; k < s.truth.size(); k += 20) {
    const sim::SimuTruthSample& b = s.truth[k];
    const Mat3 C_ab = b.q_ab.toRotationMatrix();
    mount = std::max(mount, dcm_to_rotvec(C_ab * (rotvec_to_dcm(b.zeta_rad) * s.c_ab).transpose()).norm());
    const Mat3 C_ab_rfu = q_ab_frd_to_rfu(b.q_ab).toRotationMatrix();
    mount_rfu = std::max(
        mount_rfu,
        dcm_to_rotvec(C_ab_rfu * (rotvec_to_dcm(vec_frd_to_rfu(b.zeta_rad)) * C_ab_nominal_rfu).transpose()).norm());
    parts = std::max(parts, (b.zeta_stat_rad + b.zeta_flex_rad + b.zeta_vib_rad - b.zeta_rad).norm());
    // lever arm: in a; the SIMU sits at C_an r from the MINS, in ENU with both converted
    const sim::TruthSample a = r.aircraft_truth_at(ns_to_s(b.stamp_ns - r.trajectory->start_ns()));
    const Vec3 d_ned = dcm_ne(a.lat_rad, a.lon_rad).transpose() *
                       (geodetic_to_ecef(b.lat_rad, b.lon_rad, b.h_m) - geodetic_to_ecef(a.lat_rad, a.lon_rad, a.h_m));
    const Mat3 C_an_enu_rfu = C_bn_ned_frd_to_enu_rfu(a.q_bn.toRotationMatrix());
    lever = std::max(lever, (vec_ned_to_enu(d_ned) - C_an_enu_rfu * vec_frd_to_rfu(b.lever_arm_m)).norm());
    // SIMU attitude C_bn = C_an C_ba (up to the n frames' difference at the two points, ~|r|/R)
    const Mat3 C_bn_enu_rfu = q_bn_ned_frd_to_enu_rfu(b.q_bn).toRotationMatrix();
    att = std::max(att, dcm_to_rotvec(C_bn_enu_rfu.transpose() * C_an_enu_rfu * C_ab_rfu.transpose()).norm());
  }
  EXPECT_LT(mount, 1e-12);
  EXPECT_LT(mount_rfu, 1e-12);
  EXPECT_LT(parts, 1e-15);
  EXPECT_LT(lever, 1e-6);
  EXPECT_LT(att, 2e-6);
  EXPECT_GT(s.truth.back().lever_arm_m.norm(), 4.0);  // a real lever arm was checked
}

TEST(Conventions, WorkedExampleOfThePage) {
  const Vec3 rpy(deg(20.0), deg(3.0), deg(60.0));
  const Quat q = euler_to_quat(rpy);
  EXPECT_LT((Vec4(q.w(), q.x(), q.y(), q.z()) - Vec4(0.854849, 0.137443, 0.109120, 0.488299)).norm(), 1e-6);
  const Quat q_enu = q_bn_ned_frd_to_enu_rfu(q);
  EXPECT_LT((Vec4(q_enu.w(), q_enu.x(), q_enu.y(), q_enu.z()) - Vec4(0.854849, 0.109120, 0.137443, -0.488299)).norm(),
            1e-6);
  EXPECT_LT((dcm_to_euler312(q_enu.toRotationMatrix()) - Vec3(deg(3.0), deg(20.0), deg(-60.0))).norm(), 1e-12);
  EXPECT_EQ(vec_ned_to_enu(Vec3(100.0, 173.2, -10.5)), Vec3(173.2, 100.0, 10.5));
  EXPECT_EQ(vec_frd_to_rfu(Vec3(1e-4, 2e-4, 3e-4)), Vec3(2e-4, 1e-4, -3e-4));
  EXPECT_EQ(vec_frd_to_rfu(Vec3(0.01, 0.002, -0.049)), Vec3(0.002, 0.01, 0.049));
  EXPECT_EQ(vec_frd_to_rfu(Vec3(deg(0.5), deg(1.0), deg(1.0))), Vec3(deg(1.0), deg(0.5), deg(-1.0)));
  EXPECT_EQ(vec_frd_to_rfu(Vec3(-2.0, 4.5, 0.5)), Vec3(4.5, -2.0, -0.5));
}

TEST(Conventions, CsvHeadersAreThoseTheDocumentationLists) {
  const std::string doc = read_text(std::string(TADDS_SOURCE_DIR) + "/docs/conventions.md");
  ASSERT_FALSE(doc.empty());
  const std::vector<std::pair<const char*, const std::vector<std::string>*>> files = {
      {"imu", &io::imu_csv_columns()},
      {"nav", &io::nav_csv_columns()},
      {"state", &io::state_csv_columns()},
      {"simu truth", &io::simu_truth_csv_columns()}};
  const std::vector<std::string> units = {"_s", "_rad", "_m", "_mps", "_mps2", "_radps"};
  const std::vector<std::string> unitless = {
      "seq",         "status",       "validity",     "health",      "vel_innov_nis", "att_innov_nis", "vel_updates",
      "att_updates", "vel_rejected", "att_rejected", "imu_samples", "imu_gaps",      "bad_samples"};
  const auto ends_with = [](const std::string& s, const std::string& e) {
    return s.size() > e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  for (const auto& [what, cols] : files) {
    const std::string header = join(*cols);
    EXPECT_NE(doc.find("\n" + header + "\n"), std::string::npos) << what << " header not in the page:\n" << header;
    for (const std::string& c : *cols) {
      const bool quaternion = c.size() == 5 && c[0] == 'q' && c[2] == '_';  // qw_an, qx_bn, ...
      const bool has_unit = std::any_of(units.begin(), units.end(), [&](const auto& u) { return ends_with(c, u); });
      const bool is_unitless = std::find(unitless.begin(), unitless.end(), c) != unitless.end();
      EXPECT_TRUE(has_unit || quaternion || is_unitless) << what << ": column " << c << " has no unit in its name";
      if (is_unitless) {
        EXPECT_NE(doc.find("`" + c + "`"), std::string::npos) << c << " not explained in the page";
      }
    }
  }
}

TEST(Conventions, CsvFilesReadInEnuRfuByTheDocumentedRecipe) {
  // MINS navigation and IMU files of the flight, read back by column name the way another tool
  // would, converted by the page's recipe, equal the in-memory conversion
  const Flight& f = c_manoeuvre_200hz();
  std::vector<NavSample> nav;
  std::vector<ImuIncrement> imu;
  for (std::size_t k = 0; k < f.imu.size(); k += 97) {
    nav.push_back(sim::nav_of(f.truth[k + 1], k));
    imu.push_back(f.imu[k]);
  }
  const std::string nav_path = tmp_path("nav.csv"), imu_path = tmp_path("imu.csv");
  io::write_nav_csv(nav_path, nav);
  io::write_imu_csv(imu_path, imu);

  io::CsvReader n(nav_path);
  const auto col = [](const io::CsvReader& r, const char* name) { return r.get(r.index(name)); };
  for (const NavSample& s : nav) {
    ASSERT_TRUE(n.next());
    EXPECT_EQ(s_to_ns(col(n, "t_s")), s.stamp_ns);
    const Vec3 v_enu(col(n, "ve_mps"), col(n, "vn_mps"), -col(n, "vd_mps"));
    EXPECT_EQ(v_enu, vec_ned_to_enu(s.vel_n_mps));
    const Quat q_enu_rfu(col(n, "qw_an"), col(n, "qy_an"), col(n, "qx_an"), -col(n, "qz_an"));
    EXPECT_EQ(q_enu_rfu.coeffs(), q_bn_ned_frd_to_enu_rfu(s.q_an).coeffs());
    const Vec3 pry(col(n, "pitch_rad"), col(n, "roll_rad"), -col(n, "yaw_rad"));
    EXPECT_LT((euler312_to_dcm(pry) - q_enu_rfu.toRotationMatrix()).norm(), 1e-14);
    const Vec3 w_rfu(col(n, "wy_ia_a_radps"), col(n, "wx_ia_a_radps"), -col(n, "wz_ia_a_radps"));
    EXPECT_EQ(w_rfu, vec_frd_to_rfu(s.omega_ia_a_radps));
    const Vec3 f_rfu(col(n, "fy_a_mps2"), col(n, "fx_a_mps2"), -col(n, "fz_a_mps2"));
    EXPECT_EQ(f_rfu, vec_frd_to_rfu(s.f_a_mps2));
    EXPECT_EQ(col(n, "lat_rad"), s.lat_rad);
    EXPECT_EQ(col(n, "lon_rad"), s.lon_rad);
    EXPECT_EQ(col(n, "h_m"), s.h_m);
  }
  io::CsvReader m(imu_path);
  for (const ImuIncrement& s : imu) {
    ASSERT_TRUE(m.next());
    EXPECT_EQ(s_to_ns(col(m, "t_s")), s.stamp_ns);
    EXPECT_EQ(col(m, "dt_s"), s.dt_s);
    const Vec3 wm(col(m, "dtheta_y_rad"), col(m, "dtheta_x_rad"), -col(m, "dtheta_z_rad"));
    const Vec3 vm(col(m, "dv_y_mps"), col(m, "dv_x_mps"), -col(m, "dv_z_mps"));
    EXPECT_EQ(wm, vec_frd_to_rfu(s.dtheta_b_rad));
    EXPECT_EQ(vm, vec_frd_to_rfu(s.dv_b_mps));
  }
  fs::remove_all(fs::path(nav_path).parent_path());
}

TEST(Conventions, CsvTimeStampsReadBackAsDocumented) {
  // exact to the ns for |t| < 2^51 ns (26 days); within 250 ns on a Unix-time base before 2038
  std::mt19937_64 rng(5);
  const TimeNs lim = TimeNs{1} << 51;
  std::uniform_int_distribution<TimeNs> exact(-lim + 1, lim - 1),
      unix_ns(1'600'000'000'000'000'000LL, 2'147'483'647'000'000'000LL);
  std::vector<TimeNs> stamps, unix_stamps;
  for (int i = 0; i < 20000; ++i) stamps.push_back(exact(rng));
  for (TimeNs t = lim - 1; t > lim - 2000; --t) stamps.push_back(t);
  for (int i = 0; i < 5000; ++i) unix_stamps.push_back(unix_ns(rng));
  for (std::vector<TimeNs>* v : {&stamps, &unix_stamps}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const auto round_trip = [](const std::vector<TimeNs>& t, const std::string& path) {
    std::vector<ImuIncrement> in(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      in[i].stamp_ns = t[i];
      in[i].dt_s = 0.005;
      in[i].seq = i;
    }
    io::write_imu_csv(path, in);
    std::vector<TimeNs> out;
    for (const ImuIncrement& s : io::read_imu_csv(path)) out.push_back(s.stamp_ns);
    return out;
  };
  const std::vector<TimeNs> back = round_trip(stamps, tmp_path("t_exact.csv"));
  ASSERT_EQ(back.size(), stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) ASSERT_EQ(back[i], stamps[i]) << i;
  // beyond, the double t_s has a resolution of 2^-22 s ≈ 238 ns at 1.6e9..2.1e9 s
  const std::vector<TimeNs> back_unix = round_trip(unix_stamps, tmp_path("t_unix.csv"));
  ASSERT_EQ(back_unix.size(), unix_stamps.size());
  TimeNs worst = 0;
  for (std::size_t i = 0; i < unix_stamps.size(); ++i) worst = std::max(worst, std::abs(back_unix[i] - unix_stamps[i]));
  EXPECT_LE(worst, 250);
  EXPECT_GT(worst, 0);  // not exact there: the page says so
  fs::remove_all(fs::path(tmp_path("x")).parent_path());
}
