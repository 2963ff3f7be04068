// tadds security: the DDS-Security material of a tadds network (docs/security.md).
//   tadds security init DIR [options of scripts/security-init.sh]   CAs, identities, signed documents
//   tadds security check --security DIR --identity NAME             the checks a role does at start
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "dds_security.hpp"

namespace tadds::cli {

void register_security(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("security", "DDS-Security material: make it (init) or check an identity (check)");
  sub->require_subcommand(1);

  auto init_args = std::make_shared<std::vector<std::string>>();
  auto* init = sub->add_subcommand(
      "init",
      "Make CAs, identities (mins, simu-<id>, align, monitor), governance and permissions with openssl: runs "
      "scripts/security-init.sh (its --help lists the options: --stations, --*-topic, --days, --force, ...)");
  init->allow_extras();
  init->prefix_command();
  init->callback([init, &ctx] { ctx.exit_code = run_security_init(init->remaining()); });

  auto opts = std::make_shared<DdsOptions>();
  auto* check = sub->add_subcommand(
      "check",
      "Check the files of one identity as a role does before it creates its participant; print what it grants");
  add_dds_options(*check, *opts);
  check->callback([opts, &ctx] {
    if (opts->security_dir.empty()) throw CLI::ValidationError("--security", "give --security DIR --identity NAME");
    const auto q = load_role_profiles(*opts, "security check");
    const auto f = dds::check_security_files(q.participant_qos(opts->profiles.participant), opts->profiles.participant);
    std::cout << fmt::format(
        "identity {} of {}: subject {}\n  certificate {} valid until {}\n  permissions {} valid until {}\n  "
        "publish: {}\n  subscribe: {}\n  participant profile: {}\n",
        opts->identity, q.security()->dir, f.subject, f.certificate, f.not_after, f.permissions, f.grant_until,
        f.publish.empty() ? std::string("nothing") : fmt::format("{}", fmt::join(f.publish, ", ")),
        f.subscribe.empty() ? std::string("nothing") : fmt::format("{}", fmt::join(f.subscribe, ", ")),
        opts->profiles.participant);
    ctx.exit_code = 0;
  });
}

}  // namespace tadds::cli
