#include "sim/io/text_io.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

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

std::optional<std::string> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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

std::string temporary_path(const std::string& path) {
  return path + ".tmp";
}

namespace {

constexpr std::string_view kTmpSuffix = ".tmp";
constexpr int kLockAttempts = 100;  // 10 ms apart: about a second
constexpr std::chrono::milliseconds kLockRetry{10};

// True if `path` still names the file open on `fd` (it was neither removed nor renamed away).
bool names_open_file(int fd, const std::string& path) {
  struct stat open_st {
  }, named_st{};
  return ::fstat(fd, &open_st) == 0 && ::stat(path.c_str(), &named_st) == 0 &&
         open_st.st_dev == named_st.st_dev && open_st.st_ino == named_st.st_ino;
}

// `tmp` opened for writing, empty, under an exclusive flock. A lock held elsewhere is waited for
// briefly (a cleaner holds one for a moment); a name that no longer leads to the locked file
// (removed or committed meanwhile) is opened again.
std::FILE* open_locked(const std::string& tmp) {
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) throw std::runtime_error(tmp + ": cannot create (" + std::strerror(errno) + ")");
    const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    const int lock_errno = locked ? 0 : errno;
    // A file system without flock: written unlocked (the cleaner cannot lock it either, so it
    // leaves it alone).
    const bool unlockable = !locked && lock_errno != EWOULDBLOCK;
    if ((locked && names_open_file(fd, tmp)) || unlockable) {
      std::FILE* f = ::ftruncate(fd, 0) == 0 ? ::fdopen(fd, "wb") : nullptr;
      if (f) return f;
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error(tmp + ": cannot create (" + why + ")");
    }
    ::close(fd);
    if (locked && attempt < kLockAttempts) continue;  // the name moved on: open it again
    if (locked) throw std::runtime_error(tmp + ": removed or renamed while being opened");
    if (attempt >= kLockAttempts)
      throw std::runtime_error(tmp + ": another process is writing this output now");
    std::this_thread::sleep_for(kLockRetry);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temporary_path(path_)) {
  const std::filesystem::path p(path_);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  file_ = open_locked(tmp_);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::remove(tmp_.c_str());  // before the close: the lock keeps another writer off it
    std::fclose(file_);
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (!file_) throw std::logic_error(path_ + ": write after commit");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw std::runtime_error(tmp_ + ": write failed (" + std::strerror(errno) + ")");
}

void AtomicFile::commit() {
  if (!file_) return;
  const bool flushed = std::fflush(file_) == 0 && !std::ferror(file_);
  bool renamed = false;
  std::string why;
  if (flushed) {
    renamed = std::rename(tmp_.c_str(), path_.c_str()) == 0;
    if (!renamed) why = std::strerror(errno);
  }
  if (!renamed) std::remove(tmp_.c_str());  // while the lock still holds it
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed) throw std::runtime_error(tmp_ + ": write failed");
  if (!renamed) throw std::runtime_error(path_ + ": cannot rename from .tmp (" + why + ")");
  if (!closed) {
    std::remove(path_.c_str());  // its last bytes may be missing
    throw std::runtime_error(path_ + ": write failed on close");
  }
}

int remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> candidates;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > kTmpSuffix.size() && name.ends_with(kTmpSuffix) &&
        it->symlink_status(ec).type() == std::filesystem::file_type::regular)
      candidates.push_back(it->path());
  }
  int removed = 0;
  for (const auto& p : candidates) {
    const std::string path = p.string();
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) continue;
    // A live writer holds its lock until the rename; a killed one's lock went with it.
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0 && names_open_file(fd, path) &&
        ::unlink(path.c_str()) == 0)
      ++removed;
    ::close(fd);
  }
  return removed;
}

void prepare_output_dir(const std::string& dir) {
  std::filesystem::create_directories(dir);
  remove_stale_temporaries(dir);
}

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  write_file_atomically(to, read_whole_file(from).value_or(""));
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string markup_escaped(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      case '\n': o += "&#10;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace armtwin::sim::io
