#include "tadds/study/evaluate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"

namespace tadds::study {

const char* name_of(Scored q) {
  switch (q) {
    case Scored::kPhi:
      return "phi";
    case Scored::kZeta:
      return "zeta";
    case Scored::kZetaStat:
      return "zeta_stat";
    case Scored::kGyroBias:
      return "gyro_bias";
    case Scored::kAccelBias:
      return "accel_bias";
    case Scored::kLeverArm:
      return "lever_arm";
  }
  return "?";
}

AxisError error_of(Scored q, const pipeline::AlignmentEstimate& e, const sim::SimuTruthSample& tr,
                   bool zeta_with_vibration) {
  switch (q) {
    case Scored::kPhi:
      return {core::dcm_to_rotvec(tr.q_bn.toRotationMatrix() * e.q_bn.toRotationMatrix().transpose()), e.phi_sigma_rad};
    case Scored::kZeta:
      return {tr.zeta_stat_rad + tr.zeta_flex_rad + (zeta_with_vibration ? tr.zeta_vib_rad : core::Vec3::Zero()) -
                  e.zeta_rad,
              e.zeta_sigma_rad};
    case Scored::kZetaStat:
      return {tr.zeta_stat_rad - e.zeta_stat_rad, e.zeta_stat_sigma_rad};
    case Scored::kGyroBias:
      return {tr.gyro_bias_radps - e.gyro_bias_b_radps, e.gyro_bias_sigma_b_radps};
    case Scored::kAccelBias:
      return {tr.accel_bias_mps2 - e.accel_bias_b_mps2, e.accel_bias_sigma_b_mps2};
    case Scored::kLeverArm:
      return {tr.dlever_stat_m - e.lever_arm_err_a_m, e.lever_arm_err_sigma_a_m};
  }
  return {};
}

namespace {

template <class T, class StampOf>
const T* nearest(const std::vector<T>& v, core::TimeNs t_ns, StampOf stamp_of) {
  if (v.empty()) return nullptr;
  const auto it =
      std::lower_bound(v.begin(), v.end(), t_ns, [&](const T& x, core::TimeNs t) { return stamp_of(x) < t; });
  const T* best = nullptr;
  if (it != v.end()) best = &*it;
  if (it != v.begin()) {
    const T* before = &*std::prev(it);
    if (!best || t_ns - stamp_of(*before) <= stamp_of(*best) - t_ns) best = before;
  }
  return best;
}

}  // namespace

std::vector<EvalRow> evaluate(const std::vector<EvalRun>& runs, const std::vector<double>& at_s, double max_gap_s) {
  if (runs.empty()) throw Error("evaluate: no runs");
  std::vector<EvalRow> rows;
  for (double t : at_s) {
    const core::TimeNs t_ns = core::s_to_ns(t);
    // per run: the state nearest t and the truth at its stamp
    std::vector<std::pair<const pipeline::AlignmentEstimate*, const sim::SimuTruthSample*>> at;
    for (const EvalRun& r : runs) {
      const auto* e = nearest(r.states, t_ns, [](const pipeline::AlignmentEstimate& x) { return x.stamp_ns; });
      if (!e || std::llabs(e->stamp_ns - t_ns) > core::s_to_ns(max_gap_s))
        throw Error(fmt::format("evaluate: {}: no state within {} s of t = {} s", r.name, max_gap_s, t));
      const auto* tr = nearest(r.truth, e->stamp_ns, [](const sim::SimuTruthSample& x) { return x.stamp_ns; });
      if (!tr || std::llabs(tr->stamp_ns - e->stamp_ns) > 1'000'000)
        throw Error(
            fmt::format("evaluate: {}: no truth within 1 ms of the state at t = {} s (is it the truth of "
                        "this run's SIMU?)",
                        r.name, core::ns_to_s(e->stamp_ns)));
      at.emplace_back(e, tr);
    }
    const double n = static_cast<double>(at.size());
    for (Scored q : kAllScored) {
      EvalRow row;
      row.quantity = q;
      row.t_s = t;
      row.runs = static_cast<int>(at.size());
      core::Vec3 sq = core::Vec3::Zero(), sig2 = core::Vec3::Zero();
      for (std::size_t k = 0; k < at.size(); ++k) {  // at[k] is of runs[k]
        const AxisError a = error_of(q, *at[k].first, *at[k].second, runs[k].zeta_with_vibration);
        row.mean += a.err / n;
        sq += a.err.cwiseAbs2() / n;
        sig2 += a.sigma.cwiseAbs2() / n;
        double nees = 0.0;
        for (int i = 0; i < 3; ++i) nees += a.sigma[i] > 0.0 ? std::pow(a.err[i] / a.sigma[i], 2) : 0.0;
        row.nees_mean += nees / n;
      }
      row.rms = sq.cwiseSqrt();
      row.sigma_rms = sig2.cwiseSqrt();
      for (int i = 0; i < 3; ++i) row.rms_over_sigma[i] = row.sigma_rms[i] > 0.0 ? row.rms[i] / row.sigma_rms[i] : NAN;
      rows.push_back(row);
    }
  }
  return rows;
}

std::vector<SeriesPoint> error_series(const EvalRun& run, Scored q) {
  std::vector<SeriesPoint> out;
  out.reserve(run.states.size());
  for (const pipeline::AlignmentEstimate& e : run.states) {
    const auto* tr = nearest(run.truth, e.stamp_ns, [](const sim::SimuTruthSample& x) { return x.stamp_ns; });
    if (!tr || std::llabs(tr->stamp_ns - e.stamp_ns) > 1'000'000) continue;
    out.push_back({core::ns_to_s(e.stamp_ns), error_of(q, e, *tr, run.zeta_with_vibration)});
  }
  return out;
}

}  // namespace tadds::study
