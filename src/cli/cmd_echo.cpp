// tadds echo TOPIC: print the samples of a tadds topic in readable form (like `ros2 topic echo`).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "signals.hpp"
#include "tadds/dds/format.hpp"
#include "tadds/dds/participant.hpp"

namespace tadds::cli {
namespace {

struct EchoOptions {
  DdsOptions dds;
  std::string topic;
  std::string type;  // imu | nav | alignment; inferred from the topic name when empty
  std::string format = "text";
  std::string reader_profile;  // empty: the role's default for the type
  long count = 0;              // 0: until stopped
  double timeout_s = 0.0;      // 0: no timeout
  long key = -1;               // only this sensor_id / source_id
};

/// Lines produced on the Fast DDS thread, printed by the main thread.
class LineQueue {
 public:
  void push(std::string s) {
    std::lock_guard<std::mutex> l(m_);
    q_.push_back(std::move(s));
    cv_.notify_one();
  }
  bool pop(std::string& out, std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> l(m_);
    if (!cv_.wait_for(l, wait, [&] { return !q_.empty(); })) return false;
    out = std::move(q_.front());
    q_.pop_front();
    return true;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::string> q_;
};

std::string infer_type(const EchoOptions& o) {
  if (!o.type.empty()) return o.type;
  const auto& t = o.dds.topics;
  auto matches = [&](const std::string& base) { return o.topic == base || o.topic.rfind(base + "/", 0) == 0; };
  if (matches(t.imu)) return "imu";
  if (matches(t.nav)) return "nav";
  if (matches(t.alignment)) return "alignment";
  throw Error(fmt::format("topic '{}': cannot tell its type from the name; give --type imu|nav|alignment", o.topic));
}

template <class T>
std::uint32_t key_of(const T& m) {
  if constexpr (std::is_same_v<T, tadds::NavSolution>) {
    return m.source_id();
  } else {
    return m.sensor_id();
  }
}

template <class T>
int echo(const EchoOptions& o, const std::string& default_profile) {
  DdsOptions dopt = o.dds;
  const auto qos = load_role_profiles(dopt, "echo");
  dds::Participant p(qos, dopt.profiles.participant, dopt.domain, log_security_events("echo"));
  LineQueue lines;
  const bool json = o.format == "json";
  dds::Reader<T> reader(
      p, o.topic, o.reader_profile.empty() ? default_profile : o.reader_profile,
      [&](const T& m, const dds::fdds::SampleInfo&) {
        if (o.key >= 0 && key_of(m) != static_cast<std::uint32_t>(o.key)) return;
        lines.push(json ? dds::to_json(m).dump() : dds::to_text(m));
      },
      [](const dds::EndpointEvent& e) {
        if (e.kind == dds::EndpointEvent::Kind::incompatible_qos)
          spdlog::error("{}", e.message);
        else
          spdlog::info("{}", e.message);
      });
  spdlog::info("echo: listening on '{}' (domain {}, QoS file {})", o.topic, o.dds.domain, qos.path());
  install_stop_signals();
  const auto start = std::chrono::steady_clock::now();
  long printed = 0;
  std::string line;
  while (!stop_requested() && (o.count == 0 || printed < o.count)) {
    if (o.timeout_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > o.timeout_s)
      break;
    if (lines.pop(line, std::chrono::milliseconds(100))) {
      fmt::print("{}\n", line);
      std::fflush(stdout);
      ++printed;
    }
  }
  if (o.count > 0 && printed < o.count) {
    spdlog::warn("echo: {} of {} samples before {}", printed, o.count, stop_requested() ? "stop" : "timeout");
    return stop_requested() ? 0 : 1;
  }
  return 0;
}

int run_echo(const EchoOptions& o) {
  const std::string type = infer_type(o);
  const auto& pr = o.dds.profiles;
  if (type == "imu") return echo<tadds::ImuSample>(o, pr.imu_reader);
  if (type == "nav") return echo<tadds::NavSolution>(o, pr.nav_reader);
  return echo<tadds::AlignmentState>(o, pr.alignment_reader);
}

}  // namespace

void register_echo(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<EchoOptions>();
  auto* sub = app.add_subcommand("echo", "Print samples of a tadds topic in readable form");
  sub->add_option("topic", o->topic, "topic name, e.g. tadds/alignment")->required();
  add_dds_options(*sub, o->dds);
  sub->add_option("--type", o->type, "sample type (default: from the topic name)")
      ->check(CLI::IsMember({"imu", "nav", "alignment"}));
  sub->add_option("--format", o->format, "text (units people read) or json (SI, one object per line)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  sub->add_option("--qos-reader", o->reader_profile, "reader QoS profile (default: the type's reader profile)");
  sub->add_option("--count", o->count, "stop after N samples (0: until Ctrl-C)")->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "stop after S seconds (0: never); with --count, exit 1 if short")
      ->capture_default_str();
  sub->add_option("--key", o->key, "only samples of this sensor_id / source_id");
  sub->callback([o, &ctx] { ctx.exit_code = run_echo(*o); });
}

}  // namespace tadds::cli
