#pragma once
// Minimal, strict CSV for numeric tables with a header row whose column names carry their unit
// (t_s, dtheta_x_rad, vn_mps, ...). Every parse error names the file, the line and the column.
// Lines that are empty or start with '#' are skipped (comments, e.g. provenance).
// Every tadds writer ends each row with a newline, so a last line without one is a row a writer
// was cut off in (killed, disk full): the reader takes it as the end of the data, with a warning
// (tadds::warn) naming the file and line, rather than read a number cut short.
// An OS read error is a tadds::ReadError (fatal: reading again fails again).

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tadds/core/files.hpp"
#include "tadds/core/limits.hpp"

namespace tadds::io {

class CsvReader {
 public:
  /// Opens `path` and reads its header row; throws tadds::Error naming the file on failure.
  explicit CsvReader(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  /// 1-based line number of the current row (the header before the first next()).
  std::size_t line() const { return line_no_; }

  bool has(std::string_view name) const;
  /// Index of column `name`; throws naming the file and listing the columns it has.
  std::size_t index(std::string_view name) const;

  /// Advances to the next data row; false at the end. Throws on a wrong field count.
  bool next();
  /// The data ended at a torn last line (one without a line end), which was not read.
  bool torn() const { return torn_; }

  /// Field `col` of the current row as a finite double; throws naming file, line and column.
  double get(std::size_t col) const;
  /// Same, and inside `range` (core/limits.hpp); throws naming file, line, column and the range.
  double get(std::size_t col, const core::limits::Range& range) const;
  /// Field `col` as an unsigned integer; throws naming file, line and column.
  std::uint64_t get_uint(std::size_t col) const;

  /// "file:line: column 'name': " prefix for error messages about the current row.
  std::string where(std::size_t col) const;
  std::string where() const;

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  std::string row_;
  std::vector<std::string_view> fields_;
  std::size_t line_no_ = 0;
  bool torn_ = false;
};

/// Writes a header row and rows of numbers, each printed in its shortest exact (round-trip) form.
/// The file appears under its name only when close() succeeds (core::AtomicFile): a run that fails
/// or is killed leaves no file (or the previous complete one) there. A path that is one of this
/// process's inputs is refused.
class CsvWriter {
 public:
  /// Starts `path`; throws tadds::Error naming the file on failure.
  CsvWriter(const std::string& path, std::vector<std::string> columns,
            const std::vector<std::string>& comment_lines = {});
  /// Without close(): the partial output is removed.
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one row; `values.size()` must equal the column count.
  void row(const std::vector<double>& values);
  /// Same, without allocating: `n` values.
  void row(const double* values, std::size_t n);
  /// Completes the file and puts it in place; throws naming the file and the OS error.
  void close();

  const std::string& path() const { return file_.path(); }
  std::size_t column_count() const { return columns_.size(); }

 private:
  core::AtomicFile file_;
  std::vector<std::string> columns_;
  std::string buf_;
};

/// A CSV file that grows while it is written (live alignment, recording): each row goes to the
/// file in one write(2) on an O_APPEND descriptor, so a process killed at any instant leaves only
/// complete rows, and a reader sees every row as soon as it is written. An existing file with the
/// same header is appended to (a restarted writer continues its file); one with another header is
/// an error naming the file.
class CsvAppender {
 public:
  CsvAppender(const std::string& path, std::vector<std::string> columns,
              const std::vector<std::string>& comment_lines = {});
  ~CsvAppender();
  CsvAppender(const CsvAppender&) = delete;
  CsvAppender& operator=(const CsvAppender&) = delete;
  /// Appends one row; throws naming the file and the OS error if the write fails.
  void row(const std::vector<double>& values);
  void close();
  bool appended() const { return appended_; }  ///< the file existed and is continued
  const std::string& path() const { return path_; }

 private:
  void write_all(const std::string& text);
  void drop_torn_tail();
  std::string path_;
  std::vector<std::string> columns_;
  int fd_ = -1;
  bool appended_ = false;
  std::string buf_;
};

}  // namespace tadds::io
