#include "tadds/core/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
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

namespace {

struct FileId {
  dev_t dev;
  ino_t ino;
  std::string name;
};

std::mutex g_inputs_mutex;
std::vector<FileId> g_inputs;  // a handful per run: a vector is enough

}  // namespace

void note_input(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;  // pipes and devices have no inode to protect
  const std::lock_guard<std::mutex> lock(g_inputs_mutex);
  for (const FileId& f : g_inputs)
    if (f.dev == st.st_dev && f.ino == st.st_ino) return;
  g_inputs.push_back({st.st_dev, st.st_ino, path});
}

void refuse_input_as_output(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // does not exist yet: cannot be an input
  const std::lock_guard<std::mutex> lock(g_inputs_mutex);
  for (const FileId& f : g_inputs)
    if (f.dev == st.st_dev && f.ino == st.st_ino)
      throw Error(path + ": refusing to write " + what + " over an input of this run (" + f.name +
                  " is the same file): choose another output name");
}

namespace {

/// Removes `<name>.tmp.<pid>` files next to `path` whose process is gone (killed while writing).
void remove_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(it->path(), ec);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::string path, std::string what, ReplaceInput replace)
    : path_(std::move(path)),
      what_(std::move(what)),
      tmp_(path_ + ".tmp." + std::to_string(::getpid())),
      replace_(replace) {
  if (replace_ == ReplaceInput::kRefused) refuse_input_as_output(path_, what_);
  remove_stale_temporaries(path_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    throw Error(path_ + ": cannot write " + what_ + " (create " + tmp_ + "): " + std::strerror(err));
  }
  buf_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::fail(const char* step, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw Error(path_ + ": cannot write " + what_ + " (" + step + "): " + std::strerror(err));
}

void AtomicFile::flush() {
  std::size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write", n == 0 ? EIO : errno);
    done += static_cast<std::size_t>(n);
  }
  buf_.clear();
}

void AtomicFile::write(std::string_view data) {
  if (fd_ < 0) throw Error(path_ + ": write after the file was " + (committed_ ? "committed" : "abandoned"));
  buf_.append(data);
  if (buf_.size() >= kBufferBytes) flush();
}

void AtomicFile::commit() {
  if (fd_ < 0) throw Error(path_ + ": commit after the file was " + (committed_ ? "committed" : "abandoned"));
  flush();
  try {
    // again: an input may have been opened after this output was started
    if (replace_ == ReplaceInput::kRefused) refuse_input_as_output(path_, what_);
  } catch (const Error&) {
    ::close(fd_);
    fd_ = -1;
    ::unlink(tmp_.c_str());
    throw;
  }
  if (::fsync(fd_) != 0) fail("fsync", errno);
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) fail("close", errno);
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename", errno);
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& content, const std::string& what,
                       ReplaceInput replace) {
  AtomicFile f(path, what, replace);
  f.write(content);
  f.commit();
}

}  // namespace tadds::core
