#include "scripts.hpp"

#include "tadds/core/files.hpp"

#ifndef TADDS_SOURCE_SCRIPTS_DIR
#error "TADDS_SOURCE_SCRIPTS_DIR must be defined by the build"
#endif

namespace tadds::cli {

std::string plot_script(const std::string& name) {
  return core::find_data_file({std::string(TADDS_SOURCE_SCRIPTS_DIR) + "/" + name}, "share/tadds/scripts/" + name,
                              "plot script " + name);
}

}  // namespace tadds::cli
