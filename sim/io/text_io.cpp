#include "sim/io/text_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace armtwin::sim::io {

bool read_line(std::FILE* f, std::string& line) {
  line.clear();
  char buf[4096];
  bool any = false;
  while (std::fgets(buf, sizeof buf, f)) {
    any = true;
    line.append(buf);
    if (!line.empty() && line.back() == '\n') break;
  }
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return any;
}

void split_csv(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  size_t b = 0;
  for (;;) {
    const size_t e = line.find(',', b);
    cells.push_back(line.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) return;
    b = e + 1;
  }
}

std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string_view> views;
  split_csv(line, views);
  return std::vector<std::string>(views.begin(), views.end());
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  const std::filesystem::path p(path_);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) throw std::runtime_error(tmp_ + ": cannot create (" + std::strerror(errno) + ")");
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(tmp_ + ": write failed");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": cannot rename from .tmp (" + why + ")");
  }
}

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size())
    throw std::runtime_error(path + ".tmp: write failed");
  f.commit();
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  std::ifstream src(from, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  write_file_atomically(to, text);
}

}  // namespace armtwin::sim::io
