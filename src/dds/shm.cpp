#include "tadds/dds/shm.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <regex>

namespace tadds::dds {
namespace {

/// True if nobody holds the lock file `path` and it is older than `min_age`.
bool stale(const std::string& path, std::chrono::seconds min_age) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (std::time(nullptr) - st.st_mtime < min_age.count()) return false;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // released by close()
  ::close(fd);
  return free;
}

}  // namespace

ShmCleanup clean_stale_shared_memory(std::chrono::seconds min_age, const std::string& dir) {
  namespace fs = std::filesystem;
  // The names Fast DDS 2.9 uses (as fastdds shm clean matches them).
  static const std::regex segment_lock("^fastrtps_[0-9a-z]{16}_el$");
  static const std::regex port_lock("^fastrtps_port[0-9]{1,5}_el$");
  ShmCleanup done;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool is_segment = std::regex_match(name, segment_lock), is_port = std::regex_match(name, port_lock);
    if (!is_segment && !is_port) continue;
    const std::string lock = it->path().string();
    if (!stale(lock, min_age)) continue;
    const std::string base = name.substr(0, name.size() - 3);
    std::error_code rm;
    fs::remove(fs::path(dir) / base, rm);
    if (is_port) fs::remove(fs::path(dir) / ("sem." + base + "_mutex"), rm);
    fs::remove(lock, rm);
    ++(is_port ? done.ports : done.segments);
  }
  return done;
}

}  // namespace tadds::dds
