#include "tadds/latency/process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tadds/core/error.hpp"

namespace tadds::latency {
namespace {

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exited with status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("terminated by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("ended with wait status {}", status);
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, std::chrono::milliseconds ready_timeout) {
  if (argv.empty()) throw Error("ChildProcess: empty command");
  argv.emplace_back("--ready-fd");
  argv.emplace_back("3");
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);

  shm_before_ = fastdds_shm_files();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(fmt::format("pipe2: {}", std::strerror(errno)));
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("fork: {}", std::strerror(e)));
  }
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until execv.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    if (fds[1] == 3) {
      ::fcntl(3, F_SETFD, 0);            // already fd 3 (descriptor 0 was closed): dup2 would not clear CLOEXEC
    } else if (::dup2(fds[1], 3) < 0) {  // dup2 clears FD_CLOEXEC on fd 3
      ::_exit(127);
    }
    ::close_range(4, ~0U, 0);  // no DDS socket or other descriptor of ours leaks
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  ::close(fds[1]);

  // Wait for "READY ..." (or the child's death, or the timeout).
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + ready_timeout;
  std::string failure;
  while (true) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      failure = fmt::format("no READY within {} ms", ready_timeout.count());
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 100)));
    if (rc > 0) {
      char buf[512];
      const ssize_t n = ::read(fds[0], buf, sizeof(buf));
      if (n > 0) {
        got.append(buf, static_cast<std::size_t>(n));
        const auto nl = got.find('\n');
        if (nl != std::string::npos) {
          const std::string line = got.substr(0, nl);
          if (line.rfind("READY", 0) == 0) {
            ready_ = line.size() > 6 ? line.substr(6) : std::string();
            break;
          }
          failure = fmt::format("unexpected line on the ready pipe: '{}'", line);
          break;
        }
      } else if (n == 0) {
        failure = "closed the ready pipe without READY";
        break;
      }
    }
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped_ = true;
      ended_ = describe_status(status);
      failure = ended_;
      break;
    }
  }
  ::close(fds[0]);
  if (!failure.empty()) {
    const std::string how = stop(std::chrono::milliseconds(2000));
    throw Error(fmt::format("echo peer '{}' (pid {}) failed to start: {}{}", argv[0], pid_, failure,
                            how == failure ? std::string() : " (" + how + ")"));
  }
}

ChildProcess::~ChildProcess() {
  stop();
}

std::string ChildProcess::ready_value(const std::string& k) const {
  std::istringstream in(ready_);
  std::string word;
  while (in >> word)
    if (word.rfind(k + "=", 0) == 0) return word.substr(k.size() + 1);
  return {};
}

std::string ChildProcess::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0 || reaped_) return ended_;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped_ = true;
      ended_ = describe_status(status);
      return ended_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status, 0);
  reaped_ = true;
  killed_ = true;
  ended_ = fmt::format("killed (SIGKILL) after {} ms without exiting on SIGTERM; {}", grace.count(),
                       clean_fastdds_shm(shm_before_));
  return ended_;
}

std::set<std::string> fastdds_shm_files(const std::string& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fastrtps_", 0) == 0 || n.rfind("sem.fastrtps_", 0) == 0 || n.rfind("fast_datasharing_", 0) == 0)
      out.insert(n);
  }
  return out;
}

std::set<std::string> shm_files_in_use(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string prefix = dir + "/";
  std::set<std::string> used;
  auto note = [&](const std::string& path) {
    if (path.rfind(prefix, 0) != 0) return;
    std::string name = path.substr(prefix.size());
    if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);  // " (deleted)"
    used.insert(name);
  };
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(proc.path() / "maps");
    std::string line;
    while (std::getline(maps, line)) {
      const auto slash = line.find('/');
      if (slash != std::string::npos) note(line.substr(slash));
    }
    std::error_code ec2;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", ec2)) {
      std::error_code ec3;
      const auto target = fs::read_symlink(fd.path(), ec3);
      if (!ec3) note(target.string());
    }
  }
  return used;
}

std::string clean_fastdds_shm(const std::set<std::string>& before, const std::string& dir) {
  const int rc = std::system("fastdds shm clean >/dev/null 2>&1");
  std::string out = rc == 0 ? "'fastdds shm clean' ran" : fmt::format("'fastdds shm clean' failed (status {})", rc);
  const auto used = shm_files_in_use(dir);
  std::size_t removed = 0, kept = 0;
  for (const auto& name : fastdds_shm_files(dir)) {
    if (before.count(name) != 0) continue;  // not ours: it was there before the child started
    if (used.count(name) != 0) {
      ++kept;
      continue;
    }
    std::error_code ec;
    if (std::filesystem::remove(std::filesystem::path(dir) / name, ec)) ++removed;
  }
  return out + fmt::format(", then removed {} file(s) the killed process left in {} ({} new file(s) still in use kept)",
                           removed, dir, kept);
}

void signal_ready(int fd, const std::string& info) {
  const std::string line = "READY " + info + "\n";
  if (::write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
    throw Error(fmt::format("cannot write READY to descriptor {}: {}", fd, std::strerror(errno)));
  ::close(fd);
}

}  // namespace tadds::latency
