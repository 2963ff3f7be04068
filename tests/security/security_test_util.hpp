#pragma once
// The security tests' material: a PKI of scripts/security-init.sh for this test process (its own
// topic names, so parallel tests never cross) and the intruders of tests/security/make_intruders.sh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tadds::test {

struct Shell {
  int rc = -1;
  std::string out;
};

/// Runs a shell command line; its exit code and output (stdout and stderr).
inline Shell shell(const std::string& cmd) {
  Shell r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Topic names of this test process (letters, digits, '_' and '/' only).
struct SecTopics {
  std::string imu, nav, alignment;
  std::string args() const { return " --imu-topic " + imu + " --nav-topic " + nav + " --alignment-topic " + alignment; }
};
inline SecTopics sec_topics() {
  const std::string tag = std::to_string(::getpid());
  return {"sec/imu_" + tag, "sec/nav_" + tag, "sec/alignment_" + tag};
}

/// Makes DIR with scripts/security-init.sh for the topics (stations 1 and 2) and, in DIR_intruders,
/// the intruder material. Fails the test if either script fails.
inline std::filesystem::path make_pki(const std::filesystem::path& dir, const SecTopics& t,
                                      const std::string& extra = "") {
  const Shell init = shell(std::string(TADDS_SOURCE_DIR) + "/scripts/security-init.sh " + dir.string() +
                           " --force --stations 1,2" + t.args() + " " + extra);
  EXPECT_EQ(init.rc, 0) << init.out;
  const std::filesystem::path intruders = dir.string() + "_intruders";
  const Shell intr = shell(std::string(TADDS_SOURCE_DIR) + "/tests/security/make_intruders.sh " + dir.string() + " " +
                           intruders.string());
  EXPECT_EQ(intr.rc, 0) << intr.out;
  return intruders;
}

}  // namespace tadds::test
