// tadds latency pipeline: the pipeline latency — from a SIMU sample's publication to the
// AlignmentState that includes it (the state's stamp_ns is the last SIMU sample it used), minus
// the denoiser's fixed, reported delay. This process publishes the MINS (100 Hz) and one SIMU
// (200 Hz) of the built-in scenario at a fixed real-time rate (each sample at its due time: no
// coordinated omission; latency counts from the intended send time) and reads the states; the alignment participant is
// a `tadds align` child process (--placement ipc, default) or an AlignmentNode in this process (inproc). One clock:
// both ends of each measurement are taken here (steady clock), so the figure is one way.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <unordered_map>

#include "commands.hpp"
#include "dds_options.hpp"
#include "signals.hpp"
#include "supervisor.hpp"
#include "tadds/config/installation.hpp"
#include "tadds/config/tuning.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/dds/alignment_node.hpp"
#include "tadds/dds/convert.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/latency/stats.hpp"
#include "tadds/sim/simulate.hpp"

namespace tadds::cli {
namespace {

struct PipelineOptions {
  DdsOptions dds;
  std::string placement = "ipc";
  std::string variant = "vatt";
  double duration_s = 30.0;
  double warmup_s = 3.0;
  std::string out_dir;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int run_pipeline(PipelineOptions o) {
  const std::string tag = std::to_string(::getpid());
  if (o.dds.topics.imu == dds::kImuTopic) o.dds.topics.imu = "tadds/latency/pipeline/imu_" + tag;
  if (o.dds.topics.nav == dds::kNavTopic) o.dds.topics.nav = "tadds/latency/pipeline/nav_" + tag;
  if (o.dds.topics.alignment == dds::kAlignmentTopic)
    o.dds.topics.alignment = "tadds/latency/pipeline/alignment_" + tag;
  if (!o.dds.security_dir.empty() || !o.dds.identity.empty())
    throw CLI::ValidationError("--security",
                               "not supported by latency pipeline (its one participant publishes as MINS and SIMU "
                               "and reads the states: no least-privilege identity does all three)");
  const sim::Scenario sc = sim::default_scenario();
  if (!(o.duration_s > o.warmup_s) || o.duration_s > 96.0)
    throw CLI::ValidationError("--duration", "must exceed --warmup and be at most the 96 s flight");
  sim::SimOptions sopt;
  sopt.simu_truth = false;
  sopt.imu_ideal = false;
  const sim::SimResult r = sim::simulate(sc, 1, sopt);
  const auto qos = dds::QosProfiles::load(o.dds.qos_file);

  dds::Participant part(qos, o.dds.profiles.participant, o.dds.domain);
  std::mutex mu;
  std::unordered_map<core::TimeNs, std::int64_t> sent;  // IMU stamp -> intended publication time
  std::vector<double> lat_ns;
  std::uint64_t states = 0, unmatched = 0;
  double denoise_delay_s = 0.0;
  const core::TimeNs warm_ns = static_cast<core::TimeNs>(o.warmup_s * 1e9);
  dds::Reader<tadds::AlignmentState> reader(
      part, o.dds.topics.alignment, o.dds.profiles.alignment_reader,
      [&](const tadds::AlignmentState& m, const dds::fdds::SampleInfo&) {
        const std::int64_t t = now_ns();
        std::lock_guard<std::mutex> lk(mu);
        ++states;
        denoise_delay_s = m.denoise_delay_s();
        auto it = sent.find(m.stamp_ns());
        if (it == sent.end()) {
          ++unmatched;
          return;
        }
        if (m.stamp_ns() >= warm_ns) lat_ns.push_back(static_cast<double>(t - it->second) - m.denoise_delay_s() * 1e9);
      });
  dds::MinsPublisher mins(part, o.dds.topics.nav, o.dds.profiles.nav_writer, 1);
  dds::SimuPublisher simu(part, o.dds.topics.imu, o.dds.profiles.imu_writer, sc.simu[0].sensor_id);

  ScopedStopSignals signals;
  Supervisor sup;
  std::unique_ptr<dds::AlignmentNode> node;
  if (o.placement == "ipc") {
    std::error_code ec;
    const std::string exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    // The child knows what any aligner knows: the installation, as a file.
    const std::string inst_path =
        (std::filesystem::temp_directory_path() / ("tadds-latency-pipeline-" + tag + "-installation.yaml")).string();
    core::write_file_atomic(inst_path, config::installation_to_yaml(sc.installation), "installation");
    std::vector<std::string> argv = {exe,
                                     "align",
                                     "--installation",
                                     inst_path,
                                     "--calibration",
                                     "",
                                     "--no-resume",
                                     "--qos-imu-reader",
                                     o.dds.profiles.imu_reader,
                                     "--qos-nav-reader",
                                     o.dds.profiles.nav_reader,
                                     "--qos-alignment-writer",
                                     o.dds.profiles.alignment_writer,
                                     "--variant",
                                     o.variant,
                                     "--exit-when-done"};
    const auto common = dds_args(o.dds);
    argv.insert(argv.end(), common.begin(), common.end());
    const std::string log =
        (std::filesystem::temp_directory_path() / ("tadds-latency-pipeline-" + tag + ".log")).string();
    sup.spawn("align", argv, log);
  } else {
    dds::AlignmentNodeConfig cfg;
    cfg.topics = o.dds.topics;
    cfg.profiles = o.dds.profiles;
    cfg.installation = sc.installation;
    for (auto& st : cfg.installation.stations) st.filter.model = o.variant;
    cfg.sensor_ids = {sc.simu[0].sensor_id};
    cfg.resume = false;
    node = std::make_unique<dds::AlignmentNode>(qos, o.dds.domain, cfg);
  }
  if (!mins.writer().wait_for_readers(1, std::chrono::seconds(15)) ||
      !simu.writer().wait_for_readers(1, std::chrono::seconds(15)) ||
      !reader.wait_for_writers(1, std::chrono::seconds(15)))
    throw Error("latency pipeline: the alignment participant did not match within 15 s");

  // Fixed rate: every sample is due at t0 + its stamp, whatever happened to the previous one.
  const auto& imu = r.simu[0].imu;
  const core::TimeNs end_ns = static_cast<core::TimeNs>(o.duration_s * 1e9);
  const auto t0 = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  std::size_t i = 0, k = 0;
  double max_late_s = 0.0;
  while (!stop_requested()) {
    const bool nav_next = i < r.mins.size() && (k >= imu.size() || r.mins[i].stamp_ns <= imu[k].stamp_ns);
    const core::TimeNs st = nav_next ? r.mins[i].stamp_ns : (k < imu.size() ? imu[k].stamp_ns : end_ns);
    if (st >= end_ns) break;
    const auto due = t0 + std::chrono::nanoseconds(st);
    std::this_thread::sleep_until(due);
    max_late_s = std::max(max_late_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - due).count());
    if (nav_next) {
      mins.publish(r.mins[i++]);
    } else {
      {
        // From the intended send time (as the ping-pong cases): a late release counts as latency,
        // and a sample published late cannot make the delay-subtracted figure negative.
        std::lock_guard<std::mutex> lk(mu);
        sent[imu[k].stamp_ns] = std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count();
      }
      simu.publish(imu[k++]);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last states
  std::vector<double> v;
  std::uint64_t n_states = 0, n_unmatched = 0;
  {
    std::lock_guard<std::mutex> lk(mu);
    v = lat_ns;
    n_states = states;
    n_unmatched = unmatched;
  }
  node.reset();
  if (o.placement == "ipc") sup.stop_all(std::chrono::seconds(5));
  if (v.empty()) {
    std::cerr << "tadds latency pipeline: no alignment state arrived after the warm-up\n";
    return 1;
  }
  const auto s = tadds::latency::summarize(v, "pipeline latency");
  const auto us = [](double x) { return x * 1e-3; };
  std::cout << fmt::format(
      "tadds latency pipeline: SIMU sample published -> AlignmentState received ({} alignment participant, "
      "variant {}, participant profile {}), {:.0f} s at 200 Hz after {:.0f} s warm-up\n",
      o.placement == "ipc" ? "`tadds align` process" : "in-process", o.variant, o.dds.profiles.participant,
      o.duration_s - o.warmup_s, o.warmup_s);
  std::cout << fmt::format(
      "  states {} (measured {}, unmatched {}), denoiser delay subtracted {:.3f} s, publisher max lateness {:.2f} "
      "ms\n",
      n_states, s.count, n_unmatched, denoise_delay_s, max_late_s * 1e3);
  std::cout << fmt::format(
      "  latency [us]: min {:.0f}  p50 {:.0f}  p90 {:.0f}  p99 {:.0f}  p99.9 {:.0f}  max {:.0f}  mean {:.0f}  stdev "
      "{:.0f}\n",
      us(s.min), us(s.p50), us(s.p90), us(s.p99), us(s.p999), us(s.max), us(s.mean), us(s.stdev));
  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    std::ofstream csv(std::filesystem::path(o.out_dir) / "pipeline_raw.csv");
    csv << "latency_ns\n";
    for (double x : v) csv << fmt::format("{:.0f}\n", x);
    nlohmann::json j = {{"what", "SIMU sample publication to AlignmentState reception, minus the denoiser delay"},
                        {"placement", o.placement},
                        {"variant", o.variant},
                        {"participant_profile", o.dds.profiles.participant},
                        {"imu_writer", o.dds.profiles.imu_writer},
                        {"imu_reader", o.dds.profiles.imu_reader},
                        {"duration_s", o.duration_s},
                        {"warmup_s", o.warmup_s},
                        {"states", n_states},
                        {"denoise_delay_s", denoise_delay_s},
                        {"latency_ns",
                         {{"count", s.count},
                          {"min", s.min},
                          {"p50", s.p50},
                          {"p90", s.p90},
                          {"p99", s.p99},
                          {"p999", s.p999},
                          {"max", s.max},
                          {"mean", s.mean},
                          {"stdev", s.stdev}}}};
    std::ofstream(std::filesystem::path(o.out_dir) / "pipeline_summary.json") << j.dump(2) << "\n";
    std::cout << "  raw data and summary in " << o.out_dir << "\n";
  }
  return 0;
}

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
  sub->add_option("--out", o->out_dir, "directory for pipeline_raw.csv and pipeline_summary.json");
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-imu-writer", o->dds.profiles.imu_writer, "ImuSample writer");
  add_profile_option(*sub, "--qos-imu-reader", o->dds.profiles.imu_reader, "ImuSample reader (alignment side)");
  sub->callback([o, &ctx] { ctx.exit_code = run_pipeline(*o); });
}

}  // namespace tadds::cli
