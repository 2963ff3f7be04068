// tadds_core keeps its headers inline where the compiler should see the math (rotations);
// this translation unit anchors the library and checks the headers compile on their own.
#include "tadds/core/conventions.hpp"
#include "tadds/core/earth.hpp"
#include "tadds/core/error.hpp"
#include "tadds/core/rotations.hpp"
#include "tadds/core/types.hpp"
#include "tadds/core/units.hpp"

#include <atomic>
#include <cstdio>

namespace tadds {
namespace {
void to_stderr(const std::string& message) {
  std::fprintf(stderr, "tadds: warning: %s\n", message.c_str());
}
std::atomic<WarningHandler> g_warning_handler{&to_stderr};
}  // namespace

void set_warning_handler(WarningHandler h) {
  g_warning_handler.store(h != nullptr ? h : &to_stderr);
}

void warn(const std::string& message) {
  g_warning_handler.load()(message);
}

}  // namespace tadds
