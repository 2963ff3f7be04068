// tadds run: the all-in-one demo and the README's first command. Launches the three roles as
// separate processes on this host — `tadds align` (the alignment participant), `tadds mins` and
// `tadds simu` (every SIMU station of the scenario) — on the loopback-only participant profile,
// shows live progress read from the AlignmentState topic (per sensor: ζ error against the
// simulator's truth and its 1σ), stops every child cleanly on Ctrl-C or when one fails, and ends
// with a summary table and the plots (run directory: logs, align_<id>.csv, truth_<id>.csv, PNGs).
//
// Secured (--secure or --security DIR): every process has its own identity (mins, simu-<id> with
// one simu process per station, align, and monitor for this process's reader) on the secure
// participant profile; --secure without --security makes the PKI in RUN_DIR/security first
// (scripts/security-init.sh with the run's topics and stations). docs/security.md.
//
// Pacing: the MINS and SIMU publishers get one common start time (--start-at), so their streams
// stay in step on the stamps' time base; the alignment waits up to --mins-wait of SIMU time for
// MINS data (scaled with the speed by default, since wall-clock jitter scales with it).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "align_common.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "pacer.hpp"
#include "scenario_source.hpp"
#include "signals.hpp"
#include "supervisor.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/core/units.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/participant.hpp"
#include "tadds/io/csv.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::cli {
namespace {

struct RunOptions {
  ScenarioChoice scenario;
  std::string speed = "4";
  std::optional<std::string> variant;  ///< filter model (default: the installation's)
  std::string out_dir = "tadds-run";
  double mins_wait_s = 0.0;  ///< 0: max(1 s, speed / 2 s)
  bool reliable = false;
  bool secure = false;
  bool plots = true;
  std::string python = "/usr/bin/python3";
  double timeout_s = 600.0;
  std::string record_dir;  ///< also record the topics (`tadds record`) into this directory
  DdsOptions dds;
};

const char* kPlotScript = R"PY(#!/usr/bin/env python3
# Plots of a `tadds run`: per SIMU, the mounting misalignment error (truth - estimate) and the
# filter's 1-sigma, per axis. Usage: plot_run.py RUN_DIR SENSOR_ID[,SENSOR_ID...]
import sys, os
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

def load(path):
    # The first lines are '#' comments (what wrote the file), then the header row.
    with open(path) as f:
        return np.genfromtxt([l for l in f if not l.startswith("#")], delimiter=",", names=True)

d, ids = sys.argv[1], sys.argv[2].split(",")
AM = 180.0 * 60.0 / np.pi
for sid in ids:
    est = load(os.path.join(d, "align_%s.csv" % sid))
    tru = load(os.path.join(d, "truth_%s.csv" % sid))
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, a in enumerate("xyz"):
        z = np.interp(est["t_s"], tru["t_s"], tru["zeta_%s_rad" % a])
        err = (z - est["zeta_%s_rad" % a]) * AM
        sig = est["zeta_sigma_%s_rad" % a] * AM
        ax[i].plot(est["t_s"], err, label="error (truth - estimate)")
        ax[i].plot(est["t_s"], sig, "k--", lw=0.8, label="filter 1 sigma")
        ax[i].plot(est["t_s"], -sig, "k--", lw=0.8)
        ax[i].set_ylabel("zeta_%s [arcmin]" % a)
        ax[i].set_ylim(-max(5.0, 3 * np.nanmedian(sig)), max(5.0, 3 * np.nanmedian(sig)))
        ax[i].grid(True, alpha=0.3)
    ax[0].legend(loc="upper right")
    ax[0].set_title("tadds run: mounting misalignment of SIMU %s over DDS" % sid)
    ax[2].set_xlabel("time [s]")
    fig.tight_layout()
    out = os.path.join(d, "alignment_%s.png" % sid)
    fig.savefig(out, dpi=90)
    print(out)
)PY";

std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("tadds run: cannot find its own executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::vector<std::string> scenario_args(const RunOptions& o, bool with_seed) {
  std::vector<std::string> a;
  if (!o.scenario.path.empty()) a.insert(a.end(), {"--scenario", o.scenario.path});
  if (with_seed && o.scenario.seed) a.insert(a.end(), {"--seed", std::to_string(*o.scenario.seed)});
  return a;
}

std::string arcmin3(const core::Vec3& v, const char* fmtstr = "{:+6.2f}") {
  return fmt::format(fmt::runtime(std::string(fmtstr) + " " + fmtstr + " " + fmtstr), units::to_arcmin(v.x()),
                     units::to_arcmin(v.y()), units::to_arcmin(v.z()));
}

int run_run(const RunOptions& o) {
  const double speed = parse_speed(o.speed);
  if (speed == 0.0 && !o.reliable) {
    throw CLI::ValidationError("--speed", "'max' needs --reliable (best-effort IMU samples would be dropped)");
  }
  const sim::Scenario sc = load_scenario_choice(o.scenario);
  const std::uint64_t seed = seed_of(o.scenario, sc);
  const double mins_wait = o.mins_wait_s > 0.0 ? o.mins_wait_s : (speed == 0.0 ? 1e6 : std::max(1.0, speed / 2.0));
  const std::filesystem::path dir(o.out_dir);
  std::filesystem::create_directories(dir);
  // The states of an earlier run in this directory are outputs, not inputs of this one.
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    const std::string n = f.path().filename().string();
    if ((n.rfind("align_", 0) == 0 && f.path().extension() == ".csv") || n == "calibration.yaml")
      std::filesystem::remove(f.path());
  }
  // The alignment participant knows what an integrator's would: the installation, as a file.
  const std::string installation_file = (dir / "installation.yaml").string();
  core::write_file_atomic(installation_file, config::installation_to_yaml(sc.installation), "installation");
  const std::string model = o.variant ? *o.variant : sc.installation.stations.front().filter.model;

  // Truth for the progress display and the summary (the children simulate the same flight).
  std::cout << fmt::format("tadds run: scenario {} ({}), seed {}, {} SIMU, speed {}, domain {}, run directory {}\n",
                           sc.source, sc.name, seed, sc.simu.size(), o.speed, o.dds.domain, dir.string());
  sim::SimOptions sopt;
  sopt.simu_truth = false;
  sopt.imu_ideal = false;
  const sim::SimResult truth = sim::simulate(sc, seed, sopt);
  const double duration_s = truth.trajectory->duration_s();
  std::map<std::uint32_t, std::size_t> station;
  for (std::size_t i = 0; i < sc.simu.size(); ++i) station[sc.simu[i].sensor_id] = i;
  for (const auto& [id, st] : station) {
    io::CsvWriter w((dir / fmt::format("truth_{}.csv", id)).string(), {"t_s", "zeta_x_rad", "zeta_y_rad", "zeta_z_rad"},
                    {fmt::format("tadds run: true mounting misalignment zeta_stat + zeta_flex of SIMU {}", id)});
    for (double t = sc.simu[st].time_offset_s; t <= duration_s; t += 0.01) {
      const auto s = truth.simu_truth_at(st, t);
      const core::Vec3 z = s.zeta_stat_rad + s.zeta_flex_rad;
      w.row({t, z.x(), z.y(), z.z()});
    }
  }

  // DDS-Security: the PKI (made here unless --security names one) and this process's identity.
  DdsOptions dopt = o.dds;
  const bool secure = o.secure || !dopt.security_dir.empty();
  if (!dopt.identity.empty())
    throw CLI::ValidationError("--identity", "tadds run gives each of its processes its own identity");
  if (secure && !o.record_dir.empty())
    throw CLI::ValidationError("--record", "not with --secure: the recorder has no identity of its own in the PKI");
  if (secure && dopt.security_dir.empty()) {
    dopt.security_dir = std::filesystem::absolute(dir / "security").string();
    std::string stations;
    for (const auto& [id, st] : station) stations += (stations.empty() ? "" : ",") + std::to_string(id);
    const std::string log = (dir / "security-init.log").string();
    const int rc =
        run_security_init({dopt.security_dir, "--force", "--stations", stations, "--imu-topic", dopt.topics.imu,
                           "--nav-topic", dopt.topics.nav, "--alignment-topic", dopt.topics.alignment},
                          log);
    if (rc != 0)
      throw Error(fmt::format("tadds run: security-init.sh failed (exit {}); the end of {}:\n{}", rc, log,
                              Supervisor::tail(log, 15)));
    std::cout << fmt::format("tadds run: DDS-Security material for stations {} made in {}\n", stations,
                             dopt.security_dir);
  }
  if (secure) dopt.identity = "monitor";

  // Our own reader of the alignment states (progress, summary).
  const auto qos = load_role_profiles(dopt, "run");
  dds::Participant part(qos, dopt.profiles.participant, dopt.domain, log_security_events("run"));
  std::mutex mu;
  std::map<std::uint32_t, pipeline::AlignmentEstimate> latest;
  dds::Reader<tadds::AlignmentState> states(part, dopt.topics.alignment, dopt.profiles.alignment_reader,
                                            [&](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) {
                                              std::lock_guard<std::mutex> lk(mu);
                                              latest[m.sensor_id()] = dds::from_msg(m);
                                            });

  const std::string exe = self_exe();
  const std::string imu_w = o.reliable ? "tadds.imu.reliable.writer" : o.dds.profiles.imu_writer;
  const std::string imu_r = o.reliable ? "tadds.imu.reliable.reader" : o.dds.profiles.imu_reader;
  const std::string nav_w = o.reliable ? "tadds.nav.lossless.writer" : o.dds.profiles.nav_writer;
  const std::string nav_r = o.reliable ? "tadds.nav.lossless.reader" : o.dds.profiles.nav_reader;
  dopt.participant_given = true;  // the children use the profile resolved here
  const auto common = dds_args(dopt);
  const auto identity = [&](const std::string& name) {
    return secure ? std::vector<std::string>{"--identity", name} : std::vector<std::string>{};
  };
  std::vector<std::string> align = {exe,
                                    "align",
                                    "--installation",
                                    installation_file,
                                    "--exit-when-done",
                                    "--no-resume",
                                    "--out-dir",
                                    dir.string(),
                                    "--mins-wait",
                                    fmt::format("{}", mins_wait),
                                    "--qos-imu-reader",
                                    imu_r,
                                    "--qos-nav-reader",
                                    nav_r};
  if (o.variant) align.insert(align.end(), {"--variant", *o.variant});
  align.insert(align.end(), common.begin(), common.end());
  const auto align_id = identity("align");
  align.insert(align.end(), align_id.begin(), align_id.end());
  // Secure participants authenticate first (a handshake per pair, ~1-3 s here): more lead time.
  const double start_at =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() + (secure ? 8.0 : 3.0);
  auto publisher = [&](const std::string& role, const std::string& writer_flag, const std::string& profile,
                       const std::vector<std::string>& extra) {
    // The publishers start when every reader of theirs is there: the aligner, and the recorder.
    const std::string readers = o.record_dir.empty() ? "1" : "2";
    std::vector<std::string> a = {exe, role, "--speed", o.speed, "--wait-readers", readers, writer_flag, profile};
    // Secured, flat out too: a SIMU authenticated a second after the MINS would otherwise start
    // when the MINS is already far ahead (beyond the aligner's MINS history).
    if (speed > 0.0 || secure) a.insert(a.end(), {"--start-at", fmt::format("{:.6f}", start_at)});
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    const auto sa = scenario_args(o, true);
    a.insert(a.end(), sa.begin(), sa.end());
    return a;
  };

  ScopedStopSignals signals;
  Supervisor sup;
  const std::size_t i_align = sup.spawn("align", align, (dir / "align.log").string());
  if (!o.record_dir.empty()) {
    std::vector<std::string> rec = {
        exe, "record", "--out", o.record_dir, "--exit-when-done", "--qos-imu-reader", imu_r, "--qos-nav-reader", nav_r};
    rec.insert(rec.end(), common.begin(), common.end());
    sup.spawn("record", rec, (dir / "record.log").string());
  }
  const std::size_t i_mins =
      sup.spawn("mins", publisher("mins", "--qos-nav-writer", nav_w, identity("mins")), (dir / "mins.log").string());
  // One simu process for every station; secured, one per station (each has its own identity).
  std::vector<std::size_t> i_simu;
  std::string simu_logs = "simu.log";
  if (!secure) {
    i_simu.push_back(sup.spawn("simu", publisher("simu", "--qos-imu-writer", imu_w, {}), (dir / "simu.log").string()));
  } else {
    simu_logs.clear();
    for (const auto& [id, st] : station) {
      const std::string name = fmt::format("simu-{}", id);
      auto extra = identity(name);
      extra.insert(extra.end(), {"--sensor-id", std::to_string(id)});
      i_simu.push_back(
          sup.spawn(name, publisher("simu", "--qos-imu-writer", imu_w, extra), (dir / (name + ".log")).string()));
      simu_logs += (simu_logs.empty() ? "" : ", ") + name + ".log";
    }
  }
  std::string started = fmt::format("started align (pid {}), mins (pid {}), simu (pid {})", sup.child(i_align).pid,
                                    sup.child(i_mins).pid, sup.child(i_simu.front()).pid);
  for (std::size_t k = 1; k < i_simu.size(); ++k)
    started += fmt::format(", {} (pid {})", sup.child(i_simu[k]).name, sup.child(i_simu[k]).pid);
  std::cout << fmt::format("{}; logs in {}{}\n", started, dir.string(),
                           secure ? fmt::format(" (DDS-Security: identities of {})", dopt.security_dir) : "");

  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0 + std::chrono::seconds(1);
  std::string failure;
  while (sup.any_running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (std::size_t i : sup.poll()) {
      const auto& c = sup.child(i);
      if (c.exit_code != 0) {
        failure = fmt::format("{} exited with code {}; the end of {}:\n{}", c.name, c.exit_code, c.log_path,
                              Supervisor::tail(c.log_path, 15));
      }
    }
    if (!failure.empty() || stop_requested()) break;
    const auto now = std::chrono::steady_clock::now();
    if (now - t0 > std::chrono::duration<double>(o.timeout_s)) {
      failure = fmt::format("timeout: still running after {} s (--timeout)", o.timeout_s);
      break;
    }
    if (now >= next) {
      next = now + std::chrono::seconds(1);
      std::lock_guard<std::mutex> lk(mu);
      std::string line = fmt::format("[{:5.1f} s]", std::chrono::duration<double>(now - t0).count());
      if (latest.empty()) line += " waiting for alignment states";
      for (const auto& [id, e] : latest) {
        if (!station.count(id)) continue;
        const auto tr = truth.simu_truth_at(station[id], core::ns_to_s(e.stamp_ns));
        line += fmt::format("  SIMU {} t={:5.1f}/{:.0f} s zeta err {}′ 1σ {}′ {}", id, core::ns_to_s(e.stamp_ns),
                            duration_s, arcmin3(tr.zeta_stat_rad + tr.zeta_flex_rad - e.zeta_rad),
                            arcmin3(e.zeta_sigma_rad, "{:5.2f}"), health_text(e.health));
      }
      std::cout << line << std::endl;
    }
  }
  if (stop_requested() || !failure.empty()) {
    sup.stop_all(std::chrono::seconds(5));
    if (!failure.empty()) {
      std::cerr << "tadds run: FAILED: " << failure << "\n";
      return 1;
    }
    std::cerr << "tadds run: stopped by signal; children stopped; partial results in " << dir.string() << "\n";
    return 130;
  }
  // Every child ended with 0. Give our reader a moment for the final (transient-local) states.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  std::cout << fmt::format("\nSummary after {:.1f} s of flight (scenario {}, model {}, seed {}):\n", duration_s,
                           sc.name, model, seed);
  std::cout << fmt::format("{:>6} {:>14} {:>26} {:>23} {:>22} {:>22}  {}\n", "SIMU", "name", "zeta err x y z [arcmin]",
                           "zeta 1σ x y z [arcmin]", "gyro bias err [°/h]", "accel bias err [µg]", "health");
  std::lock_guard<std::mutex> lk(mu);
  bool all = true;
  std::vector<std::string> ids;
  for (const auto& [id, st] : station) {
    auto it = latest.find(id);
    if (it == latest.end()) {
      std::cout << fmt::format("{:>6} {:>14}  no alignment state received\n", id, sc.simu[st].name);
      all = false;
      continue;
    }
    const auto& e = it->second;
    ids.push_back(std::to_string(id));
    const auto tr = truth.simu_truth_at(st, core::ns_to_s(e.stamp_ns));
    const core::Vec3 dg = (truth.simu[st].gyro_bias_radps - e.gyro_bias_b_radps) / units::kDegPerHour_radps;
    const core::Vec3 da = (truth.simu[st].accel_bias_mps2 - e.accel_bias_b_mps2) / units::kMicroG_mps2;
    std::cout << fmt::format("{:>6} {:>14} {:>26} {:>23} {:>7.3f}{:>7.3f}{:>7.3f}    {:>6.0f}{:>6.0f}{:>6.0f}     {}\n",
                             id, sc.simu[st].name, arcmin3(tr.zeta_stat_rad + tr.zeta_flex_rad - e.zeta_rad),
                             arcmin3(e.zeta_sigma_rad, "{:6.2f}"), dg.x(), dg.y(), dg.z(), da.x(), da.y(), da.z(),
                             health_text(e.health));
  }
  std::cout << fmt::format(
      "States: {}/align_<id>.csv; calibration: calibration.yaml; truth: truth_<id>.csv; logs: align.log, mins.log, "
      "{}\n",
      dir.string(), simu_logs);
  if (secure) {
    const auto s = part.security_counters();
    std::cout << fmt::format(
        "DDS-Security: this process authenticated {} participants, refused {}, denied {} endpoints (the align "
        "log has the aligner's own counts)\n",
        s.authenticated, s.authentication_failures, s.access_denied);
  }
  if (o.plots && !ids.empty()) {
    const std::string script = (dir / "plot_run.py").string();
    std::ofstream(script) << kPlotScript;
    const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' > /dev/null", o.python, script,
                                        dir.string(), fmt::join(ids, ","));
    const int rc = std::system(cmd.c_str());
    if (rc == 0) {
      std::cout << fmt::format("Plots: {}/alignment_<id>.png\n", dir.string());
    } else {
      std::cerr << fmt::format(
          "tadds run: plots not drawn ('{}' failed, exit {}); needs Python 3 with matplotlib (Debian: "
          "python3-matplotlib); redo with: python3 {} {} {}\n",
          o.python, rc, script, dir.string(), fmt::join(ids, ","));
    }
  }
  return all ? 0 : 1;
}

}  // namespace

void register_run(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RunOptions>();
  auto* sub = app.add_subcommand(
      "run", "The all-in-one demo: MINS, SIMU and alignment as processes on this host, live progress, summary");
  sub->add_option("scenario", o->scenario.path, "scenario YAML (default: the built-in C-manoeuvre)")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", o->scenario.seed, "random seed (default: the scenario's own)");
  sub->add_option("--speed", o->speed, "pace: factor of real time (1 = real time) or 'max' (with --reliable)")
      ->capture_default_str();
  sub->add_option("--variant", o->variant,
                  "filter model (default: the installation's, vatt30 for the built-in one): " + config::model_names())
      ->check([](const std::string& v) {
        config::model_choice(v);
        return std::string();
      });
  sub->add_option("--out", o->out_dir, "run directory (logs, states, truth, plots)")->capture_default_str();
  sub->add_option("--mins-wait", o->mins_wait_s, "alignment's wait for MINS data [s of SIMU time] (0: from --speed)")
      ->capture_default_str();
  auto* reliable =
      sub->add_flag("--reliable", o->reliable,
                    "reliable IMU and lossless navigation profiles (nothing lost; the result equals --offline's)");
  sub->add_flag("--secure", o->secure,
                "DDS-Security: every process authenticated with its own identity, data encrypted; makes the PKI "
                "in RUN_DIR/security unless --security DIR gives one (docs/security.md)");
  sub->add_flag("!--no-plots", o->plots, "do not draw the PNG plots");
  sub->add_option("--python", o->python, "Python 3 with matplotlib for the plots")->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "give up (and stop the children) after this many seconds")
      ->capture_default_str();
  sub->add_option("--record", o->record_dir,
                  "also record the topics with `tadds record` into this directory (the files `tadds align --offline` "
                  "and `tadds mins/simu --replay` read)");
  add_dds_options(*sub, o->dds);
  // The IMU link's profiles, e.g. tadds.imu.writer/.reader (with the DDS deadline). --reliable
  // chooses its own and does not mix with these.
  add_profile_option(*sub, "--qos-imu-writer", o->dds.profiles.imu_writer, "ImuSample writer (the simu process)");
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "ImuSample reader (the align process)");
  for (const char* f : {"--qos-imu-writer", "--qos-imu-reader"}) sub->get_option(f)->excludes(reliable);
  sub->callback([o, &ctx] { ctx.exit_code = run_run(*o); });
}

}  // namespace tadds::cli
