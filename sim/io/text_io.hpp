// Small file helpers every stage shares: line reading and CSV splitting for the text streams, and
// writing through a temporary file and a rename, so an earlier output is never half-overwritten.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace armtwin::sim::io {

// Reads one line without its "\n" / "\r\n"; false at end of file with nothing read.
bool read_line(std::FILE* f, std::string& line);

// Splits a CSV line at commas (no quoting: our streams never quote). Views point into `line`.
void split_csv(std::string_view line, std::vector<std::string_view>& cells);
std::vector<std::string> split_csv(std::string_view line);

// A file written as "<path>.tmp" and renamed to `path` by commit(); destroyed without commit, it
// removes the temporary file. Errors throw std::runtime_error naming the file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
};

// The whole of `text` into `path`, atomically; creates the parent directories.
void write_file_atomically(const std::string& path, std::string_view text);

// The bytes of file `from` into `to`, atomically (a scenario beside a run's outputs). A `from`
// that cannot be read gives an empty file: a scenario parsed from text has no file behind it.
void copy_file_atomically(const std::string& from, const std::string& to);

}  // namespace armtwin::sim::io
