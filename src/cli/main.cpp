// tadds: transfer alignment over DDS. One executable, one subcommand per job.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "tadds/core/error.hpp"
#include "tadds/version.hpp"

int main(int argc, char** argv) {
  using namespace tadds::cli;
  // Logs go to stderr: stdout carries data (echo, tables) that users pipe.
  spdlog::set_default_logger(spdlog::stderr_color_mt("tadds"));
  CLI::App app{"tadds " TADDS_VERSION_STRING
               ": transfer alignment over DDS (master INS -> slave IMUs, velocity + attitude matching "
               "Kalman filter, db8 wavelet cascade denoising)"};
  // 0..1 so that an unknown word is reported by name ("not expected: frobnicate").
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string(TADDS_VERSION_STRING));
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });

  Context ctx;
  register_simulate(app, ctx);
  register_navigate(app, ctx);
  register_denoise(app, ctx);
  register_align(app, ctx);
  register_montecarlo(app, ctx);
  register_evaluate(app, ctx);
  register_mins(app, ctx);
  register_simu(app, ctx);
  register_run(app, ctx);
  register_record(app, ctx);
  register_latency(app, ctx);
  register_echo(app, ctx);
  register_selftest(app, ctx);
  register_security(app, ctx);
  check_numeric_options(app);
  tadds::set_warning_handler([](const std::string& m) { spdlog::warn("{}", m); });

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::cerr << app.help() << "\ntadds: give a subcommand\n";
      return 2;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const tadds::Error& e) {
    std::cerr << "tadds: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tadds: unexpected error: " << e.what() << "\n";
    return 1;
  }
  return ctx.exit_code;
}
