#pragma once
// Scoring alignment states against a simulator's truth: per-axis error (truth − estimate), its
// RMS over runs, the filter's σ, RMS/σ and the NEES per quantity, at chosen times. `tadds
// evaluate` runs it on files; the Monte Carlo study defines its errors with errors_of() too.
//
// φ is the SIMU attitude error as a rotation vector in n: C_bn,true · C_bn,est^T = exp([φ×]).
// The NEES of a quantity uses the reported 1σ per axis (the state file carries no
// cross-covariances): Σ_i (e_i/σ_i)², 3 degrees of freedom; its mean over N runs is χ²(3N)/N.
#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/pipeline/alignment_estimate.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::study {

enum class Scored { kPhi, kZeta, kZetaStat, kGyroBias, kAccelBias, kLeverArm };
inline constexpr Scored kAllScored[] = {Scored::kPhi,      Scored::kZeta,      Scored::kZetaStat,
                                        Scored::kGyroBias, Scored::kAccelBias, Scored::kLeverArm};
/// "phi", "zeta", "zeta_stat", "gyro_bias", "accel_bias", "lever_arm".
const char* name_of(Scored q);

/// Truth − estimate and the estimate's 1σ for one quantity.
struct AxisError {
  core::Vec3 err = core::Vec3::Zero(), sigma = core::Vec3::Zero();
};
/// Every scored quantity of `e` against the truth at its stamp. ζ is scored against
/// ζ_stat + ζ_flex (+ ζ_vib with `zeta_with_vibration`: a filter that carried the vibration mode as
/// states, filter.vibration_states, reports the instantaneous mounting), ζ_stat against ζ_stat
/// alone; SI units (rad, rad/s, m/s², m).
AxisError error_of(Scored q, const pipeline::AlignmentEstimate& e, const sim::SimuTruthSample& truth,
                   bool zeta_with_vibration = false);

/// One run: its states and the truth of its SIMU (every sample, or any grid the states fall on).
struct EvalRun {
  std::string name;  ///< for messages (e.g. the state file)
  std::vector<pipeline::AlignmentEstimate> states;
  std::vector<sim::SimuTruthSample> truth;
  bool zeta_with_vibration = false;  ///< see error_of
};

/// Statistics over the runs of one quantity at one time.
struct EvalRow {
  Scored quantity = Scored::kPhi;
  double t_s = 0.0;  ///< the requested time (the states used are at most max_gap_s from it)
  int runs = 0;
  core::Vec3 mean = core::Vec3::Zero(), rms = core::Vec3::Zero(), sigma_rms = core::Vec3::Zero();
  core::Vec3 rms_over_sigma = core::Vec3::Zero();
  double nees_mean = 0.0;  ///< mean over runs of Σ (e/σ)², 3 dof
};

/// Scores every run at every time in `at_s` (seconds on the states' time base). A run without a
/// state within `max_gap_s` of a time, or a state without truth within 1 ms of its stamp, is an
/// error naming the run and the time.
std::vector<EvalRow> evaluate(const std::vector<EvalRun>& runs, const std::vector<double>& at_s,
                              double max_gap_s = 0.5);

/// One state of a run scored against the truth at its stamp (states without truth within 1 ms
/// are left out).
struct SeriesPoint {
  double t_s = 0.0;
  AxisError error;
};
std::vector<SeriesPoint> error_series(const EvalRun& run, Scored q);

}  // namespace tadds::study
