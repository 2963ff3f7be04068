// tadds simu: the SIMU role. Publishes ImuSample increments of one or more SIMU stations from a
// scenario (the simulator's output: the same flight as `tadds mins --scenario` with the same seed,
// each station with its own lever arm, mounting, flexure and sensor errors) or from a recorded IMU
// file, paced by the samples' time stamps. One DataWriter per sensor_id.
#include <spdlog/spdlog.h>

#include <map>
#include <memory>

#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "publish_loop.hpp"
#include "scenario_source.hpp"
#include "tadds/core/error.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/io/imu_csv.hpp"

namespace tadds::cli {
namespace {

struct SimuOptions {
  DdsOptions dds;
  PublishOptions pub;
  std::string replay;
  ScenarioChoice scenario;
  std::vector<std::uint32_t> sensor_ids;
};

/// Several SimuPublishers behind the interface publish_stream expects.
class SimuSet {
 public:
  SimuSet& writer() { return *this; }
  bool publish(const TaggedImu& s) { return by_id_.at(s.sensor_id)->publish(s.s); }
  bool wait_for_readers(std::int32_t n, std::chrono::milliseconds t) {
    for (auto& p : pubs_) {
      if (!p->writer().wait_for_readers(n, t)) return false;
    }
    return true;
  }
  bool wait_for_acknowledgments(std::chrono::milliseconds t) {
    bool ok = true;
    for (auto& p : pubs_) ok = p->writer().wait_for_acknowledgments(t) && ok;
    return ok;
  }
  const std::map<std::uint32_t, dds::SimuPublisher*>& by_id() const { return by_id_; }
  void clear() {
    by_id_.clear();
    pubs_.clear();
  }
  void add(std::unique_ptr<dds::SimuPublisher> p) {
    by_id_[p->sensor_id()] = p.get();
    pubs_.push_back(std::move(p));
  }

 private:
  std::vector<std::unique_ptr<dds::SimuPublisher>> pubs_;
  std::map<std::uint32_t, dds::SimuPublisher*> by_id_;
};

int run_simu(const SimuOptions& o) {
  std::optional<io::ImuCsvReader> in;
  std::vector<TaggedImu> sim;
  std::vector<std::uint32_t> ids = o.sensor_ids;
  std::size_t k = 0;
  if (!o.replay.empty()) {
    if (ids.size() != 1) throw CLI::ValidationError("--replay", "needs exactly one --sensor-id");
    in.emplace(o.replay);
  } else {
    sim = scenario_imu(o.scenario, ids);
    if (ids.empty()) {
      const sim::Scenario sc = load_scenario_choice(o.scenario);
      for (const auto& s : sc.simu) ids.push_back(s.sensor_id);
    }
  }
  DdsOptions dopt = o.dds;
  const auto qos = load_role_profiles(dopt, "simu");
  PublishOptions popt = o.pub;
  popt.no_match_hint = no_match_hint(qos, dopt, dopt.profiles.participant);
  spdlog::info("simu: {}", qos.discovery_text(dopt.profiles.participant));
  std::unique_ptr<dds::Participant> p;
  SimuSet set;
  const auto join = [&] {
    set.clear();  // the writers before their participant
    p.reset();
    p = std::make_unique<dds::Participant>(qos, dopt.profiles.participant, dopt.domain, log_security_events("simu"));
    for (std::uint32_t id : ids) {
      set.add(std::make_unique<dds::SimuPublisher>(*p, o.dds.topics.imu, o.dds.profiles.imu_writer, id,
                                                   [](const dds::EndpointEvent& e) { spdlog::info("{}", e.message); }));
    }
  };
  join();
  std::string idtext, topics;
  for (std::uint32_t id : ids) idtext += (idtext.empty() ? "" : ",") + std::to_string(id);
  for (const auto& [id, pub] : set.by_id())
    if (topics.find(pub->topic()) == std::string::npos) topics += (topics.empty() ? "'" : ", '") + pub->topic() + "'";
  if (!set.by_id().empty() && set.by_id().begin()->second->writer().loans())
    topics += " (ImuStreamSample, one topic per sensor, written from loaned shared memory: data sharing)";
  spdlog::info("simu: sensor {} -> {} from {} (profile {}, speed {})", idtext, topics,
               o.replay.empty() ? "scenario " + (o.scenario.path.empty() ? "built-in" : o.scenario.path) : o.replay,
               o.dds.profiles.imu_writer, o.pub.speed);
  const auto r = publish_stream(
      set, popt, fmt::format("simu {}", idtext),
      [&]() -> std::optional<TaggedImu> {
        if (in) {
          auto s = in->next();
          if (!s) return std::nullopt;
          return TaggedImu{ids.front(), *s};
        }
        if (k < sim.size()) return sim[k++];
        return std::nullopt;
      },
      [](const TaggedImu& s) { return s.s.stamp_ns; }, p->secure() ? std::function<void()>(join) : nullptr);
  return r.failed == 0 ? 0 : 1;
}

}  // namespace

void register_simu(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<SimuOptions>();
  auto* sub = app.add_subcommand("simu", "Publish SIMU ImuSample increments on DDS from a scenario or an IMU file");
  sub->add_option("--sensor-id", o->sensor_ids,
                  "ImuSample sensor_id (key); repeat for several stations (default with --scenario: all)");
  auto* replay =
      sub->add_option("--replay", o->replay, "IMU CSV (the format `tadds simulate` writes); needs one --sensor-id")
          ->check(CLI::ExistingFile);
  auto* scen = sub->add_option("--scenario", o->scenario.path,
                               "scenario YAML (default: the built-in C-manoeuvre) whose SIMU output is published")
                   ->check(CLI::ExistingFile);
  auto* seed = sub->add_option("--seed", o->scenario.seed, "random seed of the scenario (default: its own)");
  replay->excludes(scen)->excludes(seed);
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-imu-writer", o->dds.profiles.imu_writer, "ImuSample writer");
  add_publish_options(*sub, o->pub);
  sub->callback([o, &ctx] { ctx.exit_code = run_simu(*o); });
}

}  // namespace tadds::cli
