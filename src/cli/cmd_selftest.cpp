// tadds selftest: publish and receive each tadds topic in one process, with the chosen QoS
// profiles. A quick "does DDS work here" check for a lab machine, and the smoke run of CI.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/participant.hpp"

namespace tadds::cli {
namespace {

struct SelftestOptions {
  DdsOptions dds;
  int count = 20;
  int timeout_ms = 10000;
};

template <class T>
bool roundtrip(dds::Participant& p, const std::string& topic, const std::string& wprof, const std::string& rprof,
               int count, std::chrono::milliseconds timeout, T (*make)(int)) {
  std::atomic<int> received{0};
  std::atomic<bool> mismatch{false};
  dds::Reader<T> reader(p, topic, rprof, [&](const T& s, const dds::fdds::SampleInfo&) {
    if (!(s == make(received.load()))) mismatch = true;
    ++received;
  });
  dds::Writer<T> writer(p, topic, wprof);
  const auto t0 = std::chrono::steady_clock::now();
  if (!writer.wait_for_readers(1, timeout)) {
    fmt::print("  {:<24} no match within {} ms\n", topic, timeout.count());
    return false;
  }
  for (int i = 0; i < count; ++i) {
    writer.write(make(i));
    // Paced like a sensor stream so best-effort profiles are exercised fairly.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  dds::detail::wait_until([&] { return received.load() >= count; }, timeout);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const bool ok = received.load() == count && !mismatch.load();
  fmt::print("  {:<24} sent {:>4}  received {:>4}  {}  ({:.0f} ms incl. discovery)\n", topic, count, received.load(),
             ok ? "ok" : (mismatch ? "CONTENT MISMATCH" : "LOST SAMPLES"), ms);
  return ok;
}

tadds::ImuSample make_imu(int i) {
  tadds::ImuSample m;
  m.sensor_id(7);
  m.seq(static_cast<std::uint64_t>(i));
  m.stamp_ns(5'000'000LL * (i + 1));
  m.interval_ns(5'000'000);
  m.dtheta_b({1e-5 * i, -2e-5, 3e-5});
  m.dv_b({0.01, 0.02 * i, -0.049});
  return m;
}

tadds::NavSolution make_nav(int i) {
  tadds::NavSolution m;
  m.source_id(1);
  m.seq(static_cast<std::uint64_t>(i));
  m.stamp_ns(10'000'000LL * i);
  m.lat_rad(0.7853981633974483);
  m.lon_rad(2.0943951023931953);
  m.height_m(5000.0 + i);
  m.vel_n_mps({200.0, 0.0, 0.0});
  m.q_an({1.0, 0.0, 0.0, 0.0});
  m.validity(31);
  return m;
}

tadds::AlignmentState make_alignment(int i) {
  tadds::AlignmentState m;
  m.sensor_id(7);
  m.seq(static_cast<std::uint64_t>(i));
  m.stamp_ns(100'000'000LL * i);
  m.variant(tadds::FILTER_VATT);
  m.q_bn({1.0, 0.0, 0.0, 0.0});
  m.zeta_rad({1e-3, 2e-3, -1e-3});
  m.imu_samples(static_cast<std::uint64_t>(20 * i));
  return m;
}

int run_selftest(const SelftestOptions& o) {
  if (!o.dds.security_dir.empty() || !o.dds.identity.empty())
    throw Error(
        "selftest: --security is not supported (its topics are made per process, and no permissions name them)");
  const auto qos = load_qos(o.dds);
  fmt::print("tadds selftest: QoS file {}, participant profile '{}', domain {}\n", qos.path(),
             o.dds.profiles.participant, o.dds.domain);
  dds::Participant p(qos, o.dds.profiles.participant, o.dds.domain);
  // A per-process suffix keeps concurrent selftests on one domain apart.
  const std::string sfx = fmt::format("/selftest_{}", ::getpid());
  const auto& pr = o.dds.profiles;
  const std::chrono::milliseconds timeout(o.timeout_ms);
  bool ok = true;
  ok &=
      roundtrip<tadds::ImuSample>(p, o.dds.topics.imu + sfx, pr.imu_writer, pr.imu_reader, o.count, timeout, make_imu);
  ok &= roundtrip<tadds::NavSolution>(p, o.dds.topics.nav + sfx, pr.nav_writer, pr.nav_reader, o.count, timeout,
                                      make_nav);
  ok &= roundtrip<tadds::AlignmentState>(p, o.dds.topics.alignment + sfx, pr.alignment_writer, pr.alignment_reader,
                                         o.count, timeout, make_alignment);
  fmt::print("tadds selftest: {}\n", ok ? "all topics published and received" : "FAILED");
  return ok ? 0 : 1;
}

}  // namespace

void register_selftest(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<SelftestOptions>();
  auto* sub = app.add_subcommand("selftest", "Publish and receive every tadds topic in-process (DDS smoke check)");
  add_dds_options(*sub, opts->dds);
  add_profile_option(*sub, "--qos-imu-writer", opts->dds.profiles.imu_writer, "ImuSample writer");
  add_profile_option(*sub, "--qos-imu-reader", opts->dds.profiles.imu_reader, "ImuSample reader");
  add_profile_option(*sub, "--qos-nav-writer", opts->dds.profiles.nav_writer, "NavSolution writer");
  add_profile_option(*sub, "--qos-nav-reader", opts->dds.profiles.nav_reader, "NavSolution reader");
  add_profile_option(*sub, "--qos-alignment-writer", opts->dds.profiles.alignment_writer, "AlignmentState writer");
  add_profile_option(*sub, "--qos-alignment-reader", opts->dds.profiles.alignment_reader, "AlignmentState reader");
  sub->add_option("--count", opts->count, "samples per topic")->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--timeout-ms", opts->timeout_ms, "discovery and delivery timeout per topic")->capture_default_str();
  sub->callback([opts, &ctx] { ctx.exit_code = run_selftest(*opts); });
}

}  // namespace tadds::cli
