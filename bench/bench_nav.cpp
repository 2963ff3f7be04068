// Navigation core and simulator benchmarks (figures in docs/performance.md).
//   cmake -S . -B build-bench -G Ninja -DTADDS_WITH_DDS=OFF -DTADDS_BUILD_BENCHMARKS=ON
//   cmake --build build-bench --target bench_nav && build-bench/bench/bench_nav
#include <benchmark/benchmark.h>

#include "tadds/core/markov.hpp"
#include "tadds/core/mechanization.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/sim/random.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/sim/trajectory.hpp"

using namespace tadds;

namespace {

// One mechanization step on exact C-manoeuvre increments at 200 Hz (cycled over the flight).
void BM_MechanizeStep(benchmark::State& state) {
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  std::vector<core::ImuIncrement> inc;
  for (int k = 1; k <= 19200; ++k) inc.push_back(traj.increment((k - 1) * 0.005, k * 0.005));
  const sim::TruthSample t0 = traj.at(0.0);
  core::NavState init;
  init.lat_rad = t0.lat_rad;
  init.lon_rad = t0.lon_rad;
  init.h_m = t0.h_m;
  init.vel_n_mps = t0.vel_n_mps;
  init.q_bn = t0.q_bn;
  core::NavState s = init;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t prev = k == 0 ? 0 : k - 1;
    s = core::mechanize_step(s, inc[prev], inc[k]);
    benchmark::DoNotOptimize(s);
    if (++k == inc.size()) {
      k = 0;
      s = init;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MechanizeStep);

void BM_TrajectoryTruth(benchmark::State& state) {
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.at(t));
    t += 0.0123;
    if (t > 96.0) t = 0.0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrajectoryTruth);

void BM_TrajectoryIncrement(benchmark::State& state) {
  const sim::Trajectory traj(sim::c_manoeuvre_plan());
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.increment(t, t + 0.005));
    t += 0.005;
    if (t > 95.0) t = 0.0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrajectoryIncrement);

void BM_NormalVariate(benchmark::State& state) {
  sim::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.normal());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NormalVariate);

// simulate() of the default scenario (96 s, MINS 100 Hz, one SIMU at 200 Hz).
// arg 0: a fresh SimResult per run (first-touch of ~20 MB of memory each time);
// arg 1: one SimResult reused across runs (the Monte Carlo pattern);
// arg 2: reused, without the per-sample SIMU truth and the ideal increments.
void BM_SimulateDefault(benchmark::State& state) {
  const sim::Scenario sc = sim::default_scenario();
  sim::SimOptions opt;
  if (state.range(0) == 2) opt.simu_truth = opt.imu_ideal = false;
  sim::SimResult r;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      sim::SimResult fresh = sim::simulate(sc, seed++, opt);
      benchmark::DoNotOptimize(fresh.simu[0].imu.back());
    } else {
      sim::simulate(sc, seed++, r, opt);
      benchmark::DoNotOptimize(r.simu[0].imu.back());
    }
  }
  // SIMU samples per second and the real-time factor.
  state.counters["simu_samples/s"] = benchmark::Counter(19200.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["x_realtime"] = benchmark::Counter(96.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateDefault)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_SimulateTwoStations(benchmark::State& state) {
  sim::Scenario sc = sim::default_scenario();
  config::StationSpec b = config::default_station();
  b.sensor_id = 2;
  b.rate_hz = 100.0;
  b.lever_arm_a_m = core::Vec3(-3.0, -7.5, 0.3);
  b.vibration.angular.resize(1);
  b.vibration.linear.resize(1);
  sim::add_station(sc, b, {});
  sim::SimResult r;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    sim::simulate(sc, seed++, r);
    benchmark::DoNotOptimize(r.simu[1].imu.back());
  }
}
BENCHMARK(BM_SimulateTwoStations)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
