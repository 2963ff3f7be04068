// tadds montecarlo: the paper's Monte Carlo study (section 4) — study::run_monte_carlo over seeded
// runs on all cores, then CSV tables and time series, a Markdown summary (the paper's Table 5 with
// our numbers) and PNG plots (Figs. 5 and 6, mounting error, NEES) drawn by matplotlib (Agg).
// Same seeds, same bytes in every CSV, whatever the thread count.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "scripts.hpp"
#include "tadds/config/calibration.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/sim/scenario.hpp"
#include "tadds/study/montecarlo.hpp"

namespace tadds::cli {

namespace {

using study::AxisStats;
using study::MonteCarloResult;
using study::Quantity;

struct McOptions {
  std::string scenario_path, out_dir = "montecarlo";
  std::size_t runs = 30;
  std::string variants = "v,vatt,vatt-wavelet";
  std::uint64_t seed = 1;
  unsigned threads = 0;
  double eval_rate_hz = 10.0;
  double vel_rate_hz = 1.0;         // velocity-match rate
  double att_rate_hz = 20.0;        // attitude-match rate
  double propagation_step_s = 0.0;  // covariance propagation step (0: every SIMU sample)
  bool plots = true;
  std::string python = "/usr/bin/python3";
  bool warm_start = false;
  double warm_start_inflation = config::kWarmStartInflation;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<double> table_times(const MonteCarloResult& r) {
  std::vector<double> t = {10.0, 20.0, 30.0, 60.0, 90.0};  // the paper's instants, then the end
  const double end = r.runs[0][0].t_s.back();
  std::vector<double> out;
  for (double x : t) {
    if (x < end) out.push_back(x);
  }
  out.push_back(end);
  return out;
}

void write_table5(const MonteCarloResult& r, const std::string& path) {
  std::vector<std::string> cols = {"variant", "t_s", "quantity"};
  for (const char* k : {"mean", "rms", "sigma"}) {
    for (const char* a : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_arcmin", k, a));
  }
  // variant and quantity are written as their index (the CSV is numeric); the legend is in the comments
  std::vector<std::string> comments = {"Table 5 (paper) with our numbers: attitude errors over the runs, arcmin",
                                       "quantity: 0 = phi (SIMU attitude error, n), 1 = zeta (mounting, vs static + "
                                       "flexure, b), 2 = zeta_stat (the static part, the boresight, b)"};
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    comments.push_back(fmt::format("variant {} = {}", v, r.config.variants[v].name));
  }
  io::CsvWriter w(path, cols, comments);
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    for (double t : table_times(r)) {
      const std::size_t k = study::index_at(r, v, t);
      int qi = 0;
      for (Quantity q : {Quantity::kPhi, Quantity::kZeta, Quantity::kZetaStat}) {
        const AxisStats s = study::stats_at(r, v, q, k);
        std::vector<double> row = {static_cast<double>(v), r.runs[v][0].t_s[k], static_cast<double>(qi++)};
        for (const Eigen::Vector3d* x : {&s.mean, &s.rms, &s.sigma}) {
          for (int a = 0; a < 3; ++a) row.push_back(units::to_arcmin((*x)[a]));
        }
        w.row(row);
      }
    }
  }
  w.close();
}

void write_series(const MonteCarloResult& r, std::size_t v, const std::string& path) {
  std::vector<std::string> cols = {"t_s"};
  const auto add3 = [&](const std::string& name, const std::string& unit) {
    for (const char* a : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_{}", name, a, unit));
  };
  for (const char* q : {"phi", "zeta", "zeta_stat"}) {
    add3(fmt::format("{}_mean", q), "arcmin");
    add3(fmt::format("{}_rms", q), "arcmin");
    add3(fmt::format("{}_sigma", q), "arcmin");
  }
  add3("phi_run0", "arcmin");
  add3("gyro_rms", "dph");
  add3("gyro_sigma", "dph");
  add3("gyro_run0", "dph");
  add3("accel_rms", "ug");
  add3("accel_sigma", "ug");
  cols.insert(cols.end(), {"nees_mean", "nees_lo", "nees_hi", "nees_dof"});
  io::CsvWriter w(
      path, cols,
      {fmt::format("variant {}: errors over {} runs (seeds {}..{}), truth minus estimate", r.config.variants[v].name,
                   r.config.runs, r.config.first_seed, r.config.first_seed + r.config.runs - 1),
       "nees_lo/hi: two-sided 95% band of the mean NEES over the runs"});
  const auto& t = r.runs[v][0].t_s;
  std::vector<double> row;
  for (std::size_t k = 0; k < t.size(); ++k) {
    row.clear();
    row.push_back(t[k]);
    for (Quantity q : {Quantity::kPhi, Quantity::kZeta, Quantity::kZetaStat}) {
      const AxisStats s = study::stats_at(r, v, q, k);
      for (const Eigen::Vector3d* x : {&s.mean, &s.rms, &s.sigma}) {
        for (int a = 0; a < 3; ++a) row.push_back(units::to_arcmin((*x)[a]));
      }
    }
    for (int a = 0; a < 3; ++a) row.push_back(units::to_arcmin(r.runs[v][0].phi_err[k][a]));
    const AxisStats g = study::stats_at(r, v, Quantity::kGyroBias, k);
    for (int a = 0; a < 3; ++a) row.push_back(g.rms[a] / units::kDegPerHour_radps);
    for (int a = 0; a < 3; ++a) row.push_back(g.sigma[a] / units::kDegPerHour_radps);
    for (int a = 0; a < 3; ++a) row.push_back(r.runs[v][0].gyro_err[k][a] / units::kDegPerHour_radps);
    const AxisStats ab = study::stats_at(r, v, Quantity::kAccelBias, k);
    for (int a = 0; a < 3; ++a) row.push_back(ab.rms[a] / units::kMicroG_mps2);
    for (int a = 0; a < 3; ++a) row.push_back(ab.sigma[a] / units::kMicroG_mps2);
    const study::NeesStats n = study::nees_at(r, v, k);
    row.insert(row.end(), {n.mean, n.lo, n.hi, static_cast<double>(n.dof)});
    w.row(row);
  }
  w.close();
}

void write_runs(const MonteCarloResult& r, std::size_t v, const std::string& path) {
  std::vector<std::string> cols = {"run", "seed"};
  for (const char* q : {"phi_err", "zeta_err", "zeta_stat_err"}) {
    for (const char* a : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_arcmin", q, a));
  }
  for (const char* a : {"x", "y", "z"}) cols.push_back(fmt::format("gyro_err_{}_dph", a));
  cols.insert(cols.end(), {"vel_updates", "att_updates", "vel_rejected", "att_rejected", "health"});
  io::CsvWriter w(path, cols, {fmt::format("variant {}: errors at the end of each run", r.config.variants[v].name)});
  for (std::size_t i = 0; i < r.runs[v].size(); ++i) {
    const study::RunSeries& s = r.runs[v][i];
    std::vector<double> row = {static_cast<double>(i), static_cast<double>(r.config.first_seed + i)};
    for (const auto* x : {&s.phi_err.back(), &s.zeta_err.back(), &s.zeta_stat_err.back()}) {
      for (int a = 0; a < 3; ++a) row.push_back(units::to_arcmin((*x)[a]));
    }
    for (int a = 0; a < 3; ++a) row.push_back(s.gyro_err.back()[a] / units::kDegPerHour_radps);
    const auto& e = s.final_estimate;
    row.insert(row.end(), {static_cast<double>(e.vel_updates), static_cast<double>(e.att_updates),
                           static_cast<double>(e.vel_rejected), static_cast<double>(e.att_rejected),
                           static_cast<double>(e.health)});
    w.row(row);
  }
  w.close();
}

std::string summary_markdown(const MonteCarloResult& r, double wall_s, const McOptions& o) {
  std::string s;
  s += fmt::format("# Monte Carlo study: {} runs, scenario {}\n\n", r.config.runs, r.config.scenario.source);
  s += fmt::format(
      "Seeds {}..{}, {} s of flight, velocity match at {} Hz, attitude match at {} Hz, covariance propagation "
      "every {}, estimates evaluated at {} Hz{}. Wall time {:.2f} s.\n\n",
      r.config.first_seed, r.config.first_seed + r.config.runs - 1, r.duration_s, o.vel_rate_hz, o.att_rate_hz,
      o.propagation_step_s > 0.0 ? fmt::format("{} s", o.propagation_step_s) : std::string("SIMU sample"),
      r.config.eval_rate_hz,
      r.config.warm_start ? fmt::format("; warm start from an earlier flight's calibration (1-sigma x{:g})",
                                        r.config.warm_start_inflation)
                          : std::string(""),
      wall_s);
  s += "Attitude-misalignment estimation error (paper Table 5): SIMU attitude error phi (n frame: north, east, down), "
       "mean and RMS over the runs [arcmin], and the filter's RMS 1-sigma.\n\n";
  s += "| variant | t [s] | mean N | mean E | mean D | RMS N | RMS E | RMS D | sigma N | sigma E | sigma D |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto row = [&](std::size_t v, Quantity q, double t) {
    const std::size_t k = study::index_at(r, v, t);
    const AxisStats a = study::stats_at(r, v, q, k);
    std::string line = fmt::format("| {} | {:.0f} ", r.config.variants[v].name, r.runs[v][0].t_s[k]);
    for (const Eigen::Vector3d* x : {&a.mean, &a.rms, &a.sigma}) {
      for (int i = 0; i < 3; ++i) line += fmt::format("| {:.3f} ", units::to_arcmin((*x)[i]));
    }
    return line + "|\n";
  };
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    for (double t : table_times(r)) s += row(v, Quantity::kPhi, t);
  }
  s += "\nMounting misalignment zeta = zeta_stat + zeta_flex (SIMU axes x, y, z) [arcmin]:\n\n";
  s += "| variant | t [s] | mean x | mean y | mean z | RMS x | RMS y | RMS z | sigma x | sigma y | sigma z |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    for (double t : table_times(r)) s += row(v, Quantity::kZeta, t);
  }
  s += "\nStatic mounting misalignment zeta_stat (the boresight; SIMU axes x, y, z) [arcmin]:\n\n";
  s += "| variant | t [s] | mean x | mean y | mean z | RMS x | RMS y | RMS z | sigma x | sigma y | sigma z |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    for (double t : table_times(r)) s += row(v, Quantity::kZetaStat, t);
  }
  s += "\nGyro drift estimation error, RMS over the runs [deg/h] (filter RMS 1-sigma in brackets):\n\n";
  s += "| variant | t [s] | x | y | z |\n|---|---:|---:|---:|---:|\n";
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    for (double t : table_times(r)) {
      const std::size_t k = study::index_at(r, v, t);
      const AxisStats g = study::stats_at(r, v, Quantity::kGyroBias, k);
      s += fmt::format("| {} | {:.0f} ", r.config.variants[v].name, r.runs[v][0].t_s[k]);
      for (int i = 0; i < 3; ++i) {
        s += fmt::format("| {:.3f} ({:.3f}) ", g.rms[i] / units::kDegPerHour_radps,
                         g.sigma[i] / units::kDegPerHour_radps);
      }
      s += "|\n";
    }
  }
  s += "\nMean NEES over the runs (fraction of the evaluation instants inside the two-sided 95% band):\n\n";
  s += "| variant | dof | mean NEES | inside band |\n|---|---:|---:|---:|\n";
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    const std::size_t n = r.runs[v][0].t_s.size();
    double mean = 0;
    std::size_t in = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const study::NeesStats ns = study::nees_at(r, v, k);
      mean += ns.mean / static_cast<double>(n);
      in += ns.mean >= ns.lo && ns.mean <= ns.hi;
    }
    s += fmt::format("| {} | {} | {:.2f} | {:.0f} % |\n", r.config.variants[v].name, r.runs[v][0].nees_dof, mean,
                     100.0 * static_cast<double>(in) / static_cast<double>(n));
  }
  return s;
}

int run_montecarlo(const McOptions& o) {
  study::MonteCarloConfig c;
  c.scenario = o.scenario_path.empty() ? sim::default_scenario() : sim::load_scenario(o.scenario_path);
  c.runs = o.runs;
  c.first_seed = o.seed;
  c.threads = o.threads;
  c.eval_rate_hz = o.eval_rate_hz;
  c.warm_start = o.warm_start;
  c.warm_start_inflation = o.warm_start_inflation;
  const std::vector<std::string> names = split(o.variants);
  if (names.empty()) throw Error("--variants: give at least one of " + config::model_names());
  if (!(o.vel_rate_hz > 0.0) || !(o.att_rate_hz > 0.0)) throw Error("--vel-rate and --att-rate must be > 0");
  if (!(o.propagation_step_s >= 0.0)) throw Error("--propagation-step must be >= 0");
  for (const auto& n : names) c.variants.push_back(study::variant_spec(n));
  const double vel_rate_hz = o.vel_rate_hz, att_rate_hz = o.att_rate_hz, step_s = o.propagation_step_s;
  c.settings = [=](config::FilterSettings& f) {
    f.vel_rate_hz = vel_rate_hz;
    f.att_rate_hz = att_rate_hz;
    f.propagation_step_s = step_s;
  };
  std::filesystem::create_directories(o.out_dir);

  const bool tty = isatty(fileno(stderr)) != 0;
  const auto t0 = std::chrono::steady_clock::now();
  c.progress = [&](std::size_t done, std::size_t total) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int w = 30, fill = static_cast<int>(w * done / std::max<std::size_t>(total, 1));
    if (tty) {
      std::fprintf(stderr, "\r  [%s%s] %zu/%zu runs  %.1f s", std::string(fill, '#').c_str(),
                   std::string(w - fill, ' ').c_str(), done, total, el);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || done % std::max<std::size_t>(1, total / 10) == 0) {
      std::fprintf(stderr, "  %zu/%zu runs  %.1f s\n", done, total, el);
    }
    std::fflush(stderr);
  };
  std::fprintf(stderr, "tadds montecarlo: %zu runs x %zu variants (%s) on %s\n", c.runs, c.variants.size(),
               o.variants.c_str(), c.scenario.source.c_str());
  const MonteCarloResult r = study::run_monte_carlo(c);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::filesystem::path dir(o.out_dir);
  write_table5(r, (dir / "table5.csv").string());
  for (std::size_t v = 0; v < r.runs.size(); ++v) {
    write_series(r, v, (dir / fmt::format("series_{}.csv", names[v])).string());
    write_runs(r, v, (dir / fmt::format("runs_{}.csv", names[v])).string());
  }
  const std::string md = summary_markdown(r, wall, o);
  core::write_file_atomic((dir / "summary.md").string(), md, "summary");
  std::cout << md << std::flush;
  if (o.plots) {
    const std::string script = plot_script("plot_montecarlo.py");
    const std::string cmd =
        fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' 1>&2", o.python, script, o.out_dir, fmt::join(names, ","));
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      spdlog::warn(
          "plots not drawn: '{}' failed (exit {}); needs Python 3 with matplotlib (Debian: "
          "python3-matplotlib); the CSV files are complete",
          o.python, rc);
      return 2;
    }
  }
  std::fprintf(stderr, "tadds montecarlo: results in %s (%.2f s)\n", o.out_dir.c_str(), wall);
  return 0;
}

}  // namespace

void register_montecarlo(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<McOptions>();
  auto* sub = app.add_subcommand("montecarlo",
                                 "The paper's Monte Carlo study: V, V&ATT, V&ATT+wavelet over seeded runs, with "
                                 "tables and plots");
  sub->add_option("--scenario", o->scenario_path, "Scenario file (default: the built-in default scenario)");
  sub->add_option("--runs", o->runs, "Number of runs (seeds seed .. seed+runs-1)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
      ->capture_default_str();
  sub->add_option("--variants", o->variants,
                  "Comma-separated filter models: v, vatt, vatt-wavelet (the paper's); also vatt-rw (the paper's "
                  "random-walk flexure), vatt18 (the 18-state model on raw data), vatt24 (V&ATT with the "
                  "second-order angular flexure) and vatt30 (vatt24 plus the lever arm's linear flexure as states); "
                  "options follow the model, joined by '+': +denoise=off|on|auto (the wavelet denoising apart from "
                  "the model, as filter.denoise in an installation, --denoise in align), "
                  "+match_noise=installation|measured (filter.match_noise, --match-noise), "
                  "+att_match=point|mean|auto (filter.att_match, --att-match), +vibration_states=off|on|measured "
                  "(filter.vibration_states, --vibration-states), +vibration_source=unstated|motion|sensor "
                  "(filter.vibration_source, --vibration-source) and +att_rate_hz=HZ (filter.att_rate_hz, "
                  "--att-rate; over --att-rate for that variant), e.g. vatt30+match_noise=measured")
      ->capture_default_str();
  sub->add_option("--vel-rate", o->vel_rate_hz,
                  "Velocity-matching rate [Hz] (the study runs at the paper's rates, whatever the installation's "
                  "filter section says)")
      ->capture_default_str();
  sub->add_option("--att-rate", o->att_rate_hz, "Attitude-matching rate [Hz]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--propagation-step", o->propagation_step_s, "Covariance propagation step [s] (0: every sample)")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the first run")->capture_default_str();
  sub->add_option("--threads", o->threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0u, 1024u))
      ->capture_default_str();
  sub->add_option("--eval-rate", o->eval_rate_hz, "Evaluation instants per second")
      ->check(CLI::Range(1e-3, 1000.0))
      ->capture_default_str();
  sub->add_option("--out", o->out_dir, "Output directory")->capture_default_str();
  sub->add_option("--python", o->python, "Python 3 with matplotlib for the plots")->capture_default_str();
  sub->add_flag("!--no-plots", o->plots, "Write the CSV files and the summary only");
  sub->add_flag("--warm-start", o->warm_start,
                "Each run starts from the calibration of an earlier flight of the same aircraft (its true static "
                "mounting and lever arm, other sensor errors and noise), not from the installation's tolerances");
  sub->add_option("--warm-start-inflation", o->warm_start_inflation, "Factor on the calibration's 1-sigma")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  sub->callback([o, &ctx] { ctx.exit_code = run_montecarlo(*o); });
}

}  // namespace tadds::cli
