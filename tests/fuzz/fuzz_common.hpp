#pragma once
// Helpers of the fuzz targets: the input as a file (the readers take a path) and the checks whose
// failure is a finding (an abort, which libFuzzer and the replay report with the input).

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tadds/core/error.hpp"

/// The fuzz target, one per fuzz_<name>.cpp: libFuzzer's entry point, and replay_main.cpp's.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace tadds::fuzz {

/// A finding that is not a crash: prints why and aborts, so the input is kept as a reproducer.
[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "fuzz: FINDING: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// Bad input is expected to throw tadds::Error naming the file (the library's promise for every
/// reader); a message without the path is a finding too.
inline void expect_names(const Error& e, const std::string& path) {
  const std::string msg = e.what();
  if (msg.find(path) == std::string::npos) fail("tadds::Error does not name the file " + path + ": " + msg);
}

/// The fuzz input written to a file of this process: $TMPDIR (or /tmp)/tadds-fuzz-<pid>-<tag><ext>,
/// rewritten for every input and removed at exit. With `unique`, each input gets a path of its own
/// (for a loader that remembers the paths it has loaded).
class InputFile {
 public:
  InputFile(const std::string& tag, const std::string& ext, bool unique = false) : unique_(unique), ext_(ext) {
    const char* tmp = std::getenv("TMPDIR");
    base_ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/tadds-fuzz-" + std::to_string(::getpid()) +
            "-" + tag;
  }
  ~InputFile() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Writes the input; returns the file's path.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    if (unique_ && !path_.empty()) ::unlink(path_.c_str());
    path_ = unique_ ? base_ + "-" + std::to_string(count_++) + ext_ : base_ + ext_;
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) fail("cannot create " + path_);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) fail("cannot write " + path_);
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    return path_;
  }

 private:
  bool unique_;
  std::string ext_, base_, path_;
  std::uint64_t count_ = 0;
};

}  // namespace tadds::fuzz
