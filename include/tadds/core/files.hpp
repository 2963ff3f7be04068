#pragma once
// Whole-file output that is never torn: the content goes to a temporary file in the same directory
// (same file system), is flushed to disk, and is renamed onto the final name. A failed write leaves
// no file under the final name (an older complete one stays), and the error names the file and
// the OS error.
#include <string>
#include <string_view>
#include <vector>

namespace tadds::core {

/// This process's executable (/proc/self/exe); throws tadds::Error with the OS error.
std::string executable_path();

/// The first existing file among `candidates` followed by <exe dir>/../<installed_relative> (so
/// an installation that was moved still finds its data); throws naming every place looked at and
/// `what` it is.
std::string find_data_file(const std::vector<std::string>& candidates, const std::string& installed_relative,
                           const std::string& what);

/// Records `path` as an input of this process (by device and inode), so that an output opened
/// later onto the same file is refused instead of destroying it. Readers of data files call it.
void note_input(const std::string& path);
/// Throws tadds::Error if `path` is the same file as a noted input (naming both names).
void refuse_input_as_output(const std::string& path, const std::string& what);

/// Whether an atomic output may replace a file this process read before (a calibration file
/// updated in place after a warm start from it: read whole first, so nothing is lost).
enum class ReplaceInput { kRefused, kAllowed };

/// A whole-file output written to `<path>.tmp.<pid>` and renamed onto `path` by commit(). Without
/// commit() (an error, an exception) the temporary is removed and `path` is left as it was; a
/// process killed meanwhile leaves only the temporary. Writes are buffered; every OS error is
/// thrown as tadds::Error("PATH: cannot write WHAT (step): <OS error text>").
class AtomicFile {
 public:
  AtomicFile(std::string path, std::string what, ReplaceInput replace = ReplaceInput::kRefused);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);
  /// Flushes, fsyncs, closes and renames into place; throws on any failure (then nothing is left).
  void commit();
  bool committed() const { return committed_; }
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }

 private:
  static constexpr std::size_t kBufferBytes = 1 << 16;
  void flush();
  [[noreturn]] void fail(const char* step, int err);
  std::string path_, what_, tmp_;
  ReplaceInput replace_;
  int fd_ = -1;
  bool committed_ = false;
  std::string buf_;
};

/// Writes `content` to `path` atomically (AtomicFile).
void write_file_atomic(const std::string& path, const std::string& content, const std::string& what,
                       ReplaceInput replace = ReplaceInput::kRefused);

}  // namespace tadds::core
