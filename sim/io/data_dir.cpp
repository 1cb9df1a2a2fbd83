#include "sim/io/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace armtwin::sim::io {

namespace fs = std::filesystem;

std::string find_data_dir(const char* env_value, const std::string& exe_path,
                          const std::string& source_dir) {
  if (env_value != nullptr && *env_value != '\0') return env_value;
  if (!exe_path.empty()) {
    std::error_code ec;
    const fs::path installed = fs::path(exe_path).parent_path() / ARMTWIN_INSTALL_BIN_TO_DATA;
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return source_dir;
}

std::string data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return find_data_dir(std::getenv("ARMTWIN_DATA_DIR"), ec ? std::string() : exe.string(),
                       ARMTWIN_SOURCE_DIR);
}

std::string data_path(std::string_view relative) {
  return (fs::path(data_dir()) / relative).string();
}

std::string broad_dir() {
  const std::string dir = data_dir();
  if (dir == ARMTWIN_SOURCE_DIR) return std::string(ARMTWIN_BINARY_DIR) + "/data/broad";
  return dir + "/data/broad";
}

std::string source_dir() {
  return ARMTWIN_SOURCE_DIR;
}

bool path_exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

}  // namespace armtwin::sim::io
