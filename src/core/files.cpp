#include "tadds/core/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "tadds/core/error.hpp"

namespace tadds::core {

std::string executable_path() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this process's executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string find_data_file(const std::vector<std::string>& candidates, const std::string& installed_relative,
                           const std::string& what) {
  std::vector<std::string> all = candidates;
  try {
    all.push_back((std::filesystem::path(executable_path()).parent_path().parent_path() / installed_relative).string());
  } catch (const Error&) {
  }
  std::error_code ec;
  for (const std::string& c : all)
    if (!c.empty() && std::filesystem::is_regular_file(c, ec)) return c;
  std::string list;
  for (const std::string& c : all) list += (list.empty() ? "" : ", ") + c;
  throw Error("no " + what + ": none of " + list + " exists");
}

void write_file_atomic(const std::string& path, const std::string& content, const std::string& what) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const auto fail = [&](const char* step) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw Error(path + ": cannot write " + what + " (" + step + "): " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw Error(path + ": cannot write " + what + " (create " + tmp + "): " + std::strerror(err));
  }
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0) fail("close");
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
}

}  // namespace tadds::core
