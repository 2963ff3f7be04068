#include "tadds/sim/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/sim/random.hpp"

namespace tadds::sim {

namespace detail {

// The random processes of one SIMU on its sample grid t_k = t0 + k T, k = 0..n, and the
// constants drawn for the run. Between grid points the angles are cubic Hermite (value + rate),
// the lever-arm offsets quintic Hermite (value, rate, acceleration).
struct GridPoint {
  Vec3 zf = Vec3::Zero(), zfd = Vec3::Zero();                       // angular flexure and its rate
  Vec3 zv = Vec3::Zero(), zvd = Vec3::Zero();                       // angular vibration and its rate
  Vec3 rf = Vec3::Zero(), rfd = Vec3::Zero(), rfdd = Vec3::Zero();  // linear flexure, 2 derivatives
  Vec3 rv = Vec3::Zero(), rvd = Vec3::Zero(), rvdd = Vec3::Zero();  // linear vibration, 2 derivatives
};

struct SimuModel {
  SimuSpec spec;
  Mat3 c_ab_nom = Mat3::Identity();
  Vec3 zeta_stat = Vec3::Zero(), dlever_stat = Vec3::Zero();
  Vec3 ba = Vec3::Zero(), bg = Vec3::Zero(), sa = Vec3::Zero(), sg = Vec3::Zero();
  double t0 = 0.0, step = 0.0;
  std::size_t n = 0;
  std::vector<GridPoint> grid;  // n + 1 points

  double grid_time(std::size_t k) const { return t0 + static_cast<double>(k) * step; }

  struct At {
    Vec3 zf, zv, zeta_d, rf, rv, r_d, r_dd;
  };
  At interp(double t) const;
};

struct SimModels {
  std::shared_ptr<const Trajectory> traj;
  std::vector<SimuModel> simu;
};

SimuModel::At SimuModel::interp(double t) const {
  const double u = (t - t0) / step;
  auto k = static_cast<std::size_t>(std::max(0.0, std::floor(u)));
  k = std::min(k, n - 1);
  const double x = u - static_cast<double>(k), T = step;
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
  // cubic Hermite and its derivative (per unit x)
  const double c00 = 2 * x3 - 3 * x2 + 1, c10 = x3 - 2 * x2 + x, c01 = -2 * x3 + 3 * x2, c11 = x3 - x2;
  const double d00 = 6 * x2 - 6 * x, d10 = 3 * x2 - 4 * x + 1, d01 = -6 * x2 + 6 * x, d11 = 3 * x2 - 2 * x;
  // quintic Hermite: values, first and second derivatives (per unit x)
  const double h0 = 1 - 10 * x3 + 15 * x4 - 6 * x5, h1 = x - 6 * x3 + 8 * x4 - 3 * x5,
               h2 = 0.5 * (x2 - 3 * x3 + 3 * x4 - x5), h3 = 10 * x3 - 15 * x4 + 6 * x5, h4 = -4 * x3 + 7 * x4 - 3 * x5,
               h5 = 0.5 * (x3 - 2 * x4 + x5);
  const double g0 = -30 * x2 + 60 * x3 - 30 * x4, g1 = 1 - 18 * x2 + 32 * x3 - 15 * x4,
               g2 = 0.5 * (2 * x - 9 * x2 + 12 * x3 - 5 * x4), g3 = 30 * x2 - 60 * x3 + 30 * x4,
               g4 = -12 * x2 + 28 * x3 - 15 * x4, g5 = 0.5 * (3 * x2 - 8 * x3 + 5 * x4);
  const double e0 = -60 * x + 180 * x2 - 120 * x3, e1 = -36 * x + 96 * x2 - 60 * x3,
               e2 = 0.5 * (2 - 18 * x + 36 * x2 - 20 * x3), e3 = 60 * x - 180 * x2 + 120 * x3,
               e4 = -24 * x + 84 * x2 - 60 * x3, e5 = 0.5 * (6 * x - 24 * x2 + 20 * x3);
  const GridPoint& p = grid[k];
  const GridPoint& q = grid[k + 1];
  At a;
  a.zf = c00 * p.zf + c10 * T * p.zfd + c01 * q.zf + c11 * T * q.zfd;
  a.zv = c00 * p.zv + c10 * T * p.zvd + c01 * q.zv + c11 * T * q.zvd;
  a.zeta_d = (d00 * (p.zf + p.zv) + d10 * T * (p.zfd + p.zvd) + d01 * (q.zf + q.zv) + d11 * T * (q.zfd + q.zvd)) / T;
  const double T2 = T * T;
  a.rf = h0 * p.rf + h1 * T * p.rfd + h2 * T2 * p.rfdd + h3 * q.rf + h4 * T * q.rfd + h5 * T2 * q.rfdd;
  a.rv = h0 * p.rv + h1 * T * p.rvd + h2 * T2 * p.rvdd + h3 * q.rv + h4 * T * q.rvd + h5 * T2 * q.rvdd;
  const Vec3 r0 = p.rf + p.rv, r1 = q.rf + q.rv;
  const Vec3 v0 = p.rfd + p.rvd, v1 = q.rfd + q.rvd;
  const Vec3 a0 = p.rfdd + p.rvdd, a1 = q.rfdd + q.rvdd;
  a.r_d = (g0 * r0 + g1 * T * v0 + g2 * T2 * a0 + g3 * r1 + g4 * T * v1 + g5 * T2 * a1) / T;
  a.r_dd = (e0 * r0 + e1 * T * v0 + e2 * T2 * a0 + e3 * r1 + e4 * T * v1 + e5 * T2 * a1) / T2;
  return a;
}

}  // namespace detail

namespace {

using core::GaussMarkov;
using detail::SimuModel;

// Random stream ids (sim/random.hpp: stream_seed(seed, owner, process)).
enum SimuStreamId : std::uint64_t {
  kAccelBias = 0,
  kGyroBias,
  kAccelScale,
  kGyroScale,
  kMisalignment,
  kLeverArm,
  kGyroNoise,
  kAccelNoise,
  kAngularFlexure,
  kLinearFlexure,
  kAngularVibration,
  kLinearVibration,
  kSensorDisturbance,  // last: the draws of the streams before it do not depend on it
};
enum MinsStreamId : std::uint64_t { kMinsAttitude = 0, kMinsVelocity, kMinsPosition, kMinsRate, kMinsAccel };

Rng stream(std::uint64_t seed, std::uint64_t owner, std::uint64_t process) {
  return Rng(stream_seed(seed, owner, process));
}

// Adds one scalar process, generated exactly on the grid, into the value / rate / acceleration
// members of the grid points (acceleration only for third-order processes).
void add_process(const GaussMarkov& gm, double step, Rng& rng, int axis, std::vector<detail::GridPoint>& grid,
                 Vec3 detail::GridPoint::*x, Vec3 detail::GridPoint::*xd, Vec3 detail::GridPoint::*xdd) {
  const GaussMarkov::Discrete d = gm.discretize(step);
  const int m = gm.order();
  // Fixed 3x3 (zero padded) for the loop.
  Eigen::Matrix3d phi = Eigen::Matrix3d::Zero(), l = Eigen::Matrix3d::Zero();
  phi.topLeftCorner(m, m) = d.phi;
  l.topLeftCorner(m, m) = d.l;
  Vec3 st = Vec3::Zero();
  st.head(m) = gm.draw_stationary(rng);
  for (detail::GridPoint& g : grid) {
    (g.*x)[axis] += st[0];
    (g.*xd)[axis] += st[1];
    if (xdd) (g.*xdd)[axis] += st[2];
    Vec3 z = Vec3::Zero();
    for (int i = 0; i < m; ++i) z[i] = rng.normal();
    st = phi * st + l * z;
  }
}

// Fills `m` (reusing its grid's memory) with the constants and processes of one station.
void build_model(const SimuSpec& spec, double duration_s, std::uint64_t seed, SimuModel& m) {
  m.spec = spec;
  m.c_ab_nom = spec.c_ab_nominal();
  const std::uint64_t owner = 1 + static_cast<std::uint64_t>(spec.sensor_id);
  const SensorSpec& ss = spec.sensors;
  {
    Rng r = stream(seed, owner, kAccelBias);
    const Vec3 z = r.normal3();
    m.ba = ss.accel_bias_mps2 ? *ss.accel_bias_mps2 : (ss.accel_bias_sigma_mps2 * z).eval();
  }
  {
    Rng r = stream(seed, owner, kGyroBias);
    const Vec3 z = r.normal3();
    m.bg = ss.gyro_bias_radps ? *ss.gyro_bias_radps : (ss.gyro_bias_sigma_radps * z).eval();
  }
  {
    Rng r = stream(seed, owner, kAccelScale);
    m.sa = ss.accel_scale_sigma * r.normal3();
  }
  {
    Rng r = stream(seed, owner, kGyroScale);
    m.sg = ss.gyro_scale_sigma * r.normal3();
  }
  {
    Rng r = stream(seed, owner, kMisalignment);
    m.zeta_stat = spec.misalignment_rad + spec.misalignment_sigma_rad.cwiseProduct(r.normal3());
  }
  {
    Rng r = stream(seed, owner, kLeverArm);
    m.dlever_stat = spec.lever_arm_error_m + spec.lever_arm_error_sigma_m.cwiseProduct(r.normal3());
  }
  m.step = 1.0 / spec.rate_hz;
  m.t0 = spec.time_offset_s;
  m.n = static_cast<std::size_t>(std::floor((duration_s - m.t0) * spec.rate_hz + 1e-9));
  if (m.n < 2) throw Error(fmt::format("SIMU {}: the flight is shorter than two samples", spec.sensor_id));
  m.grid.assign(m.n + 1, detail::GridPoint{});

  using G = detail::GridPoint;
  const FlexureSpec& fx = spec.flexure;
  Rng ra = stream(seed, owner, kAngularFlexure);
  Rng rl = stream(seed, owner, kLinearFlexure);
  for (int ax = 0; ax < 3; ++ax) {
    if (fx.angular_sigma_rad[ax] > 0.0)
      add_process(GaussMarkov::critically_damped(2, fx.angular_sigma_rad[ax], fx.angular_tau_s[ax]), m.step, ra, ax,
                  m.grid, &G::zf, &G::zfd, nullptr);
    if (fx.linear_sigma_m[ax] > 0.0)
      add_process(GaussMarkov::critically_damped(3, fx.linear_sigma_m[ax], fx.linear_tau_s[ax]), m.step, rl, ax, m.grid,
                  &G::rf, &G::rfd, &G::rfdd);
  }
  Rng rva = stream(seed, owner, kAngularVibration);
  for (const VibrationMode& mode : spec.vibration.angular)
    for (int ax = 0; ax < 3; ++ax)
      if (mode.sigma[ax] > 0.0)
        add_process(GaussMarkov::resonant2(mode.frequency_hz, mode.damping, mode.sigma[ax]), m.step, rva, ax, m.grid,
                    &G::zv, &G::zvd, nullptr);
  Rng rvl = stream(seed, owner, kLinearVibration);
  for (const VibrationMode& mode : spec.vibration.linear)
    for (int ax = 0; ax < 3; ++ax)
      if (mode.sigma[ax] > 0.0)
        add_process(GaussMarkov::resonant3_accel(mode.frequency_hz, mode.damping, mode.sigma[ax]), m.step, rvl, ax,
                    m.grid, &G::rv, &G::rvd, &G::rvdd);
}

// exp([ζ×]) and the left Jacobian J_l(ζ) from one sin/cos (half-angle form, no cancellation).
void rotation_and_jacobian(const Vec3& z, Mat3& rot, Mat3& jl) {
  const double a2 = z.squaredNorm(), a = std::sqrt(a2);
  double s_a, c1, c2;  // sin(a)/a, (1 - cos a)/a², (a - sin a)/a³
  if (a < 1e-4) {
    s_a = 1.0 - a2 / 6.0;
    c1 = 0.5 - a2 / 24.0;
    c2 = 1.0 / 6.0 - a2 / 120.0;
  } else {
    const double sh = std::sin(0.5 * a);
    s_a = std::sin(a) / a;
    c1 = 2.0 * sh * sh / a2;
    c2 = a < 0.1 ? 1.0 / 6.0 - a2 / 120.0 + a2 * a2 / 5040.0 - a2 * a2 * a2 / 362880.0 : (a - std::sin(a)) / (a2 * a);
  }
  const Mat3 k = core::skew(z);
  const Mat3 k2 = k * k;
  rot = Mat3::Identity() + s_a * k + c1 * k2;
  jl = Mat3::Identity() + c1 * k + c2 * k2;
}

// SIMU rate and specific force at t, and the quantities its truth needs.
struct SimuPoint {
  RateForce rf;
  Trajectory::Kinematics k;
  SimuModel::At at;
  Vec3 zeta, r;
  Mat3 c_ab;
};

SimuPoint simu_point(const Trajectory& traj, const SimuModel& m, double t) {
  SimuPoint p;
  p.k = traj.kinematics(t);
  p.at = m.interp(t);
  const Trajectory::Kinematics& a = p.k;
  p.zeta = m.zeta_stat + p.at.zf + p.at.zv;
  p.r = m.spec.lever_arm_m + m.dlever_stat + p.at.rf + p.at.rv;
  Mat3 rot, jl;
  rotation_and_jacobian(p.zeta, rot, jl);
  p.c_ab = rot * m.c_ab_nom;
  const Vec3& w = a.omega_ia_a_radps;
  const Vec3& wie = a.omega_ie_a;
  const Vec3& r = p.r;
  // Normal gravity at the SIMU minus at the MINS, in n of the MINS, to first order in |r|/R (the
  // second order is ~γ(|r|/R)² ≈ 1e-11 m/s²): the SIMU's down axis is tilted by its latitude and
  // longitude offsets, and γ changes with its latitude and height offsets.
  const Vec3 dn = a.c_an * r;
  const double dlat = dn.x() / a.rm_h;
  const double gs = a.gamma_mps2 + a.dgamma_dlat * dlat - a.dgamma_dh * dn.z();
  const Vec3 dg_n(-gs * dlat, -gs * dn.y() / a.rn_h, gs - a.gamma_mps2);
  const Vec3 f_a = a.f_a_mps2 + a.omega_dot_ia_a_radps2.cross(r) + w.cross(w.cross(r)) - wie.cross(wie.cross(r)) +
                   2.0 * w.cross(p.at.r_d) + p.at.r_dd - a.c_an.transpose() * dg_n;
  p.rf.f_b_mps2 = p.c_ab * f_a;
  p.rf.omega_ib_b_radps = p.c_ab * w - jl * p.at.zeta_d;
  return p;
}

SimuTruthSample truth_of_point(const Trajectory& traj, const SimuModel& m, const SimuPoint& p, double t) {
  const Trajectory::Kinematics& a = p.k;
  SimuTruthSample s;
  s.stamp_ns = traj.stamp_of(t);
  // Exact position and velocity through ECEF; attitude in the SIMU's own NED frame.
  const Mat3 c_ne = core::dcm_ne(a.lat_rad, a.lon_rad);
  const Vec3 dn = a.c_an * p.r;
  const Vec3 p_e = core::geodetic_to_ecef(a.lat_rad, a.lon_rad, a.h_m) + c_ne * dn;
  const Vec3 llh = core::ecef_to_geodetic(p_e, a.lat_rad + dn.x() / a.rm_h);
  s.lat_rad = llh.x();
  s.lon_rad = llh.y();
  s.h_m = llh.z();
  const Mat3 c_ns_e = core::dcm_ne(s.lat_rad, s.lon_rad);
  const Mat3 c_nm_ns = c_ns_e.transpose() * c_ne;  // n at the MINS -> n at the SIMU
  const Vec3 w_ea = a.omega_ia_a_radps - a.omega_ie_a;
  s.vel_n_mps = c_nm_ns * (a.vel_n_mps + a.c_an * (w_ea.cross(p.r) + p.at.r_d));
  s.q_bn = Quat(c_nm_ns * a.c_an * p.c_ab.transpose()).normalized();
  s.omega_ib_b_radps = p.rf.omega_ib_b_radps;
  s.f_b_mps2 = p.rf.f_b_mps2;
  s.zeta_stat_rad = m.zeta_stat;
  s.zeta_flex_rad = p.at.zf;
  s.zeta_vib_rad = p.at.zv;
  s.zeta_rad = p.zeta;
  s.zeta_rate_radps = p.at.zeta_d;
  s.q_ab = Quat(p.c_ab).normalized();
  s.lever_arm_m = p.r;
  s.lever_arm_rate_mps = p.at.r_d;
  s.dlever_stat_m = m.dlever_stat;
  s.dlever_flex_m = p.at.rf;
  s.dlever_vib_m = p.at.rv;
  s.accel_bias_mps2 = m.ba;
  s.gyro_bias_radps = m.bg;
  return s;
}

SimuTruthSample simu_truth_of(const Trajectory& traj, const SimuModel& m, double t) {
  return truth_of_point(traj, m, simu_point(traj, m, t), t);
}

// 4-point Gauss-Lobatto on [0, 1]: exact for degree 5, and its end nodes are the sample times,
// so each interval costs two new evaluations besides the sample's own truth.
constexpr double kLobattoEnd = 1.0 / 12.0;
constexpr double kLobattoMid = 5.0 / 12.0;
const double kLobattoNode = 0.5 * (1.0 - 1.0 / std::sqrt(5.0));

void lobatto(const Trajectory& traj, const SimuModel& m, double a, double b, const RateForce& fa, const RateForce& fb,
             core::ImuIncrement& inc) {
  const double h = b - a;
  const RateForce f1 = simu_point(traj, m, a + kLobattoNode * h).rf;
  const RateForce f2 = simu_point(traj, m, b - kLobattoNode * h).rf;
  inc.dtheta_b_rad += h * (kLobattoEnd * (fa.omega_ib_b_radps + fb.omega_ib_b_radps) +
                           kLobattoMid * (f1.omega_ib_b_radps + f2.omega_ib_b_radps));
  inc.dv_b_mps += h * (kLobattoEnd * (fa.f_b_mps2 + fb.f_b_mps2) + kLobattoMid * (f1.f_b_mps2 + f2.f_b_mps2));
}

// Exact increments over (t0, t1] given the rate/force at both ends; split at flight segment
// boundaries (the grid points are the Hermite knots, so every piece is smooth).
core::ImuIncrement simu_increment(const Trajectory& traj, const SimuModel& m, double t0, double t1, const RateForce& f0,
                                  const RateForce& f1) {
  core::ImuIncrement inc;
  const std::vector<double>& knots = traj.knots_s();
  auto it = std::upper_bound(knots.begin(), knots.end(), t0);
  double a = t0;
  RateForce fa = f0;
  while (it != knots.end() && *it < t1) {
    const double b = *it++;
    const RateForce fb = simu_point(traj, m, b).rf;
    lobatto(traj, m, a, b, fa, fb, inc);
    a = b;
    fa = fb;
  }
  lobatto(traj, m, a, t1, fa, f1, inc);
  return inc;
}

double quantise(double v, double q, double& residual) {
  if (q <= 0.0) return v;
  const double total = v + residual;
  const double out = q * std::round(total / q);
  residual = total - out;
  return out;
}

/// A sensor-level disturbance (ChannelDisturbance) as a sum of sinusoids per axis: each tone one,
/// each band kBandLines of equal amplitude at stratified random frequencies across it (a flat
/// spectrum of the band's rms, nothing outside it), every phase random. The increment over an
/// interval is the exact integral of the sum.
class Disturbance {
 public:
  static constexpr int kBandLines = 64;

  Disturbance(const ChannelDisturbance& d, Rng& r) {
    constexpr double kTwoPi = 2.0 * units::kPi;
    for (const auto& t : d.tones)
      for (int i = 0; i < 3; ++i)
        if (t.amplitude[i] != 0.0) lines_[i].push_back({kTwoPi * t.frequency_hz, t.amplitude[i], kTwoPi * r.uniform()});
    for (const auto& b : d.bands)
      for (int i = 0; i < 3; ++i) {
        if (b.rms[i] == 0.0) continue;
        const double amp = b.rms[i] * std::sqrt(2.0 / kBandLines);
        for (int j = 0; j < kBandLines; ++j) {
          const double f = b.lo_hz + (j + r.uniform()) * (b.hi_hz - b.lo_hz) / kBandLines;
          lines_[i].push_back({kTwoPi * f, amp, kTwoPi * r.uniform()});
        }
      }
  }
  bool empty() const { return lines_[0].empty() && lines_[1].empty() && lines_[2].empty(); }
  /// ∫ over [ta, tb] of the disturbance, per axis.
  Vec3 integral(double ta, double tb) const {
    Vec3 v = Vec3::Zero();
    for (int i = 0; i < 3; ++i)
      for (const Line& l : lines_[i])
        v[i] += l.amp / l.w * (std::cos(l.w * ta + l.phase) - std::cos(l.w * tb + l.phase));
    return v;
  }

 private:
  struct Line {
    double w, amp, phase;  // [rad/s], [unit of the channel], [rad]
  };
  std::array<std::vector<Line>, 3> lines_;
};

void run_simu(const Trajectory& traj, const SimuModel& m, std::uint64_t seed, const SimOptions& opt, SimuStream& out) {
  const SimuSpec& spec = m.spec;
  out.spec = spec;
  out.sensor_id = spec.sensor_id;
  out.r_a_m = spec.lever_arm_m;
  out.c_ab = m.c_ab_nom;
  out.accel_bias_mps2 = m.ba;
  out.gyro_bias_radps = m.bg;
  out.accel_scale = m.sa;
  out.gyro_scale = m.sg;
  out.zeta_stat_rad = m.zeta_stat;
  out.dlever_stat_m = m.dlever_stat;
  SimuPoint prev = simu_point(traj, m, m.t0);
  out.initial = truth_of_point(traj, m, prev, m.t0);
  out.imu.clear();
  out.imu_ideal.clear();
  out.truth.clear();
  out.imu.reserve(m.n);
  if (opt.imu_ideal) out.imu_ideal.reserve(m.n);
  if (opt.simu_truth) out.truth.reserve(m.n);

  const std::uint64_t owner = 1 + static_cast<std::uint64_t>(spec.sensor_id);
  Rng rg = stream(seed, owner, kGyroNoise), ra = stream(seed, owner, kAccelNoise);
  const double T = m.step;
  const double ng = spec.sensors.gyro_noise_radps_rthz * std::sqrt(T);
  const double na = spec.sensors.accel_noise_mps2_rthz * std::sqrt(T);
  Vec3 res_g = Vec3::Zero(), res_a = Vec3::Zero();
  Rng rd = stream(seed, owner, kSensorDisturbance);
  const Disturbance dist_g(spec.sensors.disturbance.gyro, rd), dist_a(spec.sensors.disturbance.accel, rd);
  for (std::size_t k = 1; k <= m.n; ++k) {
    const double ta = m.grid_time(k - 1), tb = m.grid_time(k);
    const SimuPoint cur = simu_point(traj, m, tb);
    core::ImuIncrement ideal = simu_increment(traj, m, ta, tb, prev.rf, cur.rf);
    ideal.stamp_ns = traj.stamp_of(tb);
    ideal.dt_s = T;
    ideal.seq = k - 1;
    if (opt.imu_ideal) out.imu_ideal.push_back(ideal);
    if (opt.simu_truth) out.truth.push_back(truth_of_point(traj, m, cur, tb));
    prev = cur;

    core::ImuIncrement meas = ideal;
    const Vec3 zg = rg.normal3(), za = ra.normal3();
    const Vec3 dg = dist_g.empty() ? Vec3::Zero() : dist_g.integral(ta, tb);
    const Vec3 da = dist_a.empty() ? Vec3::Zero() : dist_a.integral(ta, tb);
    for (int i = 0; i < 3; ++i) {
      const double g = (1.0 + m.sg[i]) * ideal.dtheta_b_rad[i] + m.bg[i] * T + ng * zg[i] + dg[i];
      const double a = (1.0 + m.sa[i]) * ideal.dv_b_mps[i] + m.ba[i] * T + na * za[i] + da[i];
      meas.dtheta_b_rad[i] = quantise(g, spec.sensors.gyro_quantum_rad, res_g[i]);
      meas.dv_b_mps[i] = quantise(a, spec.sensors.accel_quantum_mps, res_a[i]);
    }
    out.imu.push_back(meas);
  }
}

}  // namespace

void simulate(const Scenario& scenario, std::uint64_t seed, SimResult& r, const SimOptions& options) {
  scenario.validate();
  r.seed = seed;
  r.scenario = scenario;
  auto traj = std::make_shared<const Trajectory>(scenario.flight);
  r.trajectory = traj;
  const double dur = traj->duration_s();

  // MINS: truth at its stamps, output with the configured errors.
  const MinsSpec& ms = scenario.mins;
  const auto nm = static_cast<std::size_t>(std::floor(dur * ms.rate_hz + 1e-9));
  r.truth.clear();
  r.mins.clear();
  r.mins_imu.clear();
  r.truth.reserve(nm + 1);
  r.mins.reserve(nm + 1);
  const MinsErrors& me = ms.errors;
  Rng r_att = stream(seed, 0, kMinsAttitude), r_vel = stream(seed, 0, kMinsVelocity),
      r_pos = stream(seed, 0, kMinsPosition), r_rate = stream(seed, 0, kMinsRate), r_acc = stream(seed, 0, kMinsAccel);
  const Quat q_bias = core::rotvec_to_quat(-me.attitude_bias_rad);
  const bool att_err = me.attitude_bias_rad != Vec3::Zero() || me.attitude_noise_rad > 0.0;
  for (std::size_t k = 0; k <= nm; ++k) {
    const TruthSample t = traj->at(static_cast<double>(k) / ms.rate_hz);
    r.truth.push_back(t);
    core::NavSample n = nav_of(t);
    n.seq = k;
    // Each error has its own stream and draws only when configured, so the error-free MINS is
    // exactly the truth and switching one error on does not change the others.
    if (att_err) {
      const Vec3 e =
          me.attitude_noise_rad > 0.0 ? (me.attitude_noise_rad * r_att.normal3()).eval() : Vec3::Zero().eval();
      n.q_an = (core::rotvec_to_quat(-e) * q_bias * n.q_an).normalized();
    }
    n.vel_n_mps += me.velocity_bias_mps;
    if (me.velocity_noise_mps > 0.0) n.vel_n_mps += me.velocity_noise_mps * r_vel.normal3();
    if (me.position_noise_m > 0.0) {
      const Vec3 dp = me.position_noise_m * r_pos.normal3();
      const core::EarthRadii er = core::earth_radii(t.lat_rad);
      n.lat_rad += dp.x() / (er.rm_m + t.h_m);
      n.lon_rad += dp.y() / ((er.rn_m + t.h_m) * std::cos(t.lat_rad));
      n.h_m -= dp.z();
    }
    if (me.rate_noise_radps > 0.0) n.omega_ia_a_radps += me.rate_noise_radps * r_rate.normal3();
    if (me.accel_noise_mps2 > 0.0) n.f_a_mps2 += me.accel_noise_mps2 * r_acc.normal3();
    r.mins.push_back(n);
  }
  if (ms.imu_output) {
    r.mins_imu.reserve(nm);
    for (std::size_t k = 1; k <= nm; ++k) {
      core::ImuIncrement inc =
          traj->increment(static_cast<double>(k - 1) / ms.rate_hz, static_cast<double>(k) / ms.rate_hz);
      inc.dt_s = 1.0 / ms.rate_hz;
      inc.seq = k - 1;
      r.mins_imu.push_back(inc);
    }
  }

  // Reuse the memory of a previous run if nobody else holds it (page faults are a large part of
  // a run's cost on a fresh allocation).
  if (!r.models || r.models.use_count() != 1) r.models = std::make_shared<detail::SimModels>();
  detail::SimModels& models = *r.models;
  models.traj = traj;
  models.simu.resize(scenario.simu.size());
  for (std::size_t i = 0; i < scenario.simu.size(); ++i) build_model(scenario.simu[i], dur, seed, models.simu[i]);
  r.simu.resize(scenario.simu.size());
  for (std::size_t i = 0; i < scenario.simu.size(); ++i) run_simu(*traj, models.simu[i], seed, options, r.simu[i]);
}

SimResult simulate(const Scenario& scenario, std::uint64_t seed, const SimOptions& options) {
  SimResult r;
  simulate(scenario, seed, r, options);
  return r;
}

TruthSample SimResult::aircraft_truth_at(double t_s) const {
  return trajectory->at(t_s);
}

std::vector<TruthSample> SimResult::aircraft_truth(double rate_hz) const {
  if (!(rate_hz > 0.0)) throw Error("aircraft_truth: rate must be > 0");
  const auto n = static_cast<std::size_t>(std::floor(trajectory->duration_s() * rate_hz + 1e-9));
  std::vector<TruthSample> out;
  out.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k) out.push_back(trajectory->at(static_cast<double>(k) / rate_hz));
  return out;
}

SimuTruthSample SimResult::simu_truth_at(std::size_t station, double t_s) const {
  if (!models || station >= models->simu.size())
    throw Error(fmt::format("simu_truth_at: no SIMU station {} (the run has {})", station, simu.size()));
  const SimuModel& m = models->simu[station];
  const double end = m.grid_time(m.n);
  if (t_s < m.t0 - 1e-9 || t_s > end + 1e-9)
    throw Error(
        fmt::format("simu_truth_at: t = {} s outside the SIMU {} grid [{}, {}] s", t_s, m.spec.sensor_id, m.t0, end));
  return simu_truth_of(*trajectory, m, std::min(std::max(t_s, m.t0), end));
}

std::vector<SimuTruthSample> SimResult::simu_truth(std::size_t station, double rate_hz) const {
  if (!(rate_hz > 0.0)) throw Error("simu_truth: rate must be > 0");
  if (!models || station >= models->simu.size())
    throw Error(fmt::format("simu_truth: no SIMU station {} (the run has {})", station, simu.size()));
  const SimuModel& m = models->simu[station];
  const double end = m.grid_time(m.n);
  std::vector<SimuTruthSample> out;
  for (std::size_t k = 0;; ++k) {
    const double t = m.t0 + static_cast<double>(k) / rate_hz;
    if (t > end + 1e-9) break;
    out.push_back(simu_truth_of(*trajectory, m, std::min(t, end)));
  }
  return out;
}

}  // namespace tadds::sim
