#include "tadds/io/csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "tadds/core/error.hpp"

namespace tadds::io {
namespace {

void split(std::string_view row, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = row.find(',', start);
    std::string_view f = row.substr(start, comma == std::string_view::npos ? row.npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    out.push_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

bool skippable(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) throw Error(fmt::format("{}: cannot open for reading: {}", path, std::strerror(errno)));
  core::note_input(path);
  std::string header;
  errno = 0;
  while (std::getline(in_, header)) {
    ++line_no_;
    if (!skippable(header)) break;
    header.clear();
  }
  if (in_.bad())
    throw ReadError(fmt::format("{}:{}: read error: {}", path, line_no_ + 1, std::strerror(errno ? errno : EIO)));
  if (header.empty()) throw Error(fmt::format("{}: empty file, expected a header row", path));
  std::vector<std::string_view> names;
  split(header, names);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) throw Error(fmt::format("{}:{}: header column {} has no name", path, line_no_, i + 1));
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == names[i])
        throw Error(fmt::format("{}:{}: header names column '{}' twice", path, line_no_, names[i]));
    columns_.emplace_back(names[i]);
  }
}

bool CsvReader::has(std::string_view name) const {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

std::size_t CsvReader::index(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw Error(fmt::format("{}: missing column '{}' (the header has: {})", path_, name, fmt::join(columns_, ",")));
}

bool CsvReader::next() {
  if (torn_) return false;
  errno = 0;
  while (std::getline(in_, row_)) {
    ++line_no_;
    if (skippable(row_)) continue;
    if (in_.eof()) {  // no newline after it: a row cut off by its writer
      torn_ = true;
      warn(
          fmt::format("{}:{}: the last line has no line end (its writer stopped in the middle of the row?): "
                      "taken as the end of the data, that line not read (a complete file ends each line with "
                      "a newline)",
                      path_, line_no_));
      return false;
    }
    split(row_, fields_);
    if (fields_.size() != columns_.size())
      throw Error(
          fmt::format("{}:{}: {} fields, the header has {} columns", path_, line_no_, fields_.size(), columns_.size()));
    return true;
  }
  if (in_.bad())
    throw ReadError(fmt::format("{}:{}: read error: {}", path_, line_no_ + 1, std::strerror(errno ? errno : EIO)));
  return false;
}

std::string CsvReader::where(std::size_t col) const {
  return fmt::format("{}:{}: column '{}'", path_, line_no_, col < columns_.size() ? columns_[col] : "?");
}

std::string CsvReader::where() const {
  return fmt::format("{}:{}", path_, line_no_);
}

double CsvReader::get(std::size_t col) const {
  const std::string_view f = fields_.at(col);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    throw Error(fmt::format("{}: cannot read '{}' as a number", where(col), f));
  if (!std::isfinite(v)) throw Error(fmt::format("{}: value '{}' is not finite", where(col), f));
  return v;
}

double CsvReader::get(std::size_t col, const core::limits::Range& range) const {
  const double v = get(col);
  if (!range.contains(v))
    throw Error(
        fmt::format("{}: {} (not physically possible: core/limits.hpp)", where(col), core::limits::outside(v, range)));
  return v;
}

std::uint64_t CsvReader::get_uint(std::size_t col) const {
  const std::string_view f = fields_.at(col);
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    throw Error(fmt::format("{}: cannot read '{}' as an unsigned integer", where(col), f));
  return v;
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns,
                     const std::vector<std::string>& comment_lines)
    : file_(path, "CSV"), columns_(std::move(columns)) {
  buf_.reserve(32 * columns_.size());
  for (const auto& c : comment_lines) file_.write(fmt::format("# {}\n", c));
  file_.write(fmt::format("{}\n", fmt::join(columns_, ",")));
}

CsvWriter::~CsvWriter() = default;

void CsvWriter::row(const std::vector<double>& values) {
  row(values.data(), values.size());
}

void CsvWriter::row(const double* values, std::size_t n) {
  if (n != columns_.size()) throw Error(fmt::format("{}: row of {} values for {} columns", path(), n, columns_.size()));
  buf_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i) buf_.push_back(',');
    fmt::format_to(std::back_inserter(buf_), "{}", values[i]);  // shortest round-trip form
  }
  buf_.push_back('\n');
  file_.write(buf_);
}

void CsvWriter::close() {
  if (!file_.committed()) file_.commit();
}

CsvAppender::CsvAppender(const std::string& path, std::vector<std::string> columns,
                         const std::vector<std::string>& comment_lines)
    : path_(path), columns_(std::move(columns)) {
  const std::string header = fmt::format("{}", fmt::join(columns_, ","));
  {
    std::ifstream in(path);
    std::string line;
    while (in && std::getline(in, line)) {
      if (skippable(line)) continue;
      if (line != header)
        throw Error(
            fmt::format("{}: exists with another header (not a file of this kind and version: move it away or "
                        "write elsewhere)",
                        path));
      appended_ = true;
      break;
    }
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(fmt::format("{}: cannot open for appending: {}", path, std::strerror(errno)));
  if (appended_) drop_torn_tail();
  if (!appended_) {
    std::string head;
    for (const auto& c : comment_lines) head += "# " + c + "\n";
    write_all(head + header + "\n");
  }
}

void CsvAppender::drop_torn_tail() {
  // A row cut off by a killed writer has no line end; appending after it would glue the next row
  // onto it. Cut the file back to its last complete line.
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size <= 0) return;
  char last = '\n';
  if (::pread(fd_, &last, 1, size - 1) != 1 || last == '\n') return;
  off_t keep = size - 1;
  char block[4096];
  while (keep > 0) {
    const off_t from = std::max<off_t>(0, keep - static_cast<off_t>(sizeof block));
    const ssize_t n = ::pread(fd_, block, static_cast<std::size_t>(keep - from), from);
    if (n <= 0) break;
    const void* nl = ::memrchr(block, '\n', static_cast<std::size_t>(n));
    if (nl != nullptr) {
      keep = from + (static_cast<const char*>(nl) - block) + 1;
      break;
    }
    keep = from;
  }
  if (::ftruncate(fd_, keep) != 0)
    throw Error(fmt::format("{}: cannot cut off its torn last line: {}", path_, std::strerror(errno)));
  warn(
      fmt::format("{}: removed the torn last line ({} bytes without a line end) before appending", path_, size - keep));
  if (keep == 0) appended_ = false;  // not even the header was complete: start the file again
}

CsvAppender::~CsvAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvAppender::write_all(const std::string& text) {
  if (fd_ < 0) throw Error(fmt::format("{}: write after close", path_));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
}

void CsvAppender::row(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw Error(fmt::format("{}: row of {} values for {} columns", path_, values.size(), columns_.size()));
  buf_.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) buf_.push_back(',');
    fmt::format_to(std::back_inserter(buf_), "{}", values[i]);  // shortest round-trip form
  }
  buf_.push_back('\n');
  write_all(buf_);
}

void CsvAppender::close() {
  if (fd_ < 0) return;
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) throw Error(fmt::format("{}: close failed: {}", path_, std::strerror(errno)));
}

}  // namespace tadds::io
