// tadds latency: QoS latency experiments on the tadds topics, with the raw UDP and plain Fast DDS
// baselines measured in the same run. See docs/latency.md.
//   tadds latency run    this host: forks its echo peer (`latency pong`), measures, stops the peer
//   tadds latency ping   the measuring side, against a `latency pong` elsewhere (two hosts)
//   tadds latency pong   the echo side; serves every inter-process case of the same options
//   tadds latency pipeline   SIMU sample to AlignmentState latency (cmd_latency_pipeline.cpp)
#include "commands.hpp"
#include "signals.hpp"

#if TADDS_WITH_DDS

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <thread>

#include "dds_options.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/latency/plot.hpp"
#include "tadds/latency/process.hpp"
#include "tadds/latency_dds/experiment.hpp"

namespace tadds::cli {

namespace {

namespace ddl = tadds::dds::latency;
namespace lat = tadds::latency;
namespace fs = std::filesystem;

std::atomic<bool>& g_latency_stop = stop_flag();  // set by SIGINT/SIGTERM (signals.hpp) or the exit timer

struct MatrixOptions {
  DdsOptions dds;
  std::vector<std::string> transports{"udp", "shm", "intraprocess"};
  std::vector<std::string> types{"imu", "nav", "alignment"};
  std::vector<std::string> qos{"auto"};
  std::vector<std::string> baselines{"udp", "dds"};
  std::string topic_prefix;  // "": tadds/latency (run: tadds/latency/<pid>)
};

struct PingOptions {
  std::string mode = "fixed";
  double rate_hz = 200.0;
  std::uint64_t samples = 2000;
  double duration_s = 0.0;
  std::uint64_t warmup = 50;
  std::uint32_t rounds = 1;
  std::string order = "shuffled";
  std::uint64_t order_seed = 1;
  double reply_timeout_ms = 1000.0;
  double discovery_timeout_ms = 10000.0;
  double spin_us = 100.0;
  std::string out_dir;
  bool no_plot = false;
  bool histogram = false;
  bool quiet = false;
  std::string udp_peer = "127.0.0.1:17400";
  bool remote = false;
  std::string echo_handoff = "listener";
};

struct PongOptions {
  std::string udp_bind = "127.0.0.1";
  int udp_port = 17400;
  std::string echo_handoff = "listener";
  double exit_after_s = 0.0;
  int ready_fd = -1;
};

void add_matrix_options(CLI::App& sub, MatrixOptions& o) {
  add_qos_file_and_domain(sub, o.dds);
  sub.add_option(
         "--transports", o.transports,
         "transports: udp, shm, loopback, intraprocess, lab, secure-auth, secure-sign, secure-encrypt (need --security "
         "DIR --identity latency), ipc:PROFILE, inproc:PROFILE (participant profile)")
      ->delimiter(',')
      ->capture_default_str();
  sub.add_option("--types", o.types,
                 "types: imu, imu_stream (the unkeyed per-sensor IMU type of tadds.imu.zero_copy), nav, alignment, "
                 "ping:N (LatencyPing of N serialized bytes)")
      ->delimiter(',')
      ->capture_default_str();
  sub.add_option("--qos", o.qos,
                 "endpoint profile sets (NAME.writer / NAME.reader in the QoS file); auto = the type's default set, as "
                 "the tadds roles use it")
      ->delimiter(',')
      ->capture_default_str();
  sub.add_option("--baselines", o.baselines, "udp, dds, or none")
      ->delimiter(',')
      ->check(CLI::IsMember({"udp", "dds", "none"}))
      ->capture_default_str();
  sub.add_option("--topic-prefix", o.topic_prefix,
                 "topic name prefix; ping and pong must agree (default tadds/latency; run: tadds/latency/<pid>)");
}

void add_ping_options(CLI::App& sub, PingOptions& o) {
  sub.add_option("--mode", o.mode, "fixed (open loop at --rate-hz) or flat (closed loop, as fast as replies come)")
      ->check(CLI::IsMember({"fixed", "flat"}))
      ->capture_default_str();
  sub.add_option("--rate-hz", o.rate_hz, "send rate of the fixed mode")
      ->check(CLI::Range(0.001, 1e6))
      ->capture_default_str();
  auto* n = sub.add_option("--samples", o.samples, "measured samples per case (over all rounds)")
                ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}))
                ->capture_default_str();
  sub.add_option("--duration-s", o.duration_s, "measuring time per case instead of --samples (over all rounds)")
      ->check(CLI::PositiveNumber)
      ->excludes(n);
  sub.add_option("--warmup", o.warmup, "samples sent and dropped before measuring, per round")->capture_default_str();
  sub.add_option("--rounds", o.rounds, "interleave the cases in this many rounds (fairer on a noisy machine)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub.add_option("--order", o.order,
                 "case order within a round: shuffled (anew each round, so no case always runs first or after "
                 "the same one) or fixed (matrix order)")
      ->check(CLI::IsMember({"shuffled", "fixed"}))
      ->capture_default_str();
  sub.add_option("--order-seed", o.order_seed, "seed of the shuffled order (recorded in summary.json)")
      ->capture_default_str();
  sub.add_option("--reply-timeout-ms", o.reply_timeout_ms, "flat mode: wait per ping; both: final wait for replies")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--discovery-timeout-ms", o.discovery_timeout_ms, "how long a case may take to get its first reply")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--spin-us", o.spin_us, "fixed mode: spin this long before each scheduled send (punctual sends)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  sub.add_option("--out-dir", o.out_dir, "write summary.json, raw.csv, histograms.csv and latency.png here");
  sub.add_flag("--no-plot", o.no_plot, "do not draw latency.png");
  sub.add_flag("--histogram", o.histogram, "print each case's histogram");
  sub.add_flag("--quiet", o.quiet, "no progress lines");
}

ddl::Handoff parse_handoff(const std::string& s) {
  return s == "thread" ? ddl::Handoff::thread : ddl::Handoff::listener;
}

ddl::Matrix make_matrix(const MatrixOptions& o, const std::string& default_prefix) {
  ddl::Matrix m;
  for (const auto& f : o.dds.qos_files) m.qos_files.push_back(fs::absolute(f).string());
  m.discovery = dds::Discovery{o.dds.peers, o.dds.discovery_servers};
  m.domain = o.dds.domain;
  for (const auto& t : o.transports) m.transports.push_back(ddl::parse_transport_spec(t));
  for (const auto& t : o.types) m.types.push_back(ddl::parse_type_spec(t));
  m.qos_sets = o.qos;
  const auto has = [&](const char* b) {
    return std::find(o.baselines.begin(), o.baselines.end(), b) != o.baselines.end();
  };
  if (has("none") && o.baselines.size() > 1) throw Error("--baselines: 'none' cannot be combined with others");
  m.baseline_udp = has("udp");
  m.baseline_dds = has("dds");
  m.topic_prefix = o.topic_prefix.empty() ? default_prefix : o.topic_prefix;
  if (!o.dds.security_dir.empty() || !o.dds.identity.empty()) {
    if (o.dds.security_dir.empty() || o.dds.identity.empty())
      throw Error(
          "--security DIR and --identity NAME go together (the secure cases use identity 'latency' of "
          "scripts/security-init.sh --latency)");
    m.security = dds::SecurityIdentity{fs::absolute(o.dds.security_dir).lexically_normal().string(), o.dds.identity};
  }
  m.validate();
  return m;
}

ddl::PingSettings make_ping_settings(const PingOptions& o) {
  ddl::PingSettings s;
  auto& p = s.plan;
  p.mode = o.mode == "flat" ? lat::Mode::flat_out : lat::Mode::fixed_rate;
  p.rate_hz = o.rate_hz;
  s.rounds = o.rounds;
  s.shuffle_rounds = o.order == "shuffled";
  s.order_seed = o.order_seed;
  if (o.duration_s > 0.0) {
    p.samples = 0;
    p.duration_ns = static_cast<std::int64_t>(std::llround(o.duration_s * 1e9 / o.rounds));
  } else {
    if (o.samples % o.rounds != 0)
      throw Error(fmt::format("--samples {} is not a multiple of --rounds {}", o.samples, o.rounds));
    p.samples = o.samples / o.rounds;
  }
  p.warmup = o.warmup;
  p.reply_timeout_ns = static_cast<std::int64_t>(o.reply_timeout_ms * 1e6);
  p.handshake_timeout_ns = static_cast<std::int64_t>(o.discovery_timeout_ms * 1e6);
  p.spin_ns = static_cast<std::int64_t>(o.spin_us * 1e3);
  p.validate();
  s.udp_peer = o.udp_peer;
  s.same_host = !o.remote;
  s.ipc_echo_handoff = parse_handoff(o.echo_handoff);
  s.verbose = !o.quiet;
  return s;
}

std::vector<std::string> matrix_args(const ddl::Matrix& m, const MatrixOptions& o) {
  auto join = [](const std::vector<std::string>& v) { return fmt::format("{}", fmt::join(v, ",")); };
  std::vector<std::string> a = {"--domain",       std::to_string(m.domain),
                                "--transports",   join(o.transports),
                                "--types",        join(o.types),
                                "--qos",          join(o.qos),
                                "--baselines",    join(o.baselines),
                                "--topic-prefix", m.topic_prefix};
  for (const auto& f : m.qos_files) a.insert(a.end(), {"--qos-file", f});
  for (const auto& p : m.discovery.peers) a.insert(a.end(), {"--peers", p});
  for (const auto& sv : m.discovery.servers) a.insert(a.end(), {"--discovery-server", sv});
  if (m.security) a.insert(a.end(), {"--security", m.security->dir, "--identity", m.security->name});
  return a;
}

int report(ddl::PingRun& run, const PingOptions& o) {
  std::cout << "\n" << lat::format_table(run.results);
  if (o.histogram)
    for (const auto& c : run.results)
      if (c.stats.latency_ns)
        std::cout << "\n" << c.info.name << "\n" << lat::render_histogram(c.stats.histogram, 1e3, "us");
  for (const auto& c : run.results)
    if (c.status != "ok") fmt::print("{}: {}: {}\n", c.info.name, c.status, c.reason);
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    const fs::path d(o.out_dir);
    lat::write_summary_json((d / "summary.json").string(), run.environment, run.settings, run.results);
    lat::write_raw_csv((d / "raw.csv").string(), run.results);
    lat::write_histogram_csv((d / "histograms.csv").string(), run.results);
    std::string plotted;
    if (!o.no_plot) {
      const std::string err = lat::write_plot(o.out_dir);
      if (err.empty())
        plotted = ", latency.png";
      else
        std::cerr << "tadds latency: " << err << "\n";
    }
    fmt::print("wrote {}: summary.json, raw.csv, histograms.csv{}\n", o.out_dir, plotted);
  }
  fmt::print("one-way latency = round trip / 2 on one CLOCK_MONOTONIC; {}; load average at start {}, at end {}\n",
             run.settings["mode"].get<std::string>(), run.environment["load_average_1_5_15min"].get<std::string>(),
             run.environment["load_average_at_end"].get<std::string>());
  return run.all_ok ? 0 : 1;
}

int run_local(const MatrixOptions& mo, PingOptions po) {
  ScopedStopSignals signals;
  const ddl::Matrix m = make_matrix(mo, fmt::format("tadds/latency/{}", ::getpid()));
  ddl::PingSettings s = make_ping_settings(po);
  const bool any_ipc =
      std::any_of(m.transports.begin(), m.transports.end(), [](const auto& t) { return !t.in_process; });
  // The peer is started before this process creates any DDS entity, so it inherits none.
  std::unique_ptr<lat::ChildProcess> peer;
  if (any_ipc) {
    std::vector<std::string> argv{core::executable_path(), "latency", "pong"};
    for (auto& a : matrix_args(m, mo)) argv.push_back(a);
    for (const char* a : {"--udp-bind", "127.0.0.1", "--udp-port", "0", "--echo-handoff"}) argv.emplace_back(a);
    argv.push_back(po.echo_handoff);
    peer = std::make_unique<lat::ChildProcess>(argv, std::chrono::milliseconds(30000));
    s.udp_peer = "127.0.0.1:" + peer->ready_value("udp_port");
    s.same_host = true;
  }
  fmt::print("tadds latency: {} mode{}, {} per case in {} round(s), warm-up {} per round; echo peer {}\n",
             lat::to_string(s.plan.mode),
             s.plan.mode == lat::Mode::fixed_rate ? fmt::format(" at {} Hz", s.plan.rate_hz) : std::string(),
             po.duration_s > 0 ? fmt::format("{} s", po.duration_s) : fmt::format("{} samples", po.samples), s.rounds,
             s.plan.warmup, peer ? fmt::format("pid {}", peer->pid()) : std::string("none (in-process only)"));
  std::cout.flush();
  ddl::PingRun run = ddl::run_ping(m, s, &g_latency_stop, std::cerr);
  if (peer) {
    const std::string ended = peer->stop();
    run.environment["echo_peer"] = {{"pid", peer->pid()}, {"ended", ended}, {"killed", peer->was_killed()}};
    if (peer->was_killed()) std::cerr << "tadds latency: the echo peer had to be killed: " << ended << "\n";
  }
  run.environment["command"] = "tadds latency run";
  return report(run, po);
}

int run_ping_only(const MatrixOptions& mo, const PingOptions& po) {
  ScopedStopSignals signals;
  const ddl::Matrix m = make_matrix(mo, "tadds/latency");
  ddl::PingSettings s = make_ping_settings(po);
  fmt::print("tadds latency ping: {} mode, UDP echo at {}, topic prefix {}\n", lat::to_string(s.plan.mode), s.udp_peer,
             m.topic_prefix);
  ddl::PingRun run = ddl::run_ping(m, s, &g_latency_stop, std::cerr);
  run.environment["command"] = "tadds latency ping";
  run.environment["echo_peer"] = {{"udp_peer", s.udp_peer}, {"same_host", s.same_host}};
  return report(run, po);
}

int run_pong(const MatrixOptions& mo, const PongOptions& po) {
  ScopedStopSignals signals;
  const ddl::Matrix m = make_matrix(mo, "tadds/latency");
  ddl::PongSettings s;
  s.udp_bind = po.udp_bind;
  s.udp_port = static_cast<std::uint16_t>(po.udp_port);
  s.handoff = parse_handoff(po.echo_handoff);
  s.ready_fd = po.ready_fd;
  std::thread timer;
  std::atomic<bool> done{false};
  if (po.exit_after_s > 0)
    timer = std::thread([&] {
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(po.exit_after_s);
      while (!done.load() && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      g_latency_stop = true;
    });
  try {
    ddl::serve_pong(m, s, g_latency_stop, std::cerr);
  } catch (...) {
    done = true;
    if (timer.joinable()) timer.join();
    throw;
  }
  done = true;
  if (timer.joinable()) timer.join();
  std::cerr << "tadds latency pong: stopped\n";
  return 0;
}

}  // namespace

void register_latency(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("latency", "QoS latency experiments on the tadds topics, with baselines");
  sub->require_subcommand(1);

  auto run_m = std::make_shared<MatrixOptions>();
  auto run_p = std::make_shared<PingOptions>();
  auto* run = sub->add_subcommand("run", "Measure on this host: forks the echo peer, runs every case, stops the peer");
  add_matrix_options(*run, *run_m);
  add_ping_options(*run, *run_p);
  run->add_option("--echo-handoff", run_p->echo_handoff, "how the inter-process echo replies: listener or thread")
      ->check(CLI::IsMember({"listener", "thread"}))
      ->capture_default_str();
  run->callback([run_m, run_p, &ctx] { ctx.exit_code = run_local(*run_m, *run_p); });

  auto ping_m = std::make_shared<MatrixOptions>();
  auto ping_p = std::make_shared<PingOptions>();
  auto* ping = sub->add_subcommand("ping", "The measuring side, against a `tadds latency pong` (e.g. on another host)");
  add_matrix_options(*ping, *ping_m);
  add_ping_options(*ping, *ping_p);
  ping->add_option("--udp-peer", ping_p->udp_peer, "HOST:PORT of the pong's UDP echo")->capture_default_str();
  ping->add_flag("--remote", ping_p->remote, "the pong runs on another host (transports are labelled UDPv4)");
  ping->add_option("--echo-handoff", ping_p->echo_handoff, "what the pong uses (for the report only)")
      ->check(CLI::IsMember({"listener", "thread"}))
      ->capture_default_str();
  ping->callback([ping_m, ping_p, &ctx] { ctx.exit_code = run_ping_only(*ping_m, *ping_p); });

  auto pong_m = std::make_shared<MatrixOptions>();
  auto pong_o = std::make_shared<PongOptions>();
  auto* pong = sub->add_subcommand("pong", "The echo side: serves every inter-process case of the same options");
  add_matrix_options(*pong, *pong_m);
  pong->add_option("--udp-bind", pong_o->udp_bind, "address of the UDP echo (0.0.0.0: every interface)")
      ->capture_default_str();
  pong->add_option("--udp-port", pong_o->udp_port, "port of the UDP echo (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  pong->add_option("--echo-handoff", pong_o->echo_handoff, "reply from the listener callback, or from a thread")
      ->check(CLI::IsMember({"listener", "thread"}))
      ->capture_default_str();
  pong->add_option("--exit-after-s", pong_o->exit_after_s, "stop after this many seconds (0: on SIGINT/SIGTERM)")
      ->capture_default_str();
  pong->add_option("--ready-fd", pong_o->ready_fd, "write READY to this descriptor when serving (used by `run`)")
      ->group("");
  pong->callback([pong_m, pong_o, &ctx] { ctx.exit_code = run_pong(*pong_m, *pong_o); });

  register_latency_pipeline(*sub, ctx);
}

}  // namespace tadds::cli

#else  // built without DDS

#include <iostream>
#include <thread>

namespace tadds::cli {

void register_latency(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("latency", "QoS latency experiments on the tadds topics [needs a build with DDS]");
  sub->allow_extras();
  sub->callback([&ctx] {
    std::cerr << "tadds latency: this build has no DDS (configure with -DTADDS_WITH_DDS=ON)\n";
    ctx.exit_code = kExitNotImplemented;
  });
}

}  // namespace tadds::cli

#endif
