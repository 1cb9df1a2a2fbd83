#include "sim/io/config_error.hpp"

namespace armtwin::sim::io {
namespace {

std::string format(const std::string& file, int line, int column, const std::string& key,
                   const std::string& why) {
  std::string s = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  return s + why;
}

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, int column, const std::string& key,
                         const std::string& why)
    : std::runtime_error(format(file, line, column, key, why)),
      file_(file),
      line_(line),
      column_(column),
      key_(key) {}

}  // namespace armtwin::sim::io
