#include "tadds/study/montecarlo.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/filter/stats.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/study/tuning.hpp"

namespace tadds::study {

namespace {

using core::Vec3;

void run_variant(const MonteCarloConfig& cfg, const VariantSpec& v, const sim::SimResult& sr, RunSeries& out) {
  pipeline::AlignerConfig ac = aligner_config_for(cfg.scenario, cfg.station, v.variant, v.model, v.denoise, v.tuning);
  ac.output_rate_hz = cfg.eval_rate_hz;
  if (cfg.customize) cfg.customize(ac);
  const core::TimeNs grid = static_cast<core::TimeNs>(std::llround(1e9 / cfg.eval_rate_hz));
  const core::TimeNs t0 = sr.trajectory->start_ns();
  const pipeline::StateModel model = pipeline::resolve_state_model(v.variant, v.model);
  const bool has_zeta = model != pipeline::StateModel::kV15;
  pipeline::Aligner a(ac);
  if (cfg.record_innovations) {
    a.set_innovation_callback([&](const pipeline::InnovationRecord& r) { out.innovations.push_back(r); });
  }
  core::TimeNs last = std::numeric_limits<core::TimeNs>::min();
  a.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) {
    if (e.stamp_ns % grid != 0 || e.stamp_ns == last) return;  // health-change extras and the final repeat
    last = e.stamp_ns;
    const double t = core::ns_to_s(e.stamp_ns - t0);
    const pipeline::FilterSnapshot s = a.snapshot();
    const sim::SimuTruthSample tr = sr.simu_truth_at(cfg.station, t);
    const core::Mat3 C = tr.q_bn.toRotationMatrix();
    const Vec3 phi = core::dcm_to_rotvec(C * s.nav.q_bn.toRotationMatrix().transpose());
    const Vec3 zeta_true = tr.zeta_stat_rad + tr.zeta_flex_rad;
    out.t_s.push_back(t);
    out.phi_err.push_back(phi);
    out.phi_sig.push_back(e.phi_sigma_rad);
    out.zeta_err.push_back(zeta_true - e.zeta_rad);
    out.zeta_stat_err.push_back(tr.zeta_stat_rad - e.zeta_rad);
    out.zeta_sig.push_back(e.zeta_sigma_rad);
    out.gyro_err.push_back(tr.gyro_bias_radps - e.gyro_bias_b_radps);
    out.gyro_sig.push_back(e.gyro_bias_sigma_b_radps);
    out.accel_err.push_back(tr.accel_bias_mps2 - e.accel_bias_b_mps2);
    out.accel_sig.push_back(e.accel_bias_sigma_b_mps2);
    out.vel_err.push_back(s.nav.vel_n_mps - tr.vel_n_mps);
    out.vel_sig.push_back(e.vel_err_sigma_n_mps);
    // NEES over the model's own states (truth minus estimate, common order)
    const int n = static_cast<int>(s.x_common.size());
    Eigen::VectorXd err(n);
    err.segment<3>(0) = s.nav.vel_n_mps - tr.vel_n_mps;
    err.segment<3>(3) = phi;
    err.segment<3>(6) = tr.accel_bias_mps2 - s.accel_bias_b_mps2;
    err.segment<3>(9) = tr.gyro_bias_radps - s.gyro_bias_b_radps;
    // the 18-state model's ζ is the constant ζ_stat (flexure is measurement noise there)
    if (has_zeta) err.segment<3>(12) = model == pipeline::StateModel::kVAtt18 ? tr.zeta_stat_rad : zeta_true;
    err.segment<3>(n - 3) = tr.dlever_stat_m;
    err -= s.x_common;
    const Eigen::LLT<Eigen::MatrixXd> llt(s.P_common);
    out.nees.push_back(llt.info() == Eigen::Success ? err.dot(llt.solve(err)) : std::nan(""));
    out.nees_dof = n;
  });
  pipeline::run_offline(a, sr.mins, sr.simu[cfg.station].imu);
  out.final_estimate = a.estimate();
  out.counters = a.counters();
}

}  // namespace

VariantSpec variant_spec(const std::string& name) {
  VariantSpec v;
  v.name = name;
  if (name == "vatt-rw") {
    v.variant = filter::Variant::kVAtt;
    v.tuning.flex = FlexModel::kRandomWalk;
    return v;
  }
  if (name == "vatt24") {  // V&ATT with the second-order flexure model
    v.variant = filter::Variant::kVAtt;
    v.model = pipeline::StateModel::kVAtt24;
    return v;
  }
  if (name == "vatt30") {  // V&ATT with the wing model: both flexures as states
    v.variant = filter::Variant::kVAtt;
    v.model = pipeline::StateModel::kVAtt30;
    return v;
  }
  if (name == "vatt18") {  // the wavelet variant's 18-state model on raw (not denoised) data
    v.variant = filter::Variant::kVAttWavelet;
    v.denoise = pipeline::DenoiseMode::kOff;
    return v;
  }
  v.variant = filter::parse_variant(name.c_str());
  return v;
}

MonteCarloResult run_monte_carlo(const MonteCarloConfig& cfg) {
  if (cfg.variants.empty()) throw Error("monte carlo: no variants given");
  if (cfg.station >= cfg.scenario.simu.size()) {
    throw Error("monte carlo: scenario " + cfg.scenario.source + " has no SIMU station " + std::to_string(cfg.station));
  }
  if (!(cfg.eval_rate_hz > 0.0)) throw Error("monte carlo: eval_rate_hz must be > 0");
  cfg.scenario.validate();
  MonteCarloResult res;
  res.config = cfg;
  res.duration_s = cfg.scenario.flight.duration_s();
  res.runs.assign(cfg.variants.size(), std::vector<RunSeries>(cfg.runs));

  unsigned threads = cfg.threads ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(cfg.runs, 1)));
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  std::exception_ptr failure;
  const auto worker = [&] {
    sim::SimResult scratch;  // reused: avoids re-faulting the big vectors per run
    sim::SimOptions opt;
    opt.simu_truth = false;  // truth is taken where it is needed (simu_truth_at)
    opt.imu_ideal = false;
    for (;;) {
      const std::size_t r = next.fetch_add(1);
      if (r >= cfg.runs) return;
      try {
        sim::simulate(cfg.scenario, cfg.first_seed + r, scratch, opt);
        for (std::size_t v = 0; v < cfg.variants.size(); ++v)
          run_variant(cfg, cfg.variants[v], scratch, res.runs[v][r]);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        if (!failure) failure = std::current_exception();
        next = cfg.runs;
        return;
      }
      std::lock_guard<std::mutex> lk(mu);
      ++done;
      if (cfg.progress) cfg.progress(done, cfg.runs);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  // every run of a variant must be on the same grid
  for (const auto& vr : res.runs) {
    for (const auto& rs : vr) {
      if (rs.t_s != vr.front().t_s) throw Error("monte carlo: runs produced different evaluation grids");
    }
  }
  return res;
}

namespace {
const std::vector<Eigen::Vector3d>& pick_err(const RunSeries& s, Quantity q) {
  switch (q) {
    case Quantity::kPhi:
      return s.phi_err;
    case Quantity::kZeta:
      return s.zeta_err;
    case Quantity::kZetaStat:
      return s.zeta_stat_err;
    case Quantity::kGyroBias:
      return s.gyro_err;
    case Quantity::kAccelBias:
      return s.accel_err;
    case Quantity::kVelocity:
      return s.vel_err;
  }
  return s.phi_err;
}
const std::vector<Eigen::Vector3d>& pick_sig(const RunSeries& s, Quantity q) {
  switch (q) {
    case Quantity::kPhi:
      return s.phi_sig;
    case Quantity::kZeta:
    case Quantity::kZetaStat:
      return s.zeta_sig;
    case Quantity::kGyroBias:
      return s.gyro_sig;
    case Quantity::kAccelBias:
      return s.accel_sig;
    case Quantity::kVelocity:
      return s.vel_sig;
  }
  return s.phi_sig;
}
}  // namespace

AxisStats stats_at(const MonteCarloResult& r, std::size_t variant, Quantity q, std::size_t k) {
  AxisStats st;
  const auto& runs = r.runs.at(variant);
  const double n = static_cast<double>(runs.size());
  for (const RunSeries& s : runs) {
    const Eigen::Vector3d& e = pick_err(s, q).at(k);
    st.mean += e / n;
    st.rms += e.cwiseAbs2() / n;
    st.sigma += pick_sig(s, q).at(k).cwiseAbs2() / n;
  }
  st.rms = st.rms.cwiseSqrt();
  st.sigma = st.sigma.cwiseSqrt();
  return st;
}

NeesStats nees_at(const MonteCarloResult& r, std::size_t variant, std::size_t k) {
  NeesStats st;
  const auto& runs = r.runs.at(variant);
  const double n = static_cast<double>(runs.size());
  for (const RunSeries& s : runs) st.mean += s.nees.at(k) / n;
  st.dof = runs.front().nees_dof;
  st.lo = filter::chi2_quantile(0.025, n * st.dof) / n;
  st.hi = filter::chi2_quantile(0.975, n * st.dof) / n;
  return st;
}

std::size_t index_at(const MonteCarloResult& r, double t_s) {
  const auto& t = r.runs.at(0).at(0).t_s;
  std::size_t best = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::fabs(t[k] - t_s) < std::fabs(t[best] - t_s)) best = k;
  }
  return best;
}

}  // namespace tadds::study
