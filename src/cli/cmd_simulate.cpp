// tadds simulate: a scenario file -> truth, MINS navigation and SIMU IMU files (docs/simulation.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/io/imu_csv.hpp"
#include "tadds/io/nav_csv.hpp"
#include "tadds/io/sim_csv.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/sim/simulate.hpp"
#include "tadds/version.hpp"

namespace tadds::cli {

namespace {

struct SimulateArgs {
  std::string scenario;
  std::string out;
  std::uint64_t seed = 0;
  bool seed_given = false;
  double truth_rate_hz = 0.0;
  double simu_truth_rate_hz = 0.0;
  bool ideal = false;
  bool quiet = false;
};

/// The bytes the files will take follow from the durations and rates: estimated (typical row
/// widths of each file) and checked against the free space before anything is simulated.
void check_output_size(const sim::Scenario& sc, const SimulateArgs& a) {
  const double t_s = sc.flight.duration_s();
  const double nav_rate = a.truth_rate_hz > 0.0 ? a.truth_rate_hz : sc.mins.rate_hz;
  double bytes = t_s * (nav_rate + sc.mins.rate_hz) * 420.0;  // truth.csv, mins_nav.csv
  for (const sim::SimuSpec& s : sc.simu) {
    const double truth_rate = a.simu_truth_rate_hz > 0.0 ? a.simu_truth_rate_hz : s.rate_hz;
    bytes += t_s * (s.rate_hz * (a.ideal ? 2.0 : 1.0) * 190.0 + truth_rate * 1500.0);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir = fs::absolute(a.out, ec);
  while (!dir.empty() && !fs::exists(dir, ec) && dir != dir.parent_path()) dir = dir.parent_path();
  const fs::space_info sp = fs::space(dir, ec);
  spdlog::info("tadds simulate: {:.0f} s of flight, about {:.0f} MB of files to write into {}", t_s, bytes / 1e6,
               a.out);
  if (!ec && static_cast<double>(sp.available) < 1.1 * bytes)
    throw Error(
        fmt::format("{}: the simulation's files need about {:.0f} MB, the file system has {:.0f} MB free "
                    "(shorten the flight, lower --simu-truth-rate-hz / --truth-rate-hz, or write elsewhere)",
                    a.out, bytes / 1e6, static_cast<double>(sp.available) / 1e6));
}

int run_simulate(const SimulateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Scenario sc = a.scenario.empty() ? sim::default_scenario() : sim::load_scenario(a.scenario);
  const std::uint64_t seed = a.seed_given ? a.seed : sc.seed;
  check_output_size(sc, a);
  sim::SimOptions opt;
  opt.imu_ideal = a.ideal;
  opt.simu_truth = a.simu_truth_rate_hz <= 0.0;
  const sim::SimResult r = sim::simulate(sc, seed, opt);

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw Error(fmt::format("{}: cannot create output directory: {}", a.out, ec.message()));
  const std::vector<std::string> comments = {
      fmt::format("tadds {} simulate: scenario {} ({}), seed {}", TADDS_VERSION_STRING, sc.source, sc.name, seed)};
  std::vector<std::string> written;
  auto path = [&](const std::string& name) {
    written.push_back((fs::path(a.out) / name).string());
    return written.back();
  };

  // What the filter may know, apart from the truth: `tadds align --installation DIR/installation.yaml`.
  core::write_file_atomic(path("installation.yaml"),
                          "# " + comments[0] + "\n# the installation of the scenario, without its truth\n" +
                              config::installation_to_yaml(sc.installation),
                          "installation");
  core::write_file_atomic(path("scenario.yaml"),
                          "# " + comments[0] +
                              "\n# every field of the scenario as run (tadds simulate --scenario "
                              "this-file)\n" +
                              sim::scenario_to_yaml(sc),
                          "scenario");
  {
    io::NavCsvWriter w(path("truth.csv"), {comments[0], "aircraft (MINS frame a) truth, error-free"});
    const std::vector<sim::TruthSample> tr = a.truth_rate_hz > 0.0 ? r.aircraft_truth(a.truth_rate_hz) : r.truth;
    for (std::size_t k = 0; k < tr.size(); ++k) w.write(sim::nav_of(tr[k], k));
    w.close();
  }
  io::write_nav_csv(path("mins_nav.csv"), r.mins, {comments[0], "MINS navigation output"});
  if (!r.mins_imu.empty()) io::write_imu_csv(path("mins_imu.csv"), r.mins_imu, {comments[0], "MINS IMU increments"});
  for (std::size_t i = 0; i < r.simu.size(); ++i) {
    const sim::SimuStream& s = r.simu[i];
    const std::string stem = fmt::format("simu_{}", s.sensor_id);
    const std::string what = fmt::format("SIMU {} '{}' at {} Hz", s.sensor_id, s.spec.name, s.spec.rate_hz);
    io::write_imu_csv(path(stem + "_imu.csv"), s.imu, {comments[0], what + ", sensor output"});
    if (a.ideal)
      io::write_imu_csv(path(stem + "_imu_ideal.csv"), s.imu_ideal,
                        {comments[0], what + ", exact increments without sensor errors"});
    const std::vector<std::string> tc = {comments[0], what + ", truth (row 0: start of the first IMU interval)"};
    if (a.simu_truth_rate_hz > 0.0) {
      const std::vector<sim::SimuTruthSample> st = r.simu_truth(i, a.simu_truth_rate_hz);
      io::write_simu_truth_csv(path(stem + "_truth.csv"), st.front(),
                               std::vector<sim::SimuTruthSample>(st.begin() + 1, st.end()), tc);
    } else {
      io::write_simu_truth_csv(path(stem + "_truth.csv"), s.initial, s.truth, tc);
    }
  }
  if (!a.quiet) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << fmt::format("tadds simulate: {} ({}), seed {}, {:.1f} s of flight, {} SIMU, {:.0f} ms\n", sc.source,
                             sc.name, seed, r.trajectory->duration_s(), r.simu.size(), ms);
    for (const auto& f : written) std::cout << "  wrote " << f << "\n";
  }
  return 0;
}

}  // namespace

void register_simulate(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub =
      app.add_subcommand("simulate", "Simulate a flight: truth, MINS navigation and SIMU IMU files from a scenario");
  sub->add_option("--scenario", args->scenario,
                  "Scenario file (YAML, docs/simulation.md); default: the built-in C-manoeuvre "
                  "(= examples/scenarios/c_manoeuvre.yaml)");
  sub->add_option("--out", args->out, "Output directory (created if missing)")->required();
  sub->add_option("--seed", args->seed, "Random seed (default: the scenario's 'seed')")
      ->each([args](const std::string&) { args->seed_given = true; });
  sub->add_option("--truth-rate-hz", args->truth_rate_hz, "Rate of truth.csv (default: the MINS rate)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--simu-truth-rate-hz", args->simu_truth_rate_hz,
                  "Rate of the simu_<id>_truth.csv files (default: every IMU sample)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--ideal", args->ideal, "Also write simu_<id>_imu_ideal.csv (the increments without sensor errors)");
  sub->add_flag("--quiet", args->quiet, "Do not list the files written");
  sub->callback([args, &ctx] { ctx.exit_code = run_simulate(*args); });
}

}  // namespace tadds::cli
