#pragma once
// The tadds subcommands. Each lives in its own cmd_<name>.cpp and registers itself on the app;
// its callback stores the process exit code in Context.

#include <CLI/CLI.hpp>
#include <string>

namespace tadds::cli {

struct Context {
  int exit_code = 0;
};

void register_simulate(CLI::App& app, Context& ctx);
void register_navigate(CLI::App& app, Context& ctx);
void register_denoise(CLI::App& app, Context& ctx);
void register_align(CLI::App& app, Context& ctx);
void register_montecarlo(CLI::App& app, Context& ctx);
void register_evaluate(CLI::App& app, Context& ctx);
void register_mins(CLI::App& app, Context& ctx);
void register_simu(CLI::App& app, Context& ctx);
void register_run(CLI::App& app, Context& ctx);
void register_record(CLI::App& app, Context& ctx);
void register_latency(CLI::App& app, Context& ctx);
/// `tadds latency pipeline`, added under the latency subcommand (DDS builds).
void register_latency_pipeline(CLI::App& latency, Context& ctx);
void register_echo(CLI::App& app, Context& ctx);
void register_selftest(CLI::App& app, Context& ctx);
/// `tadds security init|check` (DDS-Security material, docs/security.md).
void register_security(CLI::App& app, Context& ctx);

/// Gives every numeric option of `app` and its subcommands the number rule (option_checks.cpp).
void check_numeric_options(CLI::App& app);

/// Exit code of a subcommand that is not implemented in this build.
inline constexpr int kExitNotImplemented = 3;

}  // namespace tadds::cli
