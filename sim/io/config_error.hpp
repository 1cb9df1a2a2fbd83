// The one error type of every configuration file (scenarios, chip parameters, log formats, gates):
// what() reads "FILE:LINE:COL: key 'a.b': why", so a user can jump to the line.
#pragma once

#include <stdexcept>
#include <string>

namespace armtwin::sim::io {

class ConfigError : public std::runtime_error {
 public:
  // `key` may be empty (an error about the file or a table as a whole).
  ConfigError(const std::string& file, int line, int column, const std::string& key,
              const std::string& why);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
};

}  // namespace armtwin::sim::io
