// tadds latency pipeline: the pipeline latency — from a SIMU sample's publication to the
// AlignmentState that includes it (the state's stamp_ns is the last SIMU sample it used), minus
// the denoiser's fixed, reported delay. This process publishes the MINS (100 Hz) and one SIMU
// (200 Hz) of the built-in scenario at a fixed real-time rate (each sample at its due time: no
// coordinated omission; latency counts from the intended send time) and reads the states; the alignment participant is
// a `tadds align` child process (--placement ipc, default) or an AlignmentNode in this process (inproc). One clock:
// both ends of each measurement are taken here (steady clock), so the figure is one way.
// --breakdown: the alignment participant also reports, per state, when its SIMU sample was taken
// and dequeued, what released the state and when it was written (dds::StageTimes, the same
// steady clock: CLOCK_MONOTONIC is one time line for every process on the host), and the total
// is split into stages.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <unordered_map>

#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "signals.hpp"
#include "supervisor.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/latency/report.hpp"
#include "tadds/latency/stats.hpp"
#include "tadds/latency/store.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::cli {
namespace {

struct PipelineOptions {
  DdsOptions dds;
  std::string placement = "ipc";
  std::string variant = "vatt";
  double duration_s = 30.0;
  double warmup_s = 3.0;
  double spin_us = 100.0;  ///< the publisher sleeps to this long before a due time and spins the rest
  std::string out_dir;
  bool breakdown = false;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// One pipeline latency run: the aligner (a `tadds align` child, or in process), the publishers
/// of a fixed-rate flight, the reader that matches each state to its IMU sample, the report.
class PipelineRun {
 public:
  explicit PipelineRun(PipelineOptions o) : o_(std::move(o)), tag_(std::to_string(::getpid())) {
    if (o_.dds.topics.imu == dds::kImuTopic) o_.dds.topics.imu = "tadds/latency/pipeline/imu_" + tag_;
    if (o_.dds.topics.nav == dds::kNavTopic) o_.dds.topics.nav = "tadds/latency/pipeline/nav_" + tag_;
    if (o_.dds.topics.alignment == dds::kAlignmentTopic)
      o_.dds.topics.alignment = "tadds/latency/pipeline/alignment_" + tag_;
    if (!o_.dds.security_dir.empty() || !o_.dds.identity.empty())
      throw CLI::ValidationError("--security",
                                 "not supported by latency pipeline (its one participant publishes as MINS and SIMU "
                                 "and reads the states: no least-privilege identity does all three)");
    if (!(o_.duration_s > o_.warmup_s) || o_.duration_s > 96.0)
      throw CLI::ValidationError("--duration", "must exceed --warmup and be at most the 96 s flight");
  }

  int operator()() {
    sim::SimOptions sopt;
    sopt.simu_truth = false;
    sopt.imu_ideal = false;
    const sim::SimResult r = sim::simulate(sc_, 1, sopt);
    const auto qos = load_qos(o_.dds);
    dds::Participant part(qos, o_.dds.profiles.participant, o_.dds.domain);
    dds::Reader<tadds::AlignmentState> reader(
        part, o_.dds.topics.alignment, o_.dds.profiles.alignment_reader,
        [this](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) { on_state(m); });
    dds::MinsPublisher mins(part, o_.dds.topics.nav, o_.dds.profiles.nav_writer, 1);
    dds::SimuPublisher simu(part, o_.dds.topics.imu, o_.dds.profiles.imu_writer, sc_.simu[0].sensor_id);
    ScopedStopSignals signals;
    start_aligner(qos);
    if (!mins.writer().wait_for_readers(1, std::chrono::seconds(15)) ||
        !simu.writer().wait_for_readers(1, std::chrono::seconds(15)) ||
        !reader.wait_for_writers(1, std::chrono::seconds(15)))
      throw Error("latency pipeline: the alignment participant did not match within 15 s");
    const core::TimeNs last = publish(r, mins, simu);
    // The last states: until one covers the last grid instant before the last sample published.
    const core::TimeNs period = core::s_to_ns(0.1);
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait_for(lk, std::chrono::seconds(3), [&] { return last_state_ns_ + period + delay_ns_ >= last; });
      // A state that arrives from here on was published because the aligner was told to stop (its
      // final estimate), not released by data: it is counted apart, not as a latency.
      stopping_ = true;
    }
    node_.reset();
    if (o_.placement == "ipc") {
      sup_.stop_all(std::chrono::seconds(5));
      if (o_.breakdown) read_stage_file();
    }
    return report();
  }

 private:
  void on_state(const tadds::AlignmentState& m) {
    const std::int64_t t = now_ns();
    {
      std::lock_guard<std::mutex> lk(mu_);
      ++states_;
      if (stopping_) {
        ++at_stop_;
        return;
      }
      denoise_delay_s_ = m.denoise_delay_s();
      delay_ns_ = core::s_to_ns(m.denoise_delay_s());
      last_state_ns_ = std::max(last_state_ns_, m.stamp_ns());
      auto it = sent_.find(m.stamp_ns());
      if (it == sent_.end()) {
        ++unmatched_;
      } else if (m.stamp_ns() >= core::s_to_ns(o_.warmup_s)) {
        lat_ns_.push_back(static_cast<double>(t - it->second) - m.denoise_delay_s() * 1e9);
        const auto c = called_.find(m.stamp_ns());
        if (c != called_.end()) call_ns_.push_back(static_cast<double>(t - c->second) - m.denoise_delay_s() * 1e9);
        if (o_.breakdown) received_[m.stamp_ns()] = t;
      }
    }
    cv_.notify_all();
  }

  void start_aligner(const dds::QosProfiles& qos) {
    if (o_.placement == "ipc") {
      // The child knows what any aligner knows: the installation, as a file.
      const std::string inst_path =
          (std::filesystem::temp_directory_path() / ("tadds-latency-pipeline-" + tag_ + "-installation.yaml")).string();
      core::write_file_atomic(inst_path, config::installation_to_yaml(sc_.installation), "installation");
      std::vector<std::string> argv = {core::executable_path(),
                                       "align",
                                       "--installation",
                                       inst_path,
                                       "--calibration",
                                       "",
                                       "--no-resume",
                                       "--qos-imu-reader",
                                       o_.dds.profiles.imu_reader,
                                       "--qos-nav-reader",
                                       o_.dds.profiles.nav_reader,
                                       "--qos-alignment-writer",
                                       o_.dds.profiles.alignment_writer,
                                       "--variant",
                                       o_.variant,
                                       "--exit-when-done"};
      if (o_.breakdown) {
        stage_path_ =
            (std::filesystem::temp_directory_path() / ("tadds-latency-pipeline-" + tag_ + "-stages.csv")).string();
        argv.insert(argv.end(), {"--stage-times", stage_path_});
      }
      const auto common = dds_args(o_.dds);
      argv.insert(argv.end(), common.begin(), common.end());
      sup_.spawn("align", argv,
                 (std::filesystem::temp_directory_path() / ("tadds-latency-pipeline-" + tag_ + ".log")).string());
    } else {
      dds::AlignmentNodeConfig cfg;
      cfg.topics = o_.dds.topics;
      cfg.profiles = o_.dds.profiles;
      cfg.installation = sc_.installation;
      for (auto& st : cfg.installation.stations) st.filter.model = o_.variant;
      cfg.sensor_ids = {sc_.simu[0].sensor_id};
      cfg.resume = false;
      if (o_.breakdown) {
        cfg.on_stage_times = [this](std::uint32_t, const dds::StageTimes& t) {
          std::lock_guard<std::mutex> lk(mu_);
          stages_[t.stamp_ns] = t;
        };
      }
      node_ = std::make_unique<dds::AlignmentNode>(qos, o_.dds.domain, cfg);
    }
  }

  /// Fixed rate: every sample is due at t0 + its stamp, whatever happened to the previous one.
  /// Returns the stamp of the last IMU sample published.
  core::TimeNs publish(const sim::SimResult& r, dds::MinsPublisher& mins, dds::SimuPublisher& simu) {
    const auto& imu = r.simu[0].imu;
    const core::TimeNs end_ns = core::s_to_ns(o_.duration_s);
    slack_off();
    const auto t0 = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    // One thread, one wake-up per instant: the MINS solution of an instant is written first, then
    // the SIMU sample (on these 2 vCPUs a second publishing thread costs a second wake-up at the same
    // instant and made the state later, not earlier); the breakdown's "release" shows that cost.
    // The SIMU stream ends before end_ns; the MINS solution at or after its last sample still goes:
    // it brackets that sample, and without it the last state would wait for the stale-MINS timeout.
    std::size_t imu_end = 0;
    while (imu_end < imu.size() && imu[imu_end].stamp_ns < end_ns) ++imu_end;
    std::size_t i = 0, k = 0;
    core::TimeNs last = 0;
    while (!stop_requested()) {
      const bool nav_next = i < r.mins.size() && (k >= imu_end || r.mins[i].stamp_ns <= imu[k].stamp_ns);
      if (!nav_next && k >= imu_end) break;
      if (nav_next && k >= imu_end && i > 0 && r.mins[i - 1].stamp_ns >= last) break;
      const core::TimeNs st = nav_next ? r.mins[i].stamp_ns : imu[k].stamp_ns;
      const auto due = t0 + std::chrono::nanoseconds(st);
      wait_until(due);
      if (nav_next) {
        mins.publish(r.mins[i++]);
        continue;
      }
      {
        // From the intended send time (as the ping-pong cases): a late release counts as latency,
        // and a sample published late cannot make the delay-subtracted figure negative.
        std::lock_guard<std::mutex> lk(mu_);
        sent_[imu[k].stamp_ns] = std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count();
        called_[imu[k].stamp_ns] = now_ns();
      }
      last = imu[k].stamp_ns;
      simu.publish(imu[k++]);
    }
    return last;
  }

  /// Wake at the due time, not up to the default 50 us of timer slack after it (this thread only).
  static void slack_off() { ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL); }

  /// Sleeps to `spin_us` before `due` and spins the rest (as `tadds latency run` does): a wake-up
  /// on these virtual CPUs comes tens of microseconds late, and that lateness would count as the
  /// pipeline's latency.
  void wait_until(std::chrono::steady_clock::time_point due) {
    const std::int64_t due_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count();
    tadds::latency::sleep_until_ns(due_ns, static_cast<std::int64_t>(o_.spin_us * 1e3));
    const double late_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - due).count();
    std::lock_guard<std::mutex> lk(mu_);
    max_late_s_ = std::max(max_late_s_, late_s);
  }

  /// The child's --stage-times file (removed once read).
  void read_stage_file() {
    std::ifstream in(stage_path_);
    if (!in) {
      std::cerr << "tadds latency pipeline: the alignment process wrote no stage times (" << stage_path_ << ")\n";
      return;
    }
    std::string line;
    std::getline(in, line);  // header
    std::lock_guard<std::mutex> lk(mu_);
    while (std::getline(in, line)) {
      dds::StageTimes t;
      unsigned id = 0;
      int after = 0;
      long long v[8] = {};
      if (std::sscanf(line.c_str(), "%u,%lld,%lld,%lld,%d,%lld,%lld,%lld,%lld", &id, &v[0], &v[1], &v[2], &after, &v[3],
                      &v[4], &v[5], &v[6]) != 9)
        continue;
      t.stamp_ns = v[0];
      t.imu_taken_ns = v[1];
      t.imu_dequeued_ns = v[2];
      t.after_mins = after != 0;
      t.trigger_taken_ns = v[3];
      t.trigger_dequeued_ns = v[4];
      t.write_start_ns = v[5];
      t.write_done_ns = v[6];
      stages_[t.stamp_ns] = t;
    }
    in.close();
    std::error_code ec;
    std::filesystem::remove(stage_path_, ec);
  }

  /// The total split into stages, per state measured (all of one steady clock).
  nlohmann::json breakdown() {
    struct Stage {
      const char* name;
      const char* what;
      std::vector<double> ns;
    };
    std::vector<Stage> st = {
        {"release", "intended send time -> SimuPublisher::publish called (wake-up, the MINS write before it)", {}},
        {"imu_trip", "publish called -> the aligner's reader took the sample (write, trip, listener)", {}},
        {"queue", "taken -> dequeued by the aligner's worker (wake-up)", {}},
        {"mins_wait", "dequeued -> the bracketing MINS sample dequeued (0 if it was there)", {}},
        {"filter", "the releasing sample dequeued -> the estimate handed over (filter step, update)", {}},
        {"state_trip", "AlignmentState write called -> this process's reader received it", {}},
        {"(write call)", "AlignmentState write call: returns after the send (within state_trip)", {}},
    };
    std::size_t joined = 0, released_by_mins = 0;
    std::lock_guard<std::mutex> lk(mu_);
    for (const auto& [stamp, recv] : received_) {
      const auto sent = sent_.find(stamp), wr = called_.find(stamp);
      const auto sg = stages_.find(stamp);
      if (sent == sent_.end() || wr == called_.end() || sg == stages_.end() || sg->second.imu_taken_ns == 0) continue;
      const dds::StageTimes& t = sg->second;
      ++joined;
      released_by_mins += t.after_mins;
      const std::int64_t released = t.after_mins ? t.trigger_dequeued_ns : t.imu_dequeued_ns;
      const std::int64_t points[] = {sent->second,     wr->second, t.imu_taken_ns, t.imu_dequeued_ns, released,
                                     t.write_start_ns, recv};
      for (std::size_t i = 0; i + 1 < st.size(); ++i)
        st[i].ns.push_back(static_cast<double>(points[i + 1] - points[i]));
      st.back().ns.push_back(static_cast<double>(t.write_done_ns - t.write_start_ns));
    }
    nlohmann::json j = {
        {"states_joined", joined}, {"released_by_mins", released_by_mins}, {"stages", nlohmann::json::array()}};
    if (joined == 0) {
      std::cout << "  breakdown: no state could be joined with its stage times\n";
      return j;
    }
    std::cout << fmt::format("  breakdown over {} states ({} released by their MINS sample) [us]:\n", joined,
                             released_by_mins);
    std::cout << fmt::format("    {:<12} {:>8} {:>8} {:>8} {:>8}  {}\n", "stage", "p50", "p90", "p99", "mean",
                             "from -> to");
    for (const Stage& x : st) {
      const auto s = tadds::latency::summarize(x.ns, x.name);
      std::cout << fmt::format("    {:<12} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f}  {}\n", x.name, s.p50 * 1e-3,
                               s.p90 * 1e-3, s.p99 * 1e-3, s.mean * 1e-3, x.what);
      j["stages"].push_back({{"stage", x.name}, {"what", x.what}, {"ns", tadds::latency::to_json(s)}});
    }
    return j;
  }

  int report() {
    std::vector<double> v, vc;
    std::uint64_t n_states = 0, n_unmatched = 0, n_at_stop = 0;
    {
      std::lock_guard<std::mutex> lk(mu_);
      v = lat_ns_;
      vc = call_ns_;
      n_states = states_;
      n_unmatched = unmatched_;
      n_at_stop = at_stop_;
    }
    if (v.empty()) {
      std::cerr << "tadds latency pipeline: no alignment state arrived after the warm-up\n";
      return 1;
    }
    const auto s = tadds::latency::summarize(v, "pipeline latency");
    const auto us = [](double x) { return x * 1e-3; };
    std::cout << fmt::format(
        "tadds latency pipeline: SIMU sample published -> AlignmentState received ({} alignment participant, "
        "variant {}, participant profile {}), {:.0f} s at 200 Hz after {:.0f} s warm-up\n",
        o_.placement == "ipc" ? "`tadds align` process" : "in-process", o_.variant, o_.dds.profiles.participant,
        o_.duration_s - o_.warmup_s, o_.warmup_s);
    std::cout << fmt::format(
        "  states {} (measured {}, unmatched {}, published on the stop request {}), denoiser delay subtracted "
        "{:.3f} s, publisher max lateness {:.2f} ms\n",
        n_states, s.count, n_unmatched, n_at_stop, denoise_delay_s_, max_late_s_ * 1e3);
    const auto line = [&](const char* what, const tadds::latency::Summary& x) {
      std::cout << fmt::format(
          "  {} [us]: min {:.0f}  p50 {:.0f}  p90 {:.0f}  p99 {:.0f}  p99.9 {:.0f}  max {:.0f}  mean {:.0f}  stdev "
          "{:.0f}\n",
          what, us(x.min), us(x.p50), us(x.p90), us(x.p99), us(x.p999), us(x.max), us(x.mean), us(x.stdev));
    };
    line("latency", s);
    // The same states from the publish call: without the publisher's own wake-up to its due time
    // (a SIMU driver publishes when its sample is ready; this harness wakes to a schedule).
    const auto sc = tadds::latency::summarize(vc, "pipeline latency from the publish call");
    line("from the publish call", sc);
    const nlohmann::json stages = o_.breakdown ? breakdown() : nlohmann::json();
    if (!o_.out_dir.empty()) {
      std::filesystem::create_directories(o_.out_dir);
      std::string csv = "latency_ns\n";
      for (double x : v) csv += fmt::format("{:.0f}\n", x);
      core::write_file_atomic((std::filesystem::path(o_.out_dir) / "pipeline_raw.csv").string(), csv, "latencies");
      nlohmann::json j = {{"what", "SIMU sample publication to AlignmentState reception, minus the denoiser delay"},
                          {"placement", o_.placement},
                          {"variant", o_.variant},
                          {"participant_profile", o_.dds.profiles.participant},
                          {"imu_writer", o_.dds.profiles.imu_writer},
                          {"imu_reader", o_.dds.profiles.imu_reader},
                          {"duration_s", o_.duration_s},
                          {"warmup_s", o_.warmup_s},
                          {"spin_us", o_.spin_us},
                          {"states", n_states},
                          {"states_published_on_stop", n_at_stop},
                          {"denoise_delay_s", denoise_delay_s_},
                          {"latency_ns", tadds::latency::to_json(s)},
                          {"latency_from_publish_call_ns", tadds::latency::to_json(sc)}};
      if (o_.breakdown) j["breakdown"] = stages;
      core::write_file_atomic((std::filesystem::path(o_.out_dir) / "pipeline_summary.json").string(), j.dump(2) + "\n",
                              "summary");
      std::cout << "  raw data and summary in " << o_.out_dir << "\n";
    }
    return 0;
  }

  PipelineOptions o_;
  const std::string tag_;
  const sim::Scenario sc_ = sim::default_scenario();
  Supervisor sup_;
  std::unique_ptr<dds::AlignmentNode> node_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::unordered_map<core::TimeNs, std::int64_t> sent_;    // IMU stamp -> intended publication time
  std::unordered_map<core::TimeNs, std::int64_t> called_;  // IMU stamp -> publish() called
  // --breakdown: state stamp -> received; the node's stage times
  std::map<core::TimeNs, std::int64_t> received_;
  std::unordered_map<core::TimeNs, dds::StageTimes> stages_;
  std::string stage_path_;
  std::vector<double> lat_ns_;   // from the due time
  std::vector<double> call_ns_;  // from the publish call
  std::uint64_t states_ = 0, unmatched_ = 0, at_stop_ = 0;
  bool stopping_ = false;
  double denoise_delay_s_ = 0.0;
  core::TimeNs delay_ns_ = 0, last_state_ns_ = 0;
  double max_late_s_ = 0.0;
};

}  // namespace

void register_latency_pipeline(CLI::App& latency, Context& ctx) {
  auto o = std::make_shared<PipelineOptions>();
  auto* sub = latency.add_subcommand(
      "pipeline", "Pipeline latency: SIMU sample publication to the AlignmentState that includes it");
  sub->add_option("--placement", o->placement, "alignment participant: ipc (a `tadds align` process) or inproc")
      ->check(CLI::IsMember({"ipc", "inproc"}))
      ->capture_default_str();
  sub->add_option("--variant", o->variant,
                  "filter model: " + config::model_names() + " (vatt-wavelet: the denoiser delay is subtracted)")
      ->check([](const std::string& v) {
        config::model_choice(v);
        return std::string();
      })
      ->capture_default_str();
  sub->add_option("--duration", o->duration_s, "seconds of flight published at 200 Hz (at most 96)")
      ->capture_default_str();
  sub->add_option("--warmup", o->warmup_s, "seconds at the start not measured (discovery, initialisation)")
      ->capture_default_str();
  sub->add_option("--spin-us", o->spin_us,
                  "the publisher sleeps to this long before each due time and spins the rest (0: sleep only)")
      ->check(CLI::Range(0.0, 5000.0))
      ->capture_default_str();
  sub->add_option("--out", o->out_dir, "directory for pipeline_raw.csv and pipeline_summary.json");
  sub->add_flag("--breakdown", o->breakdown,
                "split the latency into stages (publish, IMU trip, queue, MINS wait, filter, state write, state trip) "
                "from the alignment participant's stage times: p50/p90/p99 per stage");
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-imu-writer", o->dds.profiles.imu_writer, "ImuSample writer");
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "ImuSample reader (alignment side)");
  add_profile_option(*sub, "--qos-nav-writer", o->dds.profiles.nav_writer, "NavSolution writer");
  add_profile_option(*sub, "--qos-nav-reader", o->dds.profiles.nav_reader, "NavSolution reader (alignment side)");
  add_profile_option(*sub, "--qos-alignment-writer", o->dds.profiles.alignment_writer,
                     "AlignmentState writer (alignment side)");
  add_profile_option(*sub, "--qos-alignment-reader", o->dds.profiles.alignment_reader,
                     "AlignmentState reader (this process)");
  sub->callback([o, &ctx] { ctx.exit_code = PipelineRun(*o)(); });
}

}  // namespace tadds::cli
