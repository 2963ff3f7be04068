// tadds mins: the MINS role. Publishes NavSolution from a scenario (the simulator's MINS output;
// the built-in C-manoeuvre by default) or from a recorded MINS file, paced by the samples' time
// stamps (real time, --speed X, or --speed max).
#include <spdlog/spdlog.h>

#include <memory>

#include "commands.hpp"
#include "dds_options.hpp"
#include "dds_security.hpp"
#include "publish_loop.hpp"
#include "scenario_source.hpp"
#include "tadds/dds/publishers.hpp"
#include "tadds/io/nav_csv.hpp"

namespace tadds::cli {
namespace {

struct MinsOptions {
  DdsOptions dds;
  PublishOptions pub;
  std::string replay;
  ScenarioChoice scenario;
  std::uint32_t source_id = 1;
};

/// The MINS writer behind the interface publish_stream expects, whichever participant it is on now.
struct MinsSlot {
  std::unique_ptr<dds::MinsPublisher>& pub;
  auto& writer() { return pub->writer(); }
  bool publish(const core::NavSample& s) { return pub->publish(s); }
};

int run_mins(const MinsOptions& o) {
  std::optional<io::NavCsvReader> in;
  std::vector<core::NavSample> sim;
  std::size_t k = 0;
  if (!o.replay.empty()) {
    in.emplace(o.replay);
  } else {
    sim = scenario_nav(o.scenario);
  }
  DdsOptions dopt = o.dds;
  const auto qos = load_role_profiles(dopt, "mins");
  PublishOptions popt = o.pub;
  popt.no_match_hint = no_match_hint(qos, dopt, dopt.profiles.participant);
  spdlog::info("mins: {}", qos.discovery_text(dopt.profiles.participant));
  std::unique_ptr<dds::Participant> p;
  std::unique_ptr<dds::MinsPublisher> writer;
  const auto join = [&] {
    writer.reset();  // the writer before its participant
    p.reset();
    p = std::make_unique<dds::Participant>(qos, dopt.profiles.participant, dopt.domain, log_security_events("mins"));
    writer = std::make_unique<dds::MinsPublisher>(*p, o.dds.topics.nav, o.dds.profiles.nav_writer, o.source_id,
                                                  [](const dds::EndpointEvent& e) { spdlog::info("{}", e.message); });
  };
  join();
  MinsSlot pub{writer};
  spdlog::info("mins: source {} -> '{}' from {} (profile {}, speed {})", o.source_id, o.dds.topics.nav,
               o.replay.empty() ? "scenario " + (o.scenario.path.empty() ? "built-in" : o.scenario.path) : o.replay,
               o.dds.profiles.nav_writer, o.pub.speed);
  const auto r = publish_stream(
      pub, popt, "mins",
      [&]() -> std::optional<core::NavSample> {
        if (in) return in->next();
        if (k < sim.size()) return sim[k++];
        return std::nullopt;
      },
      [](const core::NavSample& s) { return s.stamp_ns; }, p->secure() ? std::function<void()>(join) : nullptr);
  return r.failed == 0 ? 0 : 1;
}

}  // namespace

void register_mins(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<MinsOptions>();
  auto* sub = app.add_subcommand("mins", "Publish MINS NavSolution on DDS from a scenario or a MINS file");
  auto* replay = sub->add_option("--replay", o->replay, "MINS navigation CSV (the format `tadds simulate` writes)")
                     ->check(CLI::ExistingFile);
  auto* scen = sub->add_option("--scenario", o->scenario.path,
                               "scenario YAML (default: the built-in C-manoeuvre) whose MINS output is published")
                   ->check(CLI::ExistingFile);
  auto* seed = sub->add_option("--seed", o->scenario.seed, "random seed of the scenario (default: its own)");
  replay->excludes(scen)->excludes(seed);
  sub->add_option("--source-id", o->source_id, "NavSolution source_id (key)")->capture_default_str();
  add_dds_options(*sub, o->dds);
  add_profile_option(*sub, "--qos-nav-writer", o->dds.profiles.nav_writer, "NavSolution writer");
  add_publish_options(*sub, o->pub);
  sub->callback([o, &ctx] { ctx.exit_code = run_mins(*o); });
}

}  // namespace tadds::cli
