#pragma once
// DDS test isolation: a domain id this process holds alone (test_util.hpp) and topic names unique
// per test, so parallel ctest runs never cross.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "test_util.hpp"

namespace tadds::test {

inline std::string unique_topic(const std::string& base) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Only letters, digits, "_" and "/": Cyclone DDS rejects other characters (e.g. ".") in topic names.
  return base + "/" + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid());
}

inline std::string source_qos_file() {
  return std::string(TADDS_SOURCE_DIR) + "/qos/tadds_qos.xml";
}

}  // namespace tadds::test
