#include "supervisor.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

#include "tadds/core/error.hpp"

extern char** environ;

namespace tadds::cli {

namespace {
/// A descriptor that becomes readable when the process exits (Linux pidfd), or -1.
int pidfd_of(pid_t pid) {
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
}
}  // namespace

Supervisor::~Supervisor() {
  stop_all(std::chrono::milliseconds(3000));
  for (auto& c : children_)
    if (c.pidfd >= 0) ::close(c.pidfd);
}

std::size_t Supervisor::spawn(const std::string& name, const std::vector<std::string>& argv,
                              const std::string& log_path) {
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(fmt::format("{}: cannot open log file {}: {}", name, log_path, std::strerror(errno)));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> args = argv;
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fd);
  if (rc != 0) throw Error(fmt::format("{}: cannot start {}: {}", name, argv.front(), std::strerror(rc)));
  Child c;
  c.name = name;
  c.pid = pid;
  c.log_path = log_path;
  c.running = true;
  c.pidfd = pidfd_of(pid);
  children_.push_back(c);
  return children_.size() - 1;
}

void Supervisor::reap(Child& c, int status) {
  c.running = false;
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::vector<std::size_t> Supervisor::poll() {
  std::vector<std::size_t> exited;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    auto& c = children_[i];
    if (!c.running) continue;
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      reap(c, status);
      exited.push_back(i);
    }
  }
  return exited;
}

bool Supervisor::wait_exit(const std::vector<std::size_t>& which, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  for (std::size_t i : which) {
    const Child& c = children_.at(i);
    if (c.running && c.pidfd >= 0) fds.push_back({c.pidfd, POLLIN, 0});
  }
  if (fds.empty()) return false;
  int rc;
  do {
    rc = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  } while (rc < 0 && errno == EINTR && timeout.count() == 0);
  return rc > 0;
}

bool Supervisor::wait_any(std::chrono::milliseconds timeout) {
  std::vector<std::size_t> all;
  bool without_pidfd = false;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    all.push_back(i);
    without_pidfd = without_pidfd || (children_[i].running && children_[i].pidfd < 0);
  }
  if (without_pidfd) {  // a kernel without pidfds: wait the time, poll() sees the exit
    std::this_thread::sleep_for(timeout);
    return false;
  }
  return wait_exit(all, timeout);
}

bool Supervisor::wait(std::size_t i, std::chrono::milliseconds timeout) {
  auto& c = children_.at(i);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (c.running) {
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      reap(c, status);
      break;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    if (c.pidfd < 0) return false;  // no pidfd (old kernel): cannot wait here
    wait_exit({i}, left);
  }
  return true;
}

void Supervisor::terminate(std::size_t i) {
  auto& c = children_.at(i);
  if (c.running) ::kill(c.pid, SIGTERM);
}

void Supervisor::stop_all(std::chrono::milliseconds grace) {
  for (std::size_t i = 0; i < children_.size(); ++i) terminate(i);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (!wait(i, std::max(left, std::chrono::milliseconds(0)))) {
      ::kill(children_[i].pid, SIGKILL);
      wait(i, std::chrono::milliseconds(2000));
    }
  }
}

bool Supervisor::any_running() const {
  for (const auto& c : children_)
    if (c.running) return true;
  return false;
}

std::string Supervisor::tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string l;
  while (std::getline(in, l)) {
    last.push_back(l);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& s : last) out += "    " + s + "\n";
  return out;
}

}  // namespace tadds::cli
