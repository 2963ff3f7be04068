// The DDS subcommands in a build without DDS (TADDS_WITH_DDS=OFF): listed, and say so when run.
#include <iostream>

#include "align_common.hpp"
#include "commands.hpp"

namespace tadds::cli {
namespace {
void register_without_dds(CLI::App& app, Context& ctx, const std::string& name, const std::string& description) {
  auto* sub = app.add_subcommand(name, description + " [this build has no DDS]");
  sub->allow_extras();
  sub->callback([&ctx, name] {
    std::cerr << "tadds " << name << ": this tadds was built with TADDS_WITH_DDS=OFF\n";
    ctx.exit_code = kExitNotImplemented;
  });
}
}  // namespace

void register_selftest(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "selftest", "DDS smoke check");
}
void register_echo(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "echo", "Print samples of a tadds topic");
}
void register_mins(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "mins", "Publish MINS NavSolution");
}
void register_simu(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "simu", "Publish SIMU ImuSample");
}

void register_record(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "record", "Record the tadds topics into files");
}
void register_security(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "security", "DDS-Security material (init, check)");
}

void register_run(CLI::App& app, Context& ctx) {
  register_without_dds(app, ctx, "run", "The all-in-one demo (MINS, SIMU and alignment as processes)");
}

int run_align_live(const AlignOptions&) {
  std::cerr << "tadds align: live alignment needs DDS; this tadds was built with TADDS_WITH_DDS=OFF (use --offline)\n";
  return kExitNotImplemented;
}

}  // namespace tadds::cli
