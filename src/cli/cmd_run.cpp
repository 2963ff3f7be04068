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
#include "scripts.hpp"
#include "signals.hpp"
#include "state_watch.hpp"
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
  std::optional<std::string> variant;      ///< filter model (default: the installation's)
  std::optional<std::string> denoise;      ///< off | on | auto (default: the installation's)
  std::optional<std::string> match_noise;  ///< installation | measured (default: the installation's)
  std::optional<std::string> att_match;    ///< point | mean | auto (default: the installation's)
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

std::string arcmin3(const core::Vec3& v, const char* fmtstr = "{:+6.2f}") {
  return fmt::format(fmt::runtime(std::string(fmtstr) + " " + fmtstr + " " + fmtstr), units::to_arcmin(v.x()),
                     units::to_arcmin(v.y()), units::to_arcmin(v.z()));
}

/// One `tadds run`: prepare the run directory and the truth, spawn the children, monitor them
/// with the progress display, report the summary and the plots.
class Run {
 public:
  explicit Run(const RunOptions& o) : o_(o), dir_(o.out_dir) {}

  int operator()() {
    prepare();
    setup_security();
    const auto qos = load_role_profiles(dopt_, "run");
    part_ =
        std::make_unique<dds::Participant>(qos, dopt_.profiles.participant, dopt_.domain, log_security_events("run"));
    // Our own reader of the alignment states (progress, summary).
    dds::Reader<tadds::AlignmentState> states(
        *part_, dopt_.topics.alignment, dopt_.profiles.alignment_reader,
        [this](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) { watch_.update(dds::from_msg(m)); });
    ScopedStopSignals signals;
    spawn();
    const int rc = monitor();
    if (rc != 0) return rc;
    // Every child ended with 0: the final states are transient local; wait until every station's
    // is here (the one at the end of the flight), not a fixed time.
    const core::TimeNs end_ns = core::s_to_ns(duration_s_) - core::s_to_ns(0.02);
    watch_.wait(
        [&](const StateWatch::States& got) {
          for (const auto& [id, st] : station_) {
            const auto it = got.find(id);
            if (it == got.end() || it->second.stamp_ns < end_ns) return false;
          }
          return true;
        },
        std::chrono::seconds(3));
    return report();
  }

 private:
  void prepare() {
    speed_ = parse_speed(o_.speed);
    if (speed_ == 0.0 && !o_.reliable) {
      throw CLI::ValidationError("--speed", "'max' needs --reliable (best-effort IMU samples would be dropped)");
    }
    sc_ = load_scenario_choice(o_.scenario);
    seed_ = seed_of(o_.scenario, sc_);
    std::filesystem::create_directories(dir_);
    // The states of an earlier run in this directory are outputs, not inputs of this one.
    for (const auto& f : std::filesystem::directory_iterator(dir_)) {
      const std::string n = f.path().filename().string();
      if ((n.rfind("align_", 0) == 0 && f.path().extension() == ".csv") || n == "calibration.yaml")
        std::filesystem::remove(f.path());
    }
    // The alignment participant knows what an integrator's would: the installation, as a file.
    installation_file_ = (dir_ / "installation.yaml").string();
    core::write_file_atomic(installation_file_, config::installation_to_yaml(sc_.installation), "installation");
    model_ = o_.variant ? *o_.variant : sc_.installation.stations.front().filter.model;

    // Truth for the progress display and the summary (the children simulate the same flight).
    std::cout << fmt::format("tadds run: scenario {} ({}), seed {}, {} SIMU, speed {}, domain {}, run directory {}\n",
                             sc_.source, sc_.name, seed_, sc_.simu.size(), o_.speed, o_.dds.domain, dir_.string());
    sim::SimOptions sopt;
    sopt.simu_truth = false;
    sopt.imu_ideal = false;
    truth_ = sim::simulate(sc_, seed_, sopt);
    duration_s_ = truth_.trajectory->duration_s();
    for (std::size_t i = 0; i < sc_.simu.size(); ++i) station_[sc_.simu[i].sensor_id] = i;
    for (const auto& [id, st] : station_) {
      io::CsvWriter w((dir_ / fmt::format("truth_{}.csv", id)).string(),
                      {"t_s", "zeta_x_rad", "zeta_y_rad", "zeta_z_rad"},
                      {fmt::format("tadds run: true mounting misalignment zeta_stat + zeta_flex of SIMU {}", id)});
      for (double t = sc_.simu[st].time_offset_s; t <= duration_s_; t += 0.01) {
        const auto s = truth_.simu_truth_at(st, t);
        const core::Vec3 z = s.zeta_stat_rad + s.zeta_flex_rad;
        w.row({t, z.x(), z.y(), z.z()});
      }
      w.close();
    }
  }

  /// DDS-Security: the PKI (made here unless --security names one) and this process's identity.
  void setup_security() {
    dopt_ = o_.dds;
    secure_ = o_.secure || !dopt_.security_dir.empty();
    if (!dopt_.identity.empty())
      throw CLI::ValidationError("--identity", "tadds run gives each of its processes its own identity");
    if (secure_ && !o_.record_dir.empty())
      throw CLI::ValidationError("--record", "not with --secure: the recorder has no identity of its own in the PKI");
    if (secure_ && dopt_.security_dir.empty()) {
      dopt_.security_dir = std::filesystem::absolute(dir_ / "security").string();
      std::string stations;
      for (const auto& [id, st] : station_) stations += (stations.empty() ? "" : ",") + std::to_string(id);
      const std::string log = (dir_ / "security-init.log").string();
      const int rc =
          run_security_init({dopt_.security_dir, "--force", "--stations", stations, "--imu-topic", dopt_.topics.imu,
                             "--nav-topic", dopt_.topics.nav, "--alignment-topic", dopt_.topics.alignment},
                            log);
      if (rc != 0)
        throw Error(fmt::format("tadds run: security-init.sh failed (exit {}); the end of {}:\n{}", rc, log,
                                Supervisor::tail(log, 15)));
      std::cout << fmt::format("tadds run: DDS-Security material for stations {} made in {}\n", stations,
                               dopt_.security_dir);
    }
    if (secure_) dopt_.identity = "monitor";
  }

  std::vector<std::string> identity(const std::string& name) const {
    return secure_ ? std::vector<std::string>{"--identity", name} : std::vector<std::string>{};
  }

  void spawn() {
    const std::string exe = core::executable_path();
    const std::string imu_w = o_.reliable ? "tadds.imu.reliable.writer" : o_.dds.profiles.imu_writer;
    const std::string imu_r = o_.reliable ? "tadds.imu.reliable.reader" : o_.dds.profiles.imu_reader;
    const std::string nav_w = o_.reliable ? "tadds.nav.lossless.writer" : o_.dds.profiles.nav_writer;
    const std::string nav_r = o_.reliable ? "tadds.nav.lossless.reader" : o_.dds.profiles.nav_reader;
    const double mins_wait =
        o_.mins_wait_s > 0.0 ? o_.mins_wait_s : (speed_ == 0.0 ? 1e6 : std::max(1.0, speed_ / 2.0));
    dopt_.participant_given = true;  // the children use the profile resolved here
    const auto common = dds_args(dopt_);
    std::vector<std::string> align = {exe,
                                      "align",
                                      "--installation",
                                      installation_file_,
                                      "--exit-when-done",
                                      "--no-resume",
                                      "--out-dir",
                                      dir_.string(),
                                      "--mins-wait",
                                      fmt::format("{}", mins_wait),
                                      "--qos-imu-reader",
                                      imu_r,
                                      "--qos-nav-reader",
                                      nav_r};
    if (o_.variant) align.insert(align.end(), {"--variant", *o_.variant});
    if (o_.denoise) align.insert(align.end(), {"--denoise", *o_.denoise});
    if (o_.match_noise) align.insert(align.end(), {"--match-noise", *o_.match_noise});
    if (o_.att_match) align.insert(align.end(), {"--att-match", *o_.att_match});
    align.insert(align.end(), common.begin(), common.end());
    const auto align_id = identity("align");
    align.insert(align.end(), align_id.begin(), align_id.end());
    // Secure participants authenticate first (a handshake per pair, ~1-3 s here): more lead time.
    const double start_at = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() +
                            (secure_ ? 8.0 : 3.0);
    const auto publisher = [&](const std::string& role, const std::string& writer_flag, const std::string& profile,
                               const std::vector<std::string>& extra) {
      // The publishers start when every reader of theirs is there: the aligner, and the recorder.
      const std::string readers = o_.record_dir.empty() ? "1" : "2";
      std::vector<std::string> a = {exe, role, "--speed", o_.speed, "--wait-readers", readers, writer_flag, profile};
      // Secured, flat out too: a SIMU authenticated a second after the MINS would otherwise start
      // when the MINS is already far ahead (beyond the aligner's MINS history).
      if (speed_ > 0.0 || secure_) a.insert(a.end(), {"--start-at", fmt::format("{:.6f}", start_at)});
      a.insert(a.end(), common.begin(), common.end());
      a.insert(a.end(), extra.begin(), extra.end());
      if (!o_.scenario.path.empty()) a.insert(a.end(), {"--scenario", o_.scenario.path});
      if (o_.scenario.seed) a.insert(a.end(), {"--seed", std::to_string(*o_.scenario.seed)});
      return a;
    };

    const std::size_t i_align = sup_.spawn("align", align, (dir_ / "align.log").string());
    if (!o_.record_dir.empty()) {
      std::vector<std::string> rec = {exe,           "record",           "--out",
                                      o_.record_dir, "--exit-when-done", "--qos-imu-reader",
                                      imu_r,         "--qos-nav-reader", nav_r};
      rec.insert(rec.end(), common.begin(), common.end());
      sup_.spawn("record", rec, (dir_ / "record.log").string());
    }
    const std::size_t i_mins = sup_.spawn("mins", publisher("mins", "--qos-nav-writer", nav_w, identity("mins")),
                                          (dir_ / "mins.log").string());
    // One simu process for every station; secured, one per station (each has its own identity).
    std::vector<std::size_t> i_simu;
    if (!secure_) {
      i_simu.push_back(
          sup_.spawn("simu", publisher("simu", "--qos-imu-writer", imu_w, {}), (dir_ / "simu.log").string()));
      simu_logs_ = "simu.log";
    } else {
      for (const auto& [id, st] : station_) {
        const std::string name = fmt::format("simu-{}", id);
        auto extra = identity(name);
        extra.insert(extra.end(), {"--sensor-id", std::to_string(id)});
        i_simu.push_back(
            sup_.spawn(name, publisher("simu", "--qos-imu-writer", imu_w, extra), (dir_ / (name + ".log")).string()));
        simu_logs_ += (simu_logs_.empty() ? "" : ", ") + name + ".log";
      }
    }
    std::string started = fmt::format("started align (pid {}), mins (pid {}), simu (pid {})", sup_.child(i_align).pid,
                                      sup_.child(i_mins).pid, sup_.child(i_simu.front()).pid);
    for (std::size_t k = 1; k < i_simu.size(); ++k)
      started += fmt::format(", {} (pid {})", sup_.child(i_simu[k]).name, sup_.child(i_simu[k]).pid);
    std::cout << fmt::format("{}; logs in {}{}\n", started, dir_.string(),
                             secure_ ? fmt::format(" (DDS-Security: identities of {})", dopt_.security_dir) : "");
  }

  /// Until every child has ended: progress once a second; 0, or 1 (a child failed, timeout), or 130.
  int monitor() {
    const auto t0 = std::chrono::steady_clock::now();
    auto next = t0 + std::chrono::seconds(1);
    std::string failure;
    while (sup_.any_running()) {
      sup_.wait_any(std::chrono::milliseconds(50));
      for (std::size_t i : sup_.poll()) {
        const auto& c = sup_.child(i);
        if (c.exit_code != 0) {
          failure = fmt::format("{} exited with code {}; the end of {}:\n{}", c.name, c.exit_code, c.log_path,
                                Supervisor::tail(c.log_path, 15));
        }
      }
      if (!failure.empty() || stop_requested()) break;
      const auto now = std::chrono::steady_clock::now();
      if (now - t0 > std::chrono::duration<double>(o_.timeout_s)) {
        failure = fmt::format("timeout: still running after {} s (--timeout)", o_.timeout_s);
        break;
      }
      if (now >= next) {
        next = now + std::chrono::seconds(1);
        progress(std::chrono::duration<double>(now - t0).count());
      }
    }
    if (!stop_requested() && failure.empty()) return 0;
    sup_.stop_all(std::chrono::seconds(5));
    if (!failure.empty()) {
      std::cerr << "tadds run: FAILED: " << failure << "\n";
      return 1;
    }
    std::cerr << "tadds run: stopped by signal; children stopped; partial results in " << dir_.string() << "\n";
    return 130;
  }

  void progress(double wall_s) {
    std::string line = fmt::format("[{:5.1f} s]", wall_s);
    const auto latest = watch_.latest();
    if (latest.empty()) line += " waiting for alignment states";
    for (const auto& [id, e] : latest) {
      if (!station_.count(id)) continue;
      const auto tr = truth_.simu_truth_at(station_[id], core::ns_to_s(e.stamp_ns));
      line += fmt::format("  SIMU {} t={:5.1f}/{:.0f} s zeta err {}′ 1σ {}′ {}", id, core::ns_to_s(e.stamp_ns),
                          duration_s_, arcmin3(tr.zeta_stat_rad + tr.zeta_flex_rad - e.zeta_rad),
                          arcmin3(e.zeta_sigma_rad, "{:5.2f}"), health_text(e.health));
    }
    std::cout << line << std::endl;
  }

  /// The summary table (errors against the simulator's truth) and the plots.
  int report() {
    std::cout << fmt::format("\nSummary after {:.1f} s of flight (scenario {}, model {}, seed {}):\n", duration_s_,
                             sc_.name, model_, seed_);
    std::cout << fmt::format("{:>6} {:>14} {:>26} {:>23} {:>22} {:>22}  {}\n", "SIMU", "name",
                             "zeta err x y z [arcmin]", "zeta 1σ x y z [arcmin]", "gyro bias err [°/h]",
                             "accel bias err [µg]", "health");
    const auto latest = watch_.latest();
    bool all = true;
    std::vector<std::string> ids;
    for (const auto& [id, st] : station_) {
      auto it = latest.find(id);
      if (it == latest.end()) {
        std::cout << fmt::format("{:>6} {:>14}  no alignment state received\n", id, sc_.simu[st].name);
        all = false;
        continue;
      }
      const auto& e = it->second;
      ids.push_back(std::to_string(id));
      const auto tr = truth_.simu_truth_at(st, core::ns_to_s(e.stamp_ns));
      const core::Vec3 dg = (truth_.simu[st].gyro_bias_radps - e.gyro_bias_b_radps) / units::kDegPerHour_radps;
      const core::Vec3 da = (truth_.simu[st].accel_bias_mps2 - e.accel_bias_b_mps2) / units::kMicroG_mps2;
      std::cout << fmt::format(
          "{:>6} {:>14} {:>26} {:>23} {:>7.3f}{:>7.3f}{:>7.3f}    {:>6.0f}{:>6.0f}{:>6.0f}     {}\n", id,
          sc_.simu[st].name, arcmin3(tr.zeta_stat_rad + tr.zeta_flex_rad - e.zeta_rad),
          arcmin3(e.zeta_sigma_rad, "{:6.2f}"), dg.x(), dg.y(), dg.z(), da.x(), da.y(), da.z(), health_text(e.health));
    }
    std::cout << fmt::format(
        "States: {}/align_<id>.csv; calibration: calibration.yaml; truth: truth_<id>.csv; logs: align.log, mins.log, "
        "{}\n",
        dir_.string(), simu_logs_);
    if (secure_) {
      const auto s = part_->security_counters();
      std::cout << fmt::format(
          "DDS-Security: this process authenticated {} participants, refused {}, denied {} endpoints (the align "
          "log has the aligner's own counts)\n",
          s.authenticated, s.authentication_failures, s.access_denied);
    }
    if (o_.plots && !ids.empty()) plot(ids);
    return all ? 0 : 1;
  }

  void plot(const std::vector<std::string>& ids) const {
    const std::string script = plot_script("plot_run.py");
    const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' > /dev/null", o_.python, script,
                                        dir_.string(), fmt::join(ids, ","));
    const int rc = std::system(cmd.c_str());
    if (rc == 0) {
      std::cout << fmt::format("Plots: {}/alignment_<id>.png\n", dir_.string());
    } else {
      std::cerr << fmt::format(
          "tadds run: plots not drawn ('{}' failed, exit {}); needs Python 3 with matplotlib (Debian: "
          "python3-matplotlib); redo with: python3 {} {} {}\n",
          o_.python, rc, script, dir_.string(), fmt::join(ids, ","));
    }
  }

  const RunOptions& o_;
  std::filesystem::path dir_;
  double speed_ = 0.0;
  sim::Scenario sc_;
  std::uint64_t seed_ = 0;
  std::string installation_file_, model_, simu_logs_;
  sim::SimResult truth_;
  double duration_s_ = 0.0;
  std::map<std::uint32_t, std::size_t> station_;
  DdsOptions dopt_;
  bool secure_ = false;
  std::unique_ptr<dds::Participant> part_;
  StateWatch watch_;
  Supervisor sup_;
};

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
  sub->add_option("--denoise", o->denoise, "wavelet denoising: off, on or auto, as `tadds align --denoise`")
      ->check(CLI::IsMember({"off", "on", "auto"}));
  sub->add_option("--match-noise", o->match_noise,
                  "R of the matches: installation or measured, as `tadds align --match-noise`")
      ->check(CLI::IsMember({"installation", "measured"}));
  sub->add_option("--att-match", o->att_match, "attitude match: point, mean or auto, as `tadds align --att-match`")
      ->check(CLI::IsMember({"point", "mean", "auto"}));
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
  sub->callback([o, &ctx] { ctx.exit_code = Run(*o)(); });
}

}  // namespace tadds::cli
