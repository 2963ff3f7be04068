#pragma once
// The flight and sensor simulator: one call turns a Scenario and a seed into the aircraft truth,
// the MINS navigation stream and, per SIMU station, its IMU increments and its own truth.
//
//   SimResult r = sim::simulate(sim::default_scenario(), seed);
//   r.truth[k], r.mins[k]          aircraft (MINS frame a) truth and MINS output, MINS rate, t = k/f_m
//   r.simu[i].imu[k]               SIMU i sample k: increments over (t_{k-1}, t_k] (with errors)
//   r.simu[i].imu_ideal[k]         the same without sensor errors (flexure and vibration included)
//   r.simu[i].truth[k]             SIMU truth at imu[k].stamp_ns; r.simu[i].initial at t_0
//   r.aircraft_truth(rate_hz), r.simu_truth(i, rate_hz), ..._at(t_s)   truth at any rate / time
//
// SIMU physics (docs/simulation.md): the SIMU sits at r(t) = r_nom + δr_stat + δr_flex(t) +
// δr_vib(t) (in a) from the MINS, with the true mounting C_ab(t) = exp([ζ(t)×]) C_ab_nom.
//   ω_ib^b = C_ab ω_ia^a − J_l(ζ) ζ̇                                 (J_l: SO(3) left Jacobian)
//   f^b    = C_ab [f^a + ω̇_ia×r + ω_ia×(ω_ia×r) − ω_ie×(ω_ie×r) + 2ω_ia×ṙ + r̈ − Δg]
// (Δg: normal gravity at the SIMU minus at the MINS; the ω_ie term is the centrifugal part that
// normal gravity already holds). The SIMU truth is expressed in the SIMU's own local-level frame
// (NED at the SIMU's latitude/longitude, which differs from the MINS's by ~|r|/R ≈ 1e-6 rad),
// i.e. exactly what a perfect mechanization of imu_ideal computes. Increments are 3-point
// Gauss-Legendre integrals per sample interval, split at the flight segment boundaries; flexure
// and vibration states are generated exactly (core/markov.hpp) on the SIMU sample grid and joined
// by Hermite polynomials (cubic for angles, quintic for the lever arm, so ṙ and r̈ are continuous).
//
// Deterministic: the same scenario and seed give the same bytes on any thread count; simulate()
// is re-entrant (no global state). Random streams: sim/random.hpp.

#include <memory>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/trajectory.hpp"

namespace tadds::sim {

/// Truth of one SIMU at one instant.
struct SimuTruthSample {
  core::TimeNs stamp_ns = 0;
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;  ///< SIMU position
  Vec3 vel_n_mps = Vec3::Zero();                   ///< SIMU velocity w.r.t. earth, NED at the SIMU
  Quat q_bn = Quat::Identity();                    ///< true SIMU attitude b -> n (n at the SIMU)
  Vec3 omega_ib_b_radps = Vec3::Zero();            ///< true rate (what an error-free gyro sees)
  Vec3 f_b_mps2 = Vec3::Zero();                    ///< true specific force
  Vec3 zeta_rad = Vec3::Zero();                    ///< total mounting misalignment ζ = stat + flex + vib (in b)
  Vec3 zeta_stat_rad = Vec3::Zero();               ///< static part (constant over the run)
  Vec3 zeta_flex_rad = Vec3::Zero();               ///< angular flexure
  Vec3 zeta_vib_rad = Vec3::Zero();                ///< angular vibration
  Vec3 zeta_rate_radps = Vec3::Zero();             ///< dζ/dt
  Quat q_ab = Quat::Identity();                    ///< true mounting a -> b
  Vec3 lever_arm_m = Vec3::Zero();         ///< true r(t) in a = nominal + dlever_stat + dlever_flex + dlever_vib
  Vec3 lever_arm_rate_mps = Vec3::Zero();  ///< dr/dt in a
  Vec3 dlever_stat_m = Vec3::Zero();       ///< δr, the constant lever-arm error
  Vec3 dlever_flex_m = Vec3::Zero();       ///< linear flexure
  Vec3 dlever_vib_m = Vec3::Zero();        ///< linear vibration
  Vec3 accel_bias_mps2 = Vec3::Zero();     ///< true accelerometer bias (b)
  Vec3 gyro_bias_radps = Vec3::Zero();     ///< true gyro bias (b)
};

/// Everything produced for one SIMU station.
struct SimuStream {
  SimuSpec spec;                 ///< the station as configured (sensor_id, name, rate, sensor spec, ...)
  std::uint32_t sensor_id = 0;   ///< = spec.sensor_id
  Vec3 r_a_m = Vec3::Zero();     ///< nominal lever arm (= spec.lever_arm_m)
  Mat3 c_ab = Mat3::Identity();  ///< nominal mounting a -> b (= spec.c_ab_nominal())
  // The random constants drawn for this run.
  Vec3 accel_bias_mps2 = Vec3::Zero(), gyro_bias_radps = Vec3::Zero();
  Vec3 accel_scale = Vec3::Zero(), gyro_scale = Vec3::Zero();  ///< scale-factor errors (dimensionless)
  Vec3 zeta_stat_rad = Vec3::Zero(), dlever_stat_m = Vec3::Zero();

  SimuTruthSample initial;                    ///< truth at the first grid point t_0 (= time_offset_s)
  std::vector<core::ImuIncrement> imu;        ///< sensor output, sample k over (t_{k-1}, t_k]
  std::vector<core::ImuIncrement> imu_ideal;  ///< exact increments of the truth (no sensor errors)
  std::vector<SimuTruthSample> truth;         ///< truth[k] at imu[k].stamp_ns
};

namespace detail {
struct SimModels;
}

struct SimResult {
  std::uint64_t seed = 0;
  Scenario scenario;
  std::shared_ptr<const Trajectory> trajectory;  ///< aircraft truth at any time (seconds from start)
  std::vector<TruthSample> truth;                ///< aircraft truth at the MINS stamps
  std::vector<core::NavSample> mins;             ///< MINS output (error-free unless configured)
  std::vector<core::ImuIncrement> mins_imu;      ///< MINS increments, if scenario.mins.imu_output
  std::vector<SimuStream> simu;                  ///< one per scenario.simu, same order

  /// Aircraft truth at `t_s` seconds from the start / at `rate_hz` from 0 to the end.
  TruthSample aircraft_truth_at(double t_s) const;
  std::vector<TruthSample> aircraft_truth(double rate_hz) const;
  /// SIMU `station` truth at any time within its sample grid / at `rate_hz` over the flight.
  SimuTruthSample simu_truth_at(std::size_t station, double t_s) const;
  std::vector<SimuTruthSample> simu_truth(std::size_t station, double rate_hz) const;

  std::shared_ptr<detail::SimModels> models;  ///< internal: the random processes of this run
};

/// What to store besides the sensor outputs (a Monte Carlo run that evaluates its errors at a few
/// instants can skip the per-sample SIMU truth and take simu_truth_at() where it needs it: the
/// run is faster and ~10 MB smaller). Skipping never changes the other outputs' bytes.
struct SimOptions {
  bool simu_truth = true;  ///< fill SimuStream::truth (one SimuTruthSample per IMU sample)
  bool imu_ideal = true;   ///< fill SimuStream::imu_ideal
};

/// Runs the scenario (validated first; tadds::Error on a bad one).
SimResult simulate(const Scenario& scenario, std::uint64_t seed, const SimOptions& options = {});
/// Same, into `out`, reusing its memory: a Monte Carlo loop that keeps one SimResult per thread
/// avoids re-faulting ~20 MB per run (docs/performance.md). The result equals simulate()'s.
void simulate(const Scenario& scenario, std::uint64_t seed, SimResult& out, const SimOptions& options = {});

}  // namespace tadds::sim
