#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tadds/core/error.hpp"
#include "tadds/core/files.hpp"
#include "tadds/latency/plot.hpp"

#ifndef TADDS_SOURCE_SCRIPTS_DIR
#error "TADDS_SOURCE_SCRIPTS_DIR must be defined by the build"
#endif

namespace tadds::latency {

std::string write_plot(const std::string& dir, const std::string& python) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  fs::path script;
  try {
    script = core::find_data_file({std::string(TADDS_SOURCE_SCRIPTS_DIR) + "/plot_latency.py"},
                                  "share/tadds/scripts/plot_latency.py", "plot script plot_latency.py");
  } catch (const Error& e) {
    return std::string("plot: ") + e.what();
  }
  if (::access(python.c_str(), X_OK) != 0)
    return fmt::format(
        "plot: {} not found; install python3-matplotlib (scripts/install-deps.sh), then run: {} {} {} {} {}", python,
        python, script.string(), (d / "summary.json").string(), (d / "raw.csv").string(), (d / "latency.png").string());
  const std::string cmd =
      fmt::format("'{}' '{}' '{}' '{}' '{}'", python, script.string(), (d / "summary.json").string(),
                  (d / "raw.csv").string(), (d / "latency.png").string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return fmt::format("plot: '{}' failed with status {}", cmd, rc);
  return {};
}

}  // namespace tadds::latency
