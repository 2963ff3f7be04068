#pragma once
// Whole-file output that is never torn: the content goes to a temporary file in the same directory
// (same file system), is flushed to disk, and is renamed onto the final name. A failed write leaves
// no file under the final name (an older complete one stays), and the error names the file and
// the OS error.
#include <string>
#include <vector>

namespace tadds::core {

/// This process's executable (/proc/self/exe); throws tadds::Error with the OS error.
std::string executable_path();

/// The first existing file among `candidates` followed by <exe dir>/../<installed_relative> (so
/// an installation that was moved still finds its data); throws naming every place looked at and
/// `what` it is.
std::string find_data_file(const std::vector<std::string>& candidates, const std::string& installed_relative,
                           const std::string& what);

/// Writes `content` to `path` atomically; throws tadds::Error("PATH: cannot write WHAT: <OS error>").
void write_file_atomic(const std::string& path, const std::string& content, const std::string& what);

}  // namespace tadds::core
