// An LD_PRELOAD library for tests: read(2) on the file whose path ends in $TADDS_FAULT_EIO_PATH
// fails with EIO once $TADDS_FAULT_EIO_AFTER bytes of it have been read, as a disk with a bad
// sector does. Every other read passes through.
#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using read_fn = ssize_t (*)(int, void*, size_t);

bool is_target(int fd) {
  const char* want = getenv("TADDS_FAULT_EIO_PATH");
  if (want == nullptr || *want == '\0') return false;
  char link[64], path[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  const std::size_t lw = std::strlen(want), lp = static_cast<std::size_t>(n);
  return lp >= lw && std::strcmp(path + lp - lw, want) == 0;
}

}  // namespace

extern "C" ssize_t read(int fd, void* buf, std::size_t count) {
  static const auto real = reinterpret_cast<read_fn>(dlsym(RTLD_NEXT, "read"));
  if (is_target(fd)) {
    const char* after = getenv("TADDS_FAULT_EIO_AFTER");
    const off_t limit = after ? static_cast<off_t>(std::atoll(after)) : 0;
    const off_t at = lseek(fd, 0, SEEK_CUR);
    if (at >= limit) {
      errno = EIO;
      return -1;
    }
    if (static_cast<off_t>(count) > limit - at) count = static_cast<std::size_t>(limit - at);
  }
  return real(fd, buf, count);
}
