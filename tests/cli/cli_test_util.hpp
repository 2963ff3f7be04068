#pragma once
// Running the tadds executable from a test, a scratch directory per test process, and reading an
// alignment state file back.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "tadds/io/csv.hpp"
#include "test_util.hpp"

namespace tadds::test {

struct Cmd {
  int rc = -1;
  std::string out;  // stdout and stderr
};

/// Runs a shell command line and returns its exit code and output (stdout and stderr).
inline Cmd run_cmd(const std::string& line) {
  Cmd c;
  FILE* p = popen((line + " 2>&1").c_str(), "r");
  if (!p) return c;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) c.out += buf;
  const int st = pclose(p);
  c.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

/// Runs `tadds ARGS` (through the shell) and returns its exit code and output.
inline Cmd run_tadds(const std::string& args) {
  return run_cmd(std::string(TADDS_CLI) + " " + args);
}

/// A fresh directory of this test process (ctest runs the tests as parallel processes).
inline std::filesystem::path tmp_dir(const std::string& name) {
  const auto d = std::filesystem::path(TADDS_BINARY_DIR) / "test_tmp" / (name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The whole content of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// The last data row of a CSV file (e.g. an alignment state file), by column name.
inline std::map<std::string, double> last_row(const std::filesystem::path& p) {
  io::CsvReader r(p.string());
  std::vector<double> last;
  while (r.next()) {
    last.clear();
    for (std::size_t i = 0; i < r.columns().size(); ++i) last.push_back(r.get(i));
  }
  std::map<std::string, double> m;
  for (std::size_t i = 0; i < last.size(); ++i) m[r.columns()[i]] = last[i];
  return m;
}

}  // namespace tadds::test
