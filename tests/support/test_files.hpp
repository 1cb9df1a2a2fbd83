// Files for tests: a directory of the running test's own (ctest runs each test in its own
// process, in parallel, so tests never share a path), text written into it and read back.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace armtwin::test {

// <temp>/armtwin_<group>/<suite>.<test>, created; emptied first if `fresh`.
inline std::filesystem::path test_dir(const std::string& group, bool fresh = false) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto d = std::filesystem::temp_directory_path() / ("armtwin_" + group) /
                 (std::string(info->test_suite_name()) + "." + info->name());
  if (fresh) std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// <temp>/armtwin_<prefix><name>_<pid>, emptied and created: a directory of this process's own.
inline std::filesystem::path fresh_process_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("armtwin_" + prefix + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// `text` as file `name` of test_dir(group); returns its path.
inline std::string write_test_file(const std::string& group, const std::string& name,
                                   const std::string& text) {
  const std::string p = (test_dir(group) / name).string();
  std::ofstream(p) << text;
  return p;
}

// The whole file, "" if it cannot be read.
inline std::string read_test_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace armtwin::test
