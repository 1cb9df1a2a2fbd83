// Small file helpers every stage shares: line reading and CSV splitting for the text streams, and
// writing through a temporary file and a rename, so an earlier output is never half-overwritten
// (every writer of the project goes through AtomicFile).
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace armtwin::sim::io {

// Reads one line without its "\n" / "\r\n"; false at end of file with nothing read.
bool read_line(std::FILE* f, std::string& line);

// The bytes of file `path`; std::nullopt if it cannot be opened.
std::optional<std::string> read_whole_file(const std::string& path);

// Splits a CSV line at commas (no quoting: our streams never quote). Views point into `line`.
void split_csv(std::string_view line, std::vector<std::string_view>& cells);
std::vector<std::string> split_csv(std::string_view line);

// The temporary name a file is written under until it is complete: "<path>.tmp".
std::string temporary_path(const std::string& path);

// A file written as temporary_path(path) and renamed to `path` by commit(); destroyed without
// commit, it removes the temporary file. Binary, streamed through get() or write(); the bytes
// may also come from another process writing tmp_path() (a video encoder on a pipe). The writer
// holds an exclusive flock on the temporary file until it is renamed, which tells a live
// writer's temporary from a killed one's (remove_stale_temporaries). Errors throw
// std::runtime_error naming the file; a temporary file another live writer holds for more than
// about a second is such an error (two writers of one output at once).
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  const std::string& path() const { return path_; }
  const std::string& tmp_path() const { return tmp_; }
  void write(std::string_view bytes);
  void commit();  // flush, rename over `path` (one step: readers see the old file or the new)

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
};

// Removes the temporary files ("*.tmp") directly in `dir` that no live writer holds: the
// leftovers of a writer that was killed. Returns how many; a missing `dir` removes none.
int remove_stale_temporaries(const std::string& dir);

// An output directory ready to be written: created with its parents, a killed run's temporary
// files removed from it.
void prepare_output_dir(const std::string& dir);

// The whole of `text` into `path`, atomically; creates the parent directories.
void write_file_atomically(const std::string& path, std::string_view text);

// The bytes of file `from` into `to`, atomically (a scenario beside a run's outputs). A `from`
// that cannot be read gives an empty file: a scenario parsed from text has no file behind it.
void copy_file_atomically(const std::string& from, const std::string& to);

// `s` quoted for a POSIX shell (popen, std::system): '...' with each ' written '\''.
std::string shell_quote(const std::string& s);

// `s` for HTML or XML text and attribute values: & < > " ' and the newline as entities.
std::string markup_escaped(std::string_view s);

}  // namespace armtwin::sim::io
