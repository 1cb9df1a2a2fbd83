// Files for the fuzz checks: the readers under test take a path, so each input is written to a
// scratch file first (one directory per process: fuzz jobs and test processes never share one),
// and the corpus replays read every committed input back.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace armtwin::test {

// <temp>/armtwin_fuzz_<pid>/<name>, in /dev/shm where there is one: on a disk, creating and
// renaming files makes a fuzz input some 40 times slower. The pid is written with ten digits, so
// the path, and every message naming it, has the same length in every process: a bounded run
// with a fixed seed then takes the same path through the readers each time.
// Removed when the process ends normally.
inline std::string fuzz_scratch_path(const std::string& name) {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::error_code ec;
      const std::filesystem::path temp = std::filesystem::is_directory("/dev/shm", ec)
                                             ? std::filesystem::path("/dev/shm")
                                             : std::filesystem::temp_directory_path();
      char pid[16];
      std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(::getpid()));
      path = temp / (std::string("armtwin_fuzz_") + pid);
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return (dir.path / name).string();
}

// Replaces the file's contents with the bytes.
inline void write_scratch(const std::string& path, const void* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::logic_error(path + ": cannot create the scratch file");
  // An empty input may come with a null pointer, which fwrite must not be given.
  const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !ok) throw std::logic_error(path + ": cannot write the scratch file");
}

// The lowest free file descriptor: a reader that leaks one leaves it higher after an input.
inline int lowest_free_fd() {
  const int fd = ::open("/dev/null", O_RDONLY);
  if (fd >= 0) ::close(fd);
  return fd;
}

// Every regular file of a corpus directory, sorted by name: (name, bytes).
inline std::vector<std::pair<std::string, std::vector<uint8_t>>> corpus_files(
    const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    out.emplace_back(
        e.path().filename().string(),
        std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace armtwin::test
