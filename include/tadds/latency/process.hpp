#pragma once
// The echo peer as a child process: started with a "ready" pipe, stopped with SIGTERM (it tears
// its DDS entities down and exits), killed only if it does not stop in time, in which case the
// shared-memory files it left in /dev/shm are cleaned: first Fast DDS's own `fastdds shm clean`,
// then the Fast DDS files that appeared since the child was started and no live process maps or
// holds open (`fastdds shm clean` leaves the multicast discovery port's files of a killed process).

#include <sys/types.h>

#include <chrono>
#include <set>
#include <string>
#include <vector>

namespace tadds::latency {

class ChildProcess {
 public:
  /// Starts `argv` (argv[0] is the program's path) with "--ready-fd 3" appended; fd 3 is a pipe
  /// on which the child writes one line "READY ...\n" when it can serve. Every other descriptor
  /// of this process is closed in the child; it gets SIGTERM if this process dies. Waits up to
  /// `ready_timeout`; throws tadds::Error (with the child's exit status) if it dies first or
  /// stays silent, after stopping it.
  ChildProcess(std::vector<std::string> argv, std::chrono::milliseconds ready_timeout);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// The READY line without "READY " (e.g. "udp_port=40123").
  const std::string& ready_info() const { return ready_; }
  /// Value of key `k` in the READY line ("k=v" words); "" if absent.
  std::string ready_value(const std::string& k) const;

  /// SIGTERM, then waits up to `grace`; SIGKILL (and `fastdds shm clean`) if still running.
  /// Returns how it ended, e.g. "exited with status 0" or "killed (SIGKILL) after 5 s, shm cleaned".
  /// Idempotent: later calls return the same text.
  std::string stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  bool was_killed() const { return killed_; }
  bool running() const { return pid_ > 0 && !reaped_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool killed_ = false;
  std::set<std::string> shm_before_;  // Fast DDS files in /dev/shm before the child started
  std::string ready_;
  std::string ended_;
};

/// The path of this executable (/proc/self/exe).

/// Names of the Fast DDS files in `dir` (fastrtps_*, sem.fastrtps_* and the data-sharing segments fast_datasharing_*).
std::set<std::string> fastdds_shm_files(const std::string& dir = "/dev/shm");

/// Names of files in `dir` that a live process maps or holds open (from /proc/*/maps, /proc/*/fd).
std::set<std::string> shm_files_in_use(const std::string& dir = "/dev/shm");

/// Cleans after a killed Fast DDS process: runs `fastdds shm clean` (which removes the files no
/// live process holds), then removes the Fast DDS files that are not in `before` and that no live
/// process uses. Returns what happened, for the log; never throws.
std::string clean_fastdds_shm(const std::set<std::string>& before, const std::string& dir = "/dev/shm");

/// Writes "READY <info>\n" to descriptor `fd` and closes it (the child side of the pipe).
void signal_ready(int fd, const std::string& info);

}  // namespace tadds::latency
