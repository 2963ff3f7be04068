#include "tadds/study/montecarlo.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "tadds/config/calibration.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/filter/stats.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/study/evaluate.hpp"

namespace tadds::study {

namespace {

using core::Vec3;

config::StationSpec station_of(const MonteCarloConfig& cfg, const VariantSpec& v) {
  config::StationSpec st = cfg.scenario.installation.station(cfg.scenario.simu[cfg.station].sensor_id);
  st.filter.model = v.model;
  if (v.denoise) st.filter.denoise = v.denoise;
  if (v.match_noise_measured) st.filter.match_noise_measured = *v.match_noise_measured;
  if (v.att_match) st.filter.att_match = *v.att_match;
  if (v.vibration_states) st.filter.vibration_states = *v.vibration_states;
  if (v.vibration_source) st.filter.vibration_source = *v.vibration_source;
  if (cfg.settings) cfg.settings(st.filter);
  if (v.att_rate_hz) st.filter.att_rate_hz = *v.att_rate_hz;  // the variant's own, over the study's
  return st;
}

/// The warm start of a run: the same aircraft (its true static mounting and lever-arm error, as
/// drawn for the run) flown before with other sensor errors, noise and flexure (another seed),
/// aligned cold by the same variant; its final estimate as a calibration, inflated.
config::StationPrior previous_flight_prior(const MonteCarloConfig& cfg, const VariantSpec& v, std::uint64_t seed,
                                           const sim::SimResult& measured, sim::SimResult& scratch) {
  sim::Scenario prev = cfg.scenario;
  sim::SimuSpec& truth = prev.simu[cfg.station];
  truth.misalignment_rad = measured.simu[cfg.station].zeta_stat_rad;
  truth.misalignment_sigma_rad.setZero();
  truth.lever_arm_error_m = measured.simu[cfg.station].dlever_stat_m;
  truth.lever_arm_error_sigma_m.setZero();
  sim::SimOptions opt;
  opt.simu_truth = false;
  opt.imu_ideal = false;
  sim::simulate(prev, seed + 0x9E3779B97F4A7C15ULL, scratch, opt);  // another flight: another seed
  const config::StationSpec st = station_of(cfg, v);
  pipeline::Aligner a(config::aligner_config(st, cfg.scenario.installation.mins));
  pipeline::run_offline(a, scratch.mins, scratch.simu[cfg.station].imu);
  const config::StationCalibration cal = config::calibration_of(a.estimate(), st, v.model, 0.0);
  return config::warm_start_prior(cal, st, cfg.warm_start_inflation);
}

void run_variant(const MonteCarloConfig& cfg, const VariantSpec& v, const sim::SimResult& sr, RunSeries& out,
                 const config::StationPrior* prior) {
  const config::StationSpec st = station_of(cfg, v);
  pipeline::AlignerConfig ac = config::aligner_config(st, cfg.scenario.installation.mins, prior);
  ac.output_rate_hz = cfg.eval_rate_hz;
  if (cfg.customize) cfg.customize(ac);
  const core::TimeNs grid = static_cast<core::TimeNs>(std::llround(1e9 / cfg.eval_rate_hz));
  const core::TimeNs t0 = sr.trajectory->start_ns();
  const pipeline::StateModel model = pipeline::resolve_state_model(ac.variant, ac.model);
  const bool has_zeta = model != pipeline::StateModel::kV15;
  pipeline::Aligner a(ac);
  if (cfg.record_innovations) {
    a.set_innovation_callback([&](const pipeline::InnovationRecord& r) { out.innovations.push_back(r); });
  }
  // With a vibration mode (of the mounting) in the ζ_flex block the model's total ζ is the
  // instantaneous mounting, vibration included.
  const bool zeta_with_vibration = st.filter.vibration_states != config::VibrationStates::kOff &&
                                   st.filter.vibration_source != config::VibrationSource::kSensor;
  core::TimeNs last = std::numeric_limits<core::TimeNs>::min();
  a.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) {
    if (e.stamp_ns % grid != 0 || e.stamp_ns == last) return;  // health-change extras and the final repeat
    last = e.stamp_ns;
    const double t = core::ns_to_s(e.stamp_ns - t0);
    const pipeline::FilterSnapshot s = a.snapshot();
    const sim::SimuTruthSample tr = sr.simu_truth_at(cfg.station, t);
    const core::Mat3 C = tr.q_bn.toRotationMatrix();
    const Vec3 phi = core::dcm_to_rotvec(C * s.nav.q_bn.toRotationMatrix().transpose());
    const Vec3 zeta_true = tr.zeta_stat_rad + tr.zeta_flex_rad + (zeta_with_vibration ? tr.zeta_vib_rad : Vec3::Zero());
    out.t_s.push_back(t);
    out.phi_err.push_back(phi);
    out.phi_sig.push_back(e.phi_sigma_rad);
    // the errors as `tadds evaluate` scores them (study/evaluate.hpp)
    const auto push = [&](Scored q, std::vector<Vec3>& err, std::vector<Vec3>& sig) {
      const AxisError x = error_of(q, e, tr, zeta_with_vibration);
      err.push_back(x.err);
      sig.push_back(x.sigma);
    };
    push(Scored::kZeta, out.zeta_err, out.zeta_sig);
    push(Scored::kZetaStat, out.zeta_stat_err, out.zeta_stat_sig);
    push(Scored::kGyroBias, out.gyro_err, out.gyro_sig);
    push(Scored::kAccelBias, out.accel_err, out.accel_sig);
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

void paper_rates(config::FilterSettings& f) {
  f.vel_rate_hz = 1.0;
  f.att_rate_hz = 20.0;
  f.propagation_step_s = 0.0;
}

VariantSpec variant_spec(const std::string& name) {
  VariantSpec v;
  v.name = name;
  std::size_t at = name.find('+');
  v.model = name.substr(0, at);
  config::model_choice(v.model);  // throws listing the names
  while (at != std::string::npos) {
    const std::size_t next = name.find('+', at + 1);
    const std::string opt = name.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    const std::size_t eq = opt.find('=');
    const std::string key = opt.substr(0, eq), value = eq == std::string::npos ? "" : opt.substr(eq + 1);
    if (key == "denoise") {
      try {
        v.denoise = config::denoise_setting_from_string(value);
      } catch (const Error& e) {
        throw Error("variant '" + name + "': " + e.what());
      }
    } else if (key == "match_noise" && (value == "installation" || value == "measured")) {
      v.match_noise_measured = value == "measured";
    } else if (key == "att_match" && (value == "point" || value == "mean" || value == "auto")) {
      v.att_match = config::att_match_from_string(value);
    } else if (key == "vibration_states") {
      try {
        v.vibration_states = config::vibration_states_from_string(value);
      } catch (const Error& e) {
        throw Error("variant '" + name + "': " + e.what());
      }
    } else if (key == "vibration_source") {
      try {
        v.vibration_source = config::vibration_source_from_string(value);
      } catch (const Error& e) {
        throw Error("variant '" + name + "': " + e.what());
      }
    } else if (key == "att_rate_hz") {
      char* end = nullptr;
      const double hz = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(hz) || !(hz > 0.0))
        throw Error("variant '" + name + "': att_rate_hz '" + value + "': a rate in Hz > 0");
      v.att_rate_hz = hz;
    } else {
      throw Error("variant '" + name +
                  "': after the model only +denoise=off|on|auto, "
                  "+match_noise=installation|measured, +att_match=point|mean|auto, +vibration_states=off|on|measured, "
                  "+vibration_source=unstated|motion|sensor and +att_rate_hz=HZ are accepted");
    }
    at = next;
  }
  return v;
}

MonteCarloResult run_monte_carlo(const MonteCarloConfig& cfg) {
  if (cfg.variants.empty()) throw Error("monte carlo: no variants given");
  if (cfg.runs == 0) throw Error("monte carlo: runs must be >= 1");
  if (cfg.station >= cfg.scenario.simu.size()) {
    throw Error("monte carlo: scenario " + cfg.scenario.source + " has no SIMU station " + std::to_string(cfg.station));
  }
  if (!(cfg.eval_rate_hz > 0.0)) throw Error("monte carlo: eval_rate_hz must be > 0");
  cfg.scenario.validate();
  for (const VariantSpec& v : cfg.variants) {  // a variant's settings over the installation's, checked as its file is
    try {
      config::check_filter_settings(station_of(cfg, v));
    } catch (const Error& e) {
      throw Error(
          fmt::format("monte carlo: variant '{}' on {}: {}", v.name, cfg.scenario.installation.source, e.what()));
    }
  }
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
    sim::SimResult scratch, previous;  // reused: avoids re-faulting the big vectors per run
    sim::SimOptions opt;
    opt.simu_truth = false;  // truth is taken where it is needed (simu_truth_at)
    opt.imu_ideal = false;
    for (;;) {
      const std::size_t r = next.fetch_add(1);
      if (r >= cfg.runs) return;
      try {
        sim::simulate(cfg.scenario, cfg.first_seed + r, scratch, opt);
        for (std::size_t v = 0; v < cfg.variants.size(); ++v) {
          if (cfg.warm_start) {
            const config::StationPrior p =
                previous_flight_prior(cfg, cfg.variants[v], cfg.first_seed + r, scratch, previous);
            run_variant(cfg, cfg.variants[v], scratch, res.runs[v][r], &p);
          } else {
            run_variant(cfg, cfg.variants[v], scratch, res.runs[v][r], nullptr);
          }
        }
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
      return s.zeta_sig;
    case Quantity::kZetaStat:
      return s.zeta_stat_sig;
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
    if (k >= s.t_s.size()) {
      throw Error(fmt::format("variant {} ({}): evaluation instant {} asked, a run has {} (it ended earlier)", variant,
                              r.config.variants.at(variant).name, k, s.t_s.size()));
    }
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
  return index_at(r, 0, t_s);
}

std::size_t index_at(const MonteCarloResult& r, std::size_t variant, double t_s) {
  const auto& t = r.runs.at(variant).at(0).t_s;
  std::size_t best = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::fabs(t[k] - t_s) < std::fabs(t[best] - t_s)) best = k;
  }
  return best;
}

}  // namespace tadds::study
