#pragma once
// Runs the roles of `tadds run` as child processes of this host: spawns them (output to a log
// file each), notices when one exits, and stops the rest cleanly (SIGTERM, then SIGKILL after a
// grace period). No process is left behind: the destructor stops whatever still runs.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace tadds::cli {

class Supervisor {
 public:
  struct Child {
    std::string name;
    pid_t pid = -1;
    std::string log_path;
    bool running = false;
    int exit_code = -1;  ///< valid once !running: exit status, or 128 + signal
    int pidfd = -1;      ///< readable once the child exits (waits are on it, not on sleeps)
  };

  Supervisor() = default;
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts `argv` (argv[0] is the executable path) with stdout and stderr to `log_path`.
  /// Throws tadds::Error naming the role if it cannot start.
  std::size_t spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log_path);

  /// Reaps children that exited; returns the indices of those that exited since the last call.
  std::vector<std::size_t> poll();
  /// Waits for child `i` up to `timeout`; true if it exited.
  bool wait(std::size_t i, std::chrono::milliseconds timeout);
  /// Waits up to `timeout` until a running child exits (poll() then reaps it); true if one did.
  /// Returns early on a signal (so a Ctrl-C is seen at once).
  bool wait_any(std::chrono::milliseconds timeout);
  /// SIGTERM to child `i` (if running).
  void terminate(std::size_t i);
  /// SIGTERM to every running child, SIGKILL to those still running after `grace`.
  void stop_all(std::chrono::milliseconds grace);

  const Child& child(std::size_t i) const { return children_.at(i); }
  const std::vector<Child>& children() const { return children_; }
  bool any_running() const;

  /// The last `lines` lines of a child's log, for failure reports.
  static std::string tail(const std::string& path, int lines);

 private:
  void reap(Child& c, int status);
  bool wait_exit(const std::vector<std::size_t>& which, std::chrono::milliseconds timeout);
  std::vector<Child> children_;
};

}  // namespace tadds::cli
