#pragma once
// A `tadds` process in the background with its output in a log file, bounded: stopped (SIGTERM,
// then SIGKILL after 5 s, and the shared memory a killed process left is cleaned) when the object
// goes, so a failing test leaves nothing running.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "security_test_util.hpp"

namespace tadds::test {

class Background {
 public:
  Background(const std::string& args, std::string log) : log_(std::move(log)) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string cmd = "exec " + std::string(TADDS_CLI) + " " + args + " > '" + log_ + "' 2>&1";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Background() { stop(); }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  /// Waits up to `timeout` for the process to end by itself; its exit code, or -1 if still running.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (rc_ < 0 && pid_ > 0) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        rc_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        break;
      }
      if (std::chrono::steady_clock::now() >= end) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return rc_;
  }
  /// Stops it if it still runs (SIGTERM, then SIGKILL); its exit code.
  int stop() {
    if (pid_ <= 0 || rc_ >= 0) return rc_;
    ::kill(pid_, SIGTERM);
    if (wait(std::chrono::seconds(5)) < 0) {
      ::kill(pid_, SIGKILL);
      wait(std::chrono::seconds(5));
      // A killed Fast DDS process leaves its shared-memory segments; this removes those no live
      // process uses.
      if (std::system("fastdds shm clean > /dev/null 2>&1") != 0) std::fprintf(stderr, "fastdds shm clean failed\n");
    }
    return rc_;
  }
  std::string output() const { return read_text(log_); }
  const std::string& log() const { return log_; }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int rc_ = -1;
};

}  // namespace tadds::test
