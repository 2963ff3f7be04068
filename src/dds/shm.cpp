#include "tadds/dds/shm.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <vector>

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

/// True if `path` exists and is older than `min_age`.
bool old_enough(const std::string& path, std::chrono::seconds min_age) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && std::time(nullptr) - st.st_mtime >= min_age.count();
}

/// The files under `dir` that some process has mapped, from /proc/PID/maps. Returns false if the
/// maps of a process could not be read (another user's, without the right to look): then nothing
/// can be called unused.
bool mapped_files(const std::string& dir, bool ignore_unreadable, std::set<std::string>& out) {
  namespace fs = std::filesystem;
  const std::string prefix = fs::weakly_canonical(dir).string() + "/";
  std::error_code ec;
  bool complete = true;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string pid = it->path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(it->path() / "maps");
    if (!maps) {
      if (!ignore_unreadable && fs::exists(it->path())) complete = false;  // one gone meanwhile maps nothing
      continue;
    }
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(prefix);
      if (at == std::string::npos) continue;
      std::string file = line.substr(at);
      if (const auto del = file.find(" (deleted)"); del != std::string::npos) file.resize(del);
      out.insert(file);
    }
  }
  return complete && !ec;
}

}  // namespace

ShmCleanup clean_stale_shared_memory(std::chrono::seconds min_age, const std::string& dir,
                                     bool ignore_unreadable_processes) {
  namespace fs = std::filesystem;
  // The names Fast DDS 2.9 uses (as fastdds shm clean matches them).
  static const std::regex segment_lock("^fastrtps_[0-9a-z]{16}_el$");
  static const std::regex port_lock("^fastrtps_port[0-9]{1,5}_el$");
  ShmCleanup done;
  std::error_code ec;
  // A port is also the name its senders find it by: a live process that wrote to a killed
  // listener's port keeps it mapped, and a new listener with the same port number must open that
  // same file (Fast DDS resets a zombie port in place). Removed while mapped, the new listener
  // gets a new file and the live senders write into the old one: they never reach it. So a port
  // goes only when no process maps it (and not at all if some process's maps cannot be read).
  std::set<std::string> mapped;
  std::optional<bool> maps_complete;
  const auto is_mapped = [&](const fs::path& p) {
    if (!maps_complete) maps_complete = mapped_files(dir, ignore_unreadable_processes, mapped);
    return !*maps_complete || mapped.count(fs::weakly_canonical(p).string()) != 0;
  };
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool is_segment = std::regex_match(name, segment_lock), is_port = std::regex_match(name, port_lock);
    if (!is_segment && !is_port) continue;
    const std::string lock = it->path().string();
    if (!stale(lock, min_age)) continue;
    const std::string base = name.substr(0, name.size() - 3);
    const fs::path mutex = fs::path(dir) / ("sem." + base + "_mutex");
    if (is_port && (is_mapped(fs::path(dir) / base) || is_mapped(mutex))) continue;
    std::error_code rm;
    fs::remove(fs::path(dir) / base, rm);
    if (is_port) fs::remove(mutex, rm);
    fs::remove(lock, rm);
    ++(is_port ? done.ports : done.segments);
  }

  // A port whose lock file is gone (its listener closed it, or was killed between removing the
  // lock and the port) is removed once no process has it mapped: Fast DDS 2.9 leaves these behind.
  static const std::regex port_file("^fastrtps_port[0-9]{1,5}$");
  static const std::regex port_mutex("^sem\\.fastrtps_port[0-9]{1,5}_mutex$");
  std::vector<fs::path> orphans;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string base;
    if (std::regex_match(name, port_file))
      base = name;
    else if (std::regex_match(name, port_mutex))
      base = name.substr(4, name.size() - 4 - 6);  // "sem." ... "_mutex"
    else
      continue;
    if (fs::exists(fs::path(dir) / (base + "_el"))) continue;        // the lock decides (above)
    if (base != name && fs::exists(fs::path(dir) / base)) continue;  // the port's own pass takes it
    if (old_enough(it->path().string(), min_age)) orphans.push_back(it->path());
  }
  for (const fs::path& p : orphans) {
    if (is_mapped(p)) continue;
    std::error_code rm;
    const std::string name = p.filename().string();
    if (name.rfind("sem.", 0) != 0) {
      const fs::path mutex = p.parent_path() / ("sem." + name + "_mutex");
      if (is_mapped(mutex)) continue;
      fs::remove(mutex, rm);
    }
    if (fs::remove(p, rm)) ++done.orphan_ports;
  }

  // Data sharing (the zero-copy profiles): one segment per writer and reader, named by its GUID,
  // with no lock file; after a kill it stays. It goes once no process maps it.
  static const std::regex data_sharing("^fast_datasharing_[0-9a-f.]+_[0-9a-f.]+$");
  std::vector<fs::path> shared;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (std::regex_match(it->path().filename().string(), data_sharing) && old_enough(it->path().string(), min_age))
      shared.push_back(it->path());
  }
  for (const fs::path& p : shared) {
    if (is_mapped(p)) continue;
    std::error_code rm;
    if (fs::remove(p, rm)) ++done.data_sharing;
  }
  return done;
}

}  // namespace tadds::dds
