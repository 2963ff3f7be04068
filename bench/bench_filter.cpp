// Transfer alignment filter benchmarks (figures in docs/performance.md, "Transfer alignment filter").
//   cmake -S . -B build-bench -G Ninja -DTADDS_WITH_DDS=OFF -DTADDS_BUILD_BENCHMARKS=ON
//   cmake --build build-bench --target bench_filter && build-bench/bench/bench_filter
#include <benchmark/benchmark.h>

#include <random>

#include "tadds/config/tuning.hpp"
#include "tadds/filter/ekf.hpp"
#include "tadds/filter/measurements.hpp"
#include "tadds/filter/process_model.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/study/montecarlo.hpp"

using namespace tadds;

namespace {

template <class L>
filter::StateCov<L> some_covariance() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  filter::StateCov<L> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  filter::StateCov<L> p = a * a.transpose() * 1e-6;
  p.diagonal().array() += 1e-6;
  return p;
}

filter::ProcessInputs some_inputs() {
  filter::ProcessInputs in;
  in.C_bn = core::euler_to_dcm(core::Vec3(0.8, 0.05, 1.0));
  in.f_b_mps2 = core::Vec3(0.3, 0.1, -13.4);
  in.vel_n_mps = core::Vec3(120.0, 150.0, -2.0);
  in.lat_rad = 0.78;
  in.h_m = 5000.0;
  return in;
}

// One filter propagation step at the IMU rate: F and Q_c at the current state, Φ and Q_d, P ← ΦPΦᵀ + Q_d.
template <class L>
void BM_Propagate(benchmark::State& state) {
  filter::Ekf<L> f;
  f.reset(filter::StateVec<L>::Zero(), some_covariance<L>());
  const filter::ProcessInputs in = some_inputs();
  filter::ProcessNoise q;
  q.accel_mps2_rthz.setConstant(5e-4);
  q.gyro_radps_rthz.setConstant(8.7e-6);
  q.flex_rw_rad_rts.setConstant(1e-3);
  q.flex_tau_s.setConstant(0.47);
  q.flex2_beta_per_s.setConstant(6.7);  // used by the 24/30-state layouts only
  q.flex2_noise_radps2_rthz.setConstant(1e-2);
  q.lever_flex_beta_per_s.setConstant(3.0);
  q.lever_flex_noise_mps2_rthz.setConstant(0.05);
  for (auto _ : state) {
    const auto top = filter::ProcessModel<L>::jacobian_top(in);
    const auto qc = filter::ProcessModel<L>::noise_cov(in.C_bn, q);
    f.propagate(filter::ProcessModel<L>::discretise(top, qc, 0.005, q));
    benchmark::DoNotOptimize(f.P().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Propagate<filter::LayoutV>);
BENCHMARK(BM_Propagate<filter::LayoutVAtt18>);
BENCHMARK(BM_Propagate<filter::LayoutVAtt>);
BENCHMARK(BM_Propagate<filter::LayoutVAtt30>);

// One velocity-matching update: z, h, H, Joseph update.
template <class L>
void BM_VelocityUpdate(benchmark::State& state) {
  const filter::StateCov<L> p0 = some_covariance<L>();
  filter::Ekf<L> f;
  filter::VelocityMatch vm;
  vm.vel_simu_n_mps = core::Vec3(120.01, 150.0, -2.0);
  vm.vel_mins_n_mps = core::Vec3(120.0, 150.0, -2.0);
  vm.C_an = core::euler_to_dcm(core::Vec3(0.8, 0.05, 1.0));
  vm.omega_ia_a_radps = core::Vec3(0.01, 0.02, 0.05);
  vm.lever_arm_a_m = core::Vec3(-2, 4.5, 0.5);
  vm.R = core::Mat3::Identity() * 1e-4;
  filter::UpdateCounters c;
  for (auto _ : state) {
    f.reset(filter::StateVec<L>::Zero(), p0);
    const core::Vec3 nu = vm.z() - vm.h<L>(f.x());
    benchmark::DoNotOptimize(f.template update<3>(nu, vm.H<L>(), vm.R, filter::GateConfig{}, c));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VelocityUpdate<filter::LayoutV>);
BENCHMARK(BM_VelocityUpdate<filter::LayoutVAtt>);
BENCHMARK(BM_VelocityUpdate<filter::LayoutVAtt30>);

// One attitude-matching update: Z_obs, exact rotation-vector reading, h, H (SO(3) Jacobians), Joseph update.
template <class L>
void BM_AttitudeUpdate(benchmark::State& state) {
  const filter::StateCov<L> p0 = some_covariance<L>();
  filter::StateVec<L> x0 = filter::StateVec<L>::Zero();
  x0.template segment<3>(L::kZetaStat) = core::Vec3(0.01, 0.017, 0.017);
  filter::Ekf<L> f;
  filter::AttitudeMatch am;
  am.C_bn_simu = core::euler_to_dcm(core::Vec3(0.8, 0.05, 1.0));
  am.C_ab_nominal = core::Mat3::Identity();
  am.C_an = am.C_bn_simu * core::rotvec_to_dcm(core::Vec3(0.01, 0.0171, 0.0169));
  am.R = core::Mat3::Identity() * 1e-8;
  filter::UpdateCounters c;
  for (auto _ : state) {
    f.reset(x0, p0);
    const core::Vec3 nu = am.z() - am.h<L>(f.x());
    benchmark::DoNotOptimize(f.template update<3>(nu, am.H<L>(f.x()), am.R, filter::GateConfig{}, c));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AttitudeUpdate<filter::LayoutVAtt18>);
BENCHMARK(BM_AttitudeUpdate<filter::LayoutVAtt>);
BENCHMARK(BM_AttitudeUpdate<filter::LayoutVAtt30>);

// The whole offline pipeline per SIMU: input checks, (denoiser), mechanization, propagation at
// 200 Hz, velocity updates at 1 Hz, attitude updates at 20 Hz, estimates at 10 Hz; the samples of
// one 96 s default-scenario flight, in memory. Items = SIMU samples.
/// The samples of one 96 s default-scenario flight (seed 1), simulated once.
const sim::SimResult& default_flight() {
  static const sim::SimResult r = [] {
    sim::SimOptions o;
    o.simu_truth = false;
    o.imu_ideal = false;
    return sim::simulate(sim::default_scenario(), 1, o);
  }();
  return r;
}

void BM_AlignerOffline(benchmark::State& state) {
  const sim::SimResult& r = default_flight();
  // The paper's three variants at the paper's rates (velocity 1 Hz, attitude 20 Hz, every sample).
  const auto variant = static_cast<filter::Variant>(state.range(0));
  config::StationSpec st = r.scenario.installation.stations[0];
  st.filter.model = variant == filter::Variant::kV ? "v" : variant == filter::Variant::kVAtt ? "vatt" : "vatt-wavelet";
  study::paper_rates(st.filter);
  const pipeline::AlignerConfig cfg = config::aligner_config(st, r.scenario.installation.mins);
  const auto& nav = r.mins;
  const auto& imu = r.simu[0].imu;
  std::size_t estimates = 0;
  for (auto _ : state) {
    pipeline::Aligner a(cfg);
    a.set_estimate_callback([&](const pipeline::AlignmentEstimate&) { ++estimates; });
    pipeline::run_offline(a, nav, imu);
  }
  benchmark::DoNotOptimize(estimates);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * imu.size()));
  state.counters["x_realtime"] = benchmark::Counter(
      static_cast<double>(imu.size()) / 200.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(filter::variant_name(variant));
}
BENCHMARK(BM_AlignerOffline)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Same, V&ATT with the wing model (30 states) and the 5 Hz velocity match of the accuracy target;
// the argument is the covariance propagation step in ms (0: every SIMU sample).
void BM_AlignerOfflineWing(benchmark::State& state) {
  const sim::SimResult& r = default_flight();
  config::StationSpec st = r.scenario.installation.stations[0];
  st.filter.model = "vatt30";
  st.filter.vel_rate_hz = 5.0;
  st.filter.propagation_step_s = 1e-3 * static_cast<double>(state.range(0));
  const pipeline::AlignerConfig cfg = config::aligner_config(st, r.scenario.installation.mins);
  const auto& imu = r.simu[0].imu;
  for (auto _ : state) {
    pipeline::Aligner a(cfg);
    pipeline::run_offline(a, r.mins, imu);
    benchmark::DoNotOptimize(a.estimate().zeta_rad.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * imu.size()));
  state.counters["x_realtime"] = benchmark::Counter(
      static_cast<double>(imu.size()) / 200.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AlignerOfflineWing)->Arg(0)->Arg(20)->Unit(benchmark::kMillisecond);

// The paper's study: 30 runs x 3 variants, simulation included, on all cores (wall time).
void BM_MonteCarlo30x3(benchmark::State& state) {
  study::MonteCarloConfig c;
  c.scenario = sim::default_scenario();
  c.runs = 30;
  c.threads = static_cast<unsigned>(state.range(0));
  c.variants = {study::variant_spec("v"), study::variant_spec("vatt"), study::variant_spec("vatt-wavelet")};
  for (auto _ : state) benchmark::DoNotOptimize(study::run_monte_carlo(c).runs.size());
}
BENCHMARK(BM_MonteCarlo30x3)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
