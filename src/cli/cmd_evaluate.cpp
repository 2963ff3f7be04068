// tadds evaluate: alignment state files scored against the simulator's truth (study/evaluate.hpp):
// per quantity and axis the mean error (truth − estimate), the RMS over the runs, the filter's
// RMS 1σ, RMS/σ and the mean NEES, at chosen times, as a text table, CSV or JSON; optionally every
// state's error and σ over time (--series CSV) and their plot (--plot PNG, matplotlib).
//   tadds evaluate --states run1/align_1.csv run2/align_1.csv
//                  --truth run1/simu_1_truth.csv run2/simu_1_truth.csv --at 30,90
//   tadds evaluate --runs DIR --at 30,90 --plot zeta.png   (every subdirectory of DIR is a run)
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "scripts.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/units.hpp"
#include "tadds/io/sim_csv.hpp"
#include "tadds/io/state_csv.hpp"
#include "tadds/study/evaluate.hpp"

namespace tadds::cli {
namespace {

struct EvaluateOptions {
  std::vector<std::string> states, truth;
  std::string runs_dir, series, plot, python = "/usr/bin/python3";  // Debian's, with python3-matplotlib
  std::vector<double> at_s;
  std::uint32_t sensor_id = 1;
  double max_gap_s = 0.5;
  std::string format = "text", out;
  bool zeta_with_vibration = false;
};

/// Factor from SI to the unit the table prints each quantity in, and that unit.
std::pair<double, const char*> unit_of(study::Scored q) {
  switch (q) {
    case study::Scored::kPhi:
    case study::Scored::kZeta:
    case study::Scored::kZetaStat:
      return {1.0 / units::kArcminToRad, "arcmin"};
    case study::Scored::kGyroBias:
      return {1.0 / units::kDegPerHour_radps, "deg/h"};
    case study::Scored::kAccelBias:
      return {1.0 / units::kMicroG_mps2, "ug"};
    case study::Scored::kLeverArm:
      return {1.0, "m"};
  }
  return {1.0, ""};
}

std::string as_text(const std::vector<study::EvalRow>& rows) {
  std::string s =
      fmt::format("{:<11} {:>8} {:>4} {:>8}  {:>28}  {:>28}  {:>28}  {:>20}  {:>6}\n", "quantity", "t_s", "runs",
                  "unit", "mean error x y z", "RMS x y z", "RMS sigma x y z", "RMS/sigma x y z", "NEES");
  for (const auto& r : rows) {
    const auto [k, unit] = unit_of(r.quantity);
    const auto v = [&](const core::Vec3& x, double f) {
      return fmt::format("{:9.4g}{:9.4g}{:9.4g}", x.x() * f, x.y() * f, x.z() * f);
    };
    s += fmt::format("{:<11} {:>8g} {:>4} {:>8}  {:>28}  {:>28}  {:>28}  {:6.2f}{:6.2f}{:6.2f}  {:>6.2f}\n",
                     study::name_of(r.quantity), r.t_s, r.runs, unit, v(r.mean, k), v(r.rms, k), v(r.sigma_rms, k),
                     r.rms_over_sigma.x(), r.rms_over_sigma.y(), r.rms_over_sigma.z(), r.nees_mean);
  }
  return s + "NEES: mean over the runs of sum((error/sigma)^2), 3 dof (95 % band for N runs: chi2(3N)/N)\n";
}

std::string as_csv(const std::vector<study::EvalRow>& rows) {
  std::string s = "quantity,t_s,runs,unit";
  for (const char* w : {"mean", "rms", "sigma_rms", "rms_over_sigma"})
    for (const char* a : {"x", "y", "z"}) s += fmt::format(",{}_{}", w, a);
  s += ",nees_mean\n";
  for (const auto& r : rows) {
    const auto [k, unit] = unit_of(r.quantity);
    s += fmt::format("{},{},{},{}", study::name_of(r.quantity), r.t_s, r.runs, unit);
    for (const core::Vec3* x : {&r.mean, &r.rms, &r.sigma_rms})
      s += fmt::format(",{},{},{}", x->x() * k, x->y() * k, x->z() * k);
    s += fmt::format(",{},{},{},{}\n", r.rms_over_sigma.x(), r.rms_over_sigma.y(), r.rms_over_sigma.z(), r.nees_mean);
  }
  return s;
}

std::string as_json(const std::vector<study::EvalRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    const auto [k, unit] = unit_of(r.quantity);
    const auto v = [&](const core::Vec3& x, double f) { return std::vector<double>{x.x() * f, x.y() * f, x.z() * f}; };
    j.push_back({{"quantity", study::name_of(r.quantity)},
                 {"t_s", r.t_s},
                 {"runs", r.runs},
                 {"unit", unit},
                 {"mean", v(r.mean, k)},
                 {"rms", v(r.rms, k)},
                 {"sigma_rms", v(r.sigma_rms, k)},
                 {"rms_over_sigma", v(r.rms_over_sigma, 1.0)},
                 {"nees_mean", r.nees_mean}});
  }
  return j.dump(2) + "\n";
}

/// The runs of --runs DIR: each subdirectory holding the sensor's state file (align_<id>.csv, or
/// align/align_<id>.csv as `tadds run` and the lab write it) and its SIMU truth (simu_<id>_truth.csv
/// or truth_<id>.csv, also under sim/), in name order.
void runs_of_dir(const std::string& dir, std::uint32_t id, std::vector<std::string>& states,
                 std::vector<std::string>& truth) {
  namespace fs = std::filesystem;
  std::vector<fs::path> subdirs;
  for (const auto& d : fs::directory_iterator(dir))
    if (d.is_directory()) subdirs.push_back(d.path());
  std::sort(subdirs.begin(), subdirs.end());
  const auto first_of = [](const fs::path& d, std::initializer_list<std::string> names) -> std::string {
    for (const auto& n : names)
      if (fs::is_regular_file(d / n)) return (d / n).string();
    return {};
  };
  std::vector<std::string> skipped;
  for (const fs::path& d : subdirs) {
    const std::string st = first_of(d, {fmt::format("align_{}.csv", id), fmt::format("align/align_{}.csv", id)});
    const std::string tr = first_of(d, {fmt::format("simu_{}_truth.csv", id), fmt::format("truth_{}.csv", id),
                                        fmt::format("sim/simu_{}_truth.csv", id)});
    if (st.empty() || tr.empty()) {
      skipped.push_back(d.filename().string());
      continue;
    }
    states.push_back(st);
    truth.push_back(tr);
  }
  if (states.empty())
    throw Error(
        fmt::format("tadds evaluate: --runs {}: no subdirectory holds align_{}.csv (or align/align_{}.csv) "
                    "and simu_{}_truth.csv (or truth_{}.csv, sim/simu_{}_truth.csv)",
                    dir, id, id, id, id, id));
  if (!skipped.empty())
    std::cerr << fmt::format("tadds evaluate: --runs {}: {} subdirectories without both files skipped: {}\n", dir,
                             skipped.size(), fmt::join(skipped, " "));
}

/// Every state's error and σ of every run and quantity, one row each (units as in the table).
std::string series_csv(const std::vector<study::EvalRun>& runs) {
  std::string s = "run,quantity,unit,t_s,err_x,err_y,err_z,sigma_x,sigma_y,sigma_z\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (study::Scored q : study::kAllScored) {
      const auto [k, unit] = unit_of(q);
      for (const auto& p : study::error_series(runs[i], q)) {
        s += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i, study::name_of(q), unit, p.t_s, p.error.err.x() * k,
                         p.error.err.y() * k, p.error.err.z() * k, p.error.sigma.x() * k, p.error.sigma.y() * k,
                         p.error.sigma.z() * k);
      }
    }
  }
  return s;
}

int run_evaluate(EvaluateOptions o) {
  if (!o.runs_dir.empty()) {
    if (!o.states.empty() || !o.truth.empty()) throw Error("tadds evaluate: --runs DIR or --states/--truth, not both");
    runs_of_dir(o.runs_dir, o.sensor_id, o.states, o.truth);
  }
  if (o.states.empty() || o.truth.empty()) throw Error("tadds evaluate: give --states and --truth, or --runs DIR");
  if (o.truth.size() != 1 && o.truth.size() != o.states.size())
    throw Error(
        fmt::format("tadds evaluate: {} state files and {} truth files: give one truth for all, or one per "
                    "state file (in the same order)",
                    o.states.size(), o.truth.size()));
  std::vector<study::EvalRun> runs;
  for (std::size_t i = 0; i < o.states.size(); ++i) {
    study::EvalRun r;
    r.name = o.states[i];
    r.states = io::read_state_csv(o.states[i], o.sensor_id);
    r.truth = io::read_simu_truth_csv(o.truth.size() == 1 ? o.truth[0] : o.truth[i]);
    r.zeta_with_vibration = o.zeta_with_vibration;
    runs.push_back(std::move(r));
  }
  const auto rows = study::evaluate(runs, o.at_s, o.max_gap_s);
  const std::string text = o.format == "csv" ? as_csv(rows) : o.format == "json" ? as_json(rows) : as_text(rows);
  if (o.out.empty())
    std::cout << text;
  else
    core::write_file_atomic(o.out, text, "evaluation");
  if (o.series.empty() && o.plot.empty()) return 0;
  const std::string series_path =
      !o.series.empty()
          ? o.series
          : (std::filesystem::temp_directory_path() / fmt::format("tadds-evaluate-{}-series.csv", ::getpid())).string();
  core::write_file_atomic(series_path, series_csv(runs), "error series");
  int rc = 0;
  if (!o.plot.empty()) {
    const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' 1>&2", o.python,
                                        plot_script("plot_evaluate.py"), series_path, o.plot);
    const int st = std::system(cmd.c_str());
    if (st != 0) {
      std::cerr << fmt::format(
          "tadds evaluate: the plot was not drawn: '{}' failed (exit {}); needs Python 3 with matplotlib (Debian: "
          "python3-matplotlib); the tables are complete\n",
          o.python, st);
      rc = 2;
    }
  }
  if (o.series.empty()) std::filesystem::remove(series_path);
  return rc;
}

}  // namespace

void register_evaluate(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<EvaluateOptions>();
  auto* sub = app.add_subcommand("evaluate", "Score alignment state files against the simulator's truth");
  sub->add_option("--states", o->states, "state files (tadds align --out / --out-dir), one per run")
      ->check(CLI::ExistingFile);
  sub->add_option(
         "--truth", o->truth,
         "the runs' SIMU truth files (tadds simulate: simu_<id>_truth.csv): one for all, or one per state file")
      ->check(CLI::ExistingFile);
  sub->add_option("--runs", o->runs_dir,
                  "a directory of runs instead of --states/--truth: each subdirectory with align_<id>.csv (or "
                  "align/align_<id>.csv) and simu_<id>_truth.csv (or truth_<id>.csv, sim/simu_<id>_truth.csv)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--series", o->series, "also write every state's error and sigma over time (CSV, per run)");
  sub->add_option("--plot", o->plot,
                  "also draw the mounting and attitude errors with their 3 sigma over time, every run (PNG)");
  sub->add_option("--python", o->python, "Python 3 with matplotlib for --plot")->capture_default_str();
  sub->add_option("--at", o->at_s, "times [s] to score at (comma-separated)")->required()->delimiter(',');
  sub->add_option("--sensor-id", o->sensor_id, "the sensor the state files belong to")->capture_default_str();
  sub->add_option("--max-gap", o->max_gap_s, "the state used is at most this far [s] from each time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--format", o->format, "text, csv or json")
      ->check(CLI::IsMember({"text", "csv", "json"}))
      ->capture_default_str();
  sub->add_option("--out", o->out, "write to this file instead of stdout");
  sub->add_flag("--zeta-with-vibration", o->zeta_with_vibration,
                "score the total zeta against static + flexure + vibration (the instantaneous mounting): for runs "
                "aligned with filter.vibration_states on or measured, whose zeta_flex is the vibration angle");
  sub->callback([o, &ctx] { ctx.exit_code = run_evaluate(*o); });
}

}  // namespace tadds::cli
