#pragma once
// Whole-file output that is never torn: the content goes to a temporary file in the same directory
// (same file system), is flushed to disk, and is renamed onto the final name. A failed write leaves
// no file under the final name (an older complete one stays), and the error names the file and
// the OS error.
#include <string>

namespace tadds::core {

/// Writes `content` to `path` atomically; throws tadds::Error("PATH: cannot write WHAT: <OS error>").
void write_file_atomic(const std::string& path, const std::string& content, const std::string& what);

}  // namespace tadds::core
