#pragma once
// The Python scripts the CLI runs (scripts/*.py: plots), found in the source tree of this build
// or installed in <prefix>/share/tadds/scripts (beside the executable's ../share).
#include <string>

namespace tadds::cli {

/// The path of scripts/<name>; throws tadds::Error naming the places looked at.
std::string plot_script(const std::string& name);

}  // namespace tadds::cli
