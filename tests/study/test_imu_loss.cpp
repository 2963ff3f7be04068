// Lost SIMU samples against the filter's sigma: the simulator's default flight (pylon station,
// vibration as motion) with 5 % of the SIMU increments dropped at random, aligned from the
// installation alone. The bridged gaps carry their interpolation error into the covariance, so the
// mounting error stays within 3 sigma on every axis for at least 99 % of the states after
// convergence; without that term it was about 23 % (docs/lab.md, "Loss and sigma").
#include <gtest/gtest.h>

#include <random>

#include "tadds/config/tuning.hpp"
#include "tadds/core/units.hpp"
#include "tadds/pipeline/aligner.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds {
namespace {

struct Score {
  std::size_t states = 0, beyond = 0;
  double final_sigma_rad = 0.0;
};

Score align_with_loss(unsigned seed, double loss) {
  const sim::Scenario sc = sim::default_scenario();
  const sim::SimResult r = sim::simulate(sc, seed);
  pipeline::Aligner a(config::aligner_config(sc.installation, r.simu[0].sensor_id));
  std::vector<pipeline::AlignmentEstimate> out;
  a.set_estimate_callback([&](const pipeline::AlignmentEstimate& e) { out.push_back(e); });
  std::vector<core::ImuIncrement> imu;
  std::mt19937_64 rng(1000 + seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& m : r.simu[0].imu)
    if (u(rng) >= loss) imu.push_back(m);
  pipeline::run_offline(a, r.mins, imu);
  Score s;
  bool converged = false;
  for (const auto& e : out) {
    converged = converged || (e.health & pipeline::kHealthConverged);
    if (!converged) continue;
    const auto t = r.simu_truth_at(0, core::ns_to_s(e.stamp_ns));
    const core::Vec3 err = e.zeta_rad - (t.zeta_stat_rad + t.zeta_flex_rad);
    ++s.states;
    for (int k = 0; k < 3; ++k)
      if (std::abs(err[k]) > 3.0 * e.zeta_sigma_rad[k]) {
        ++s.beyond;
        break;
      }
  }
  s.final_sigma_rad = out.back().zeta_sigma_rad.maxCoeff();
  return s;
}

TEST(ImuLoss, FivePercentLostKeepsTheMountingErrorWithinThreeSigma) {
  std::size_t states = 0, beyond = 0;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const Score lossy = align_with_loss(seed, 0.05), clean = align_with_loss(seed, 0.0);
    states += lossy.states;
    beyond += lossy.beyond;
    // The filter knows it saw less: its sigma at the end is larger than without loss.
    EXPECT_GT(lossy.final_sigma_rad, 1.2 * clean.final_sigma_rad) << "seed " << seed;
  }
  ASSERT_GT(states, 1500u);
  EXPECT_LE(static_cast<double>(beyond) / static_cast<double>(states), 0.01)
      << beyond << " of " << states << " states beyond 3 sigma";
}

}  // namespace
}  // namespace tadds
