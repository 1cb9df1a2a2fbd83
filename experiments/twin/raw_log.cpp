#include "experiments/twin/raw_log.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace armtwin::experiments::twin {

namespace {
void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_i64(uint8_t* p, int64_t v) {
  const auto u = static_cast<uint64_t>(v);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(u >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}
int64_t get_i64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return static_cast<int64_t>(v);
}
}  // namespace

RawLogWriter::RawLogWriter(std::string path, int64_t flush_interval_ns)
    : path_(std::move(path)), part_(path_ + ".part"), flush_interval_ns_(flush_interval_ns) {
  const auto parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_) throw std::runtime_error(part_ + ": cannot create: " + std::strerror(errno));
  uint8_t h[kRawFileHeaderBytes] = {};
  std::memcpy(h, kRawMagic, sizeof kRawMagic);
  put_u32(h + 8, kRawVersion);
  if (std::fwrite(h, 1, sizeof h, file_) != sizeof h || std::fflush(file_) != 0)
    throw std::runtime_error(part_ + ": write failed: " + std::strerror(errno));
}

RawLogWriter::~RawLogWriter() {
  if (!file_) return;
  try {
    close();
  } catch (...) {
    // The .part file stays: nothing received is thrown away.
  }
}

void RawLogWriter::append(const uint8_t* data, std::size_t n, int64_t rx_ns) {
  if (!file_) throw std::logic_error(path_ + ": append after close");
  if (n == 0) return;
  if (n > kRawMaxChunkBytes) {  // split: a reader refuses chunks above the limit
    append(data, kRawMaxChunkBytes, rx_ns);
    append(data + kRawMaxChunkBytes, n - kRawMaxChunkBytes, rx_ns);
    return;
  }
  uint8_t h[kRawChunkHeaderBytes];
  put_i64(h, rx_ns);
  put_u32(h + 8, static_cast<uint32_t>(n));
  if (std::fwrite(h, 1, sizeof h, file_) != sizeof h || std::fwrite(data, 1, n, file_) != n)
    throw std::runtime_error(part_ + ": write failed: " + std::strerror(errno));
  bytes_ += n;
  ++chunks_;
  if (rx_ns - last_flush_ns_ >= flush_interval_ns_) {
    std::fflush(file_);
    last_flush_ns_ = rx_ns;
  }
}

void RawLogWriter::close() {
  if (!file_) return;
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fflush(f) != 0 || std::fclose(f) != 0)
    throw std::runtime_error(part_ + ": write failed: " + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw std::runtime_error(part_ + ": cannot rename to " + path_ + ": " + ec.message());
}

RawLogReader::RawLogReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  uint8_t h[kRawFileHeaderBytes];
  if (std::fread(h, 1, sizeof h, file_) != sizeof h ||
      std::memcmp(h, kRawMagic, sizeof kRawMagic) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error(path + ": not an armtwin raw log (no ATWINRAW header)");
  }
  if (get_u32(h + 8) != kRawVersion) {
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error(path + ": raw log version " + std::to_string(get_u32(h + 8)) +
                             ", this armtwin reads version " + std::to_string(kRawVersion));
  }
  offset_ = sizeof h;
}

RawLogReader::~RawLogReader() {
  if (file_) std::fclose(file_);
}

bool RawLogReader::next(RawChunk& out) {
  uint8_t h[kRawChunkHeaderBytes];
  const std::size_t got = std::fread(h, 1, sizeof h, file_);
  if (got == 0) return false;
  if (got != sizeof h) {
    truncated_ = true;
    return false;
  }
  const uint32_t n = get_u32(h + 8);
  if (n == 0 || n > kRawMaxChunkBytes)
    throw std::runtime_error(path_ + ": byte offset " + std::to_string(offset_) +
                             ": chunk length " + std::to_string(n) + " outside 1.." +
                             std::to_string(kRawMaxChunkBytes));
  out.rx_ns = get_i64(h);
  // Receive times count from the session's start; a negative one would overflow the replay's and
  // the recording's time differences.
  if (out.rx_ns < 0)
    throw std::runtime_error(path_ + ": byte offset " + std::to_string(offset_) +
                             ": receive time " + std::to_string(out.rx_ns) + " ns is negative");
  out.bytes.resize(n);
  if (std::fread(out.bytes.data(), 1, n, file_) != n) {
    truncated_ = true;
    return false;
  }
  offset_ += sizeof h + n;
  return true;
}

bool RawLogReader::is_raw_log(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char m[sizeof kRawMagic];
  const bool ok =
      std::fread(m, 1, sizeof m, f) == sizeof m && std::memcmp(m, kRawMagic, sizeof kRawMagic) == 0;
  std::fclose(f);
  return ok;
}

}  // namespace armtwin::experiments::twin
