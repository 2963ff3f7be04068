#pragma once
// Helpers shared by the test programs: the message of a tadds::Error, waiting on a condition, and a
// DDS domain id that no other test process running at the same time holds.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "tadds/core/error.hpp"

namespace tadds::test {

/// The message of the tadds::Error that `f` throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Polls `pred` every 5 ms until it holds (true) or `timeout` passes (false).
inline bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// A DDS domain id in [first, first + count) held by this process alone while it runs.
/// A domain derived from the pid alone collides (pid % 100) when ctest runs many test processes at
/// once, and a participant of another test then shows up in counts of discovered peers. Each id is
/// claimed with an exclusive flock on a file in the temp directory; the kernel drops the lock when
/// the process ends, however it ends. The search starts at the pid so that processes rarely probe.
inline int claim_domain_id(int first, int count) {
  const auto dir = std::filesystem::temp_directory_path() / "tadds-test-domains";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const int start = static_cast<int>(::getpid() % count);
  for (int pass = 0; pass < 200; ++pass) {
    for (int i = 0; i < count; ++i) {
      const int d = first + (start + i) % count;
      const auto path = (dir / (std::to_string(d) + ".lock")).string();
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the lock lives with us
      ::close(fd);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // all held: wait for one to end
  }
  return first + start;  // every id held for 10 s: share one rather than fail
}

/// This process's domain id for DDS tests (1..100), the same on every call. Its well-known RTPS
/// ports (7400 + 250 * id + offsets) stay below Linux's ephemeral range (32768..60999): a port
/// there can be taken by any process's unbound socket, and a vendor that binds its multicast port
/// without SO_REUSEADDR (Cyclone) then fails with "address in use".
inline int test_domain_id() {
  static const int d = claim_domain_id(1, 100);
  return d;
}

}  // namespace tadds::test
