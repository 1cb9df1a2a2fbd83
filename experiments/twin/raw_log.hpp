// Every byte the twin receives, as it arrived: the raw log (".atwr"). Replaying it through the
// ingest gives the same frames, counters and outputs, byte for byte, as the live session did.
//
// Layout (little-endian): 8-byte magic "ATWINRAW", u32 version (1), u32 reserved (0), then chunks
// of  i64 rx_ns (host receive time since the session's start [ns]), u32 n, n bytes.
//
// The writer streams into "<path>.part", flushes at least every flush_interval_ns of receive time,
// and renames it to <path> on close(): a session killed half-way leaves a readable .part file with
// everything up to its last flush, and never a half-overwritten earlier log.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

inline constexpr char kRawMagic[8] = {'A', 'T', 'W', 'I', 'N', 'R', 'A', 'W'};
inline constexpr uint32_t kRawVersion = 1;
inline constexpr std::size_t kRawFileHeaderBytes = 16;
inline constexpr std::size_t kRawChunkHeaderBytes = 12;
inline constexpr uint32_t kRawMaxChunkBytes = 1u << 20;  // a reader refuses larger chunks

class RawLogWriter {
 public:
  explicit RawLogWriter(std::string path, int64_t flush_interval_ns = 100'000'000);
  ~RawLogWriter();  // closes (and renames) if close() was not called
  RawLogWriter(const RawLogWriter&) = delete;
  RawLogWriter& operator=(const RawLogWriter&) = delete;

  void append(const uint8_t* data, std::size_t n, int64_t rx_ns);
  void close();  // flush, rename <path>.part to <path>; throws std::runtime_error on I/O failure
  uint64_t bytes() const { return bytes_; }
  uint64_t chunks() const { return chunks_; }

 private:
  std::string path_, part_;
  std::FILE* file_ = nullptr;
  int64_t flush_interval_ns_;
  int64_t last_flush_ns_ = 0;
  uint64_t bytes_ = 0, chunks_ = 0;
};

struct RawChunk {
  int64_t rx_ns = 0;
  std::vector<uint8_t> bytes;
};

// Reads chunks one at a time. A file cut short after a chunk header (a killed session's .part)
// ends cleanly at the last complete chunk and sets truncated(); anything else malformed (a chunk
// length outside 1..kRawMaxChunkBytes, a negative receive time) throws std::runtime_error naming
// the file and byte offset.
class RawLogReader {
 public:
  explicit RawLogReader(const std::string& path);
  ~RawLogReader();
  RawLogReader(const RawLogReader&) = delete;
  RawLogReader& operator=(const RawLogReader&) = delete;

  bool next(RawChunk& out);  // false at the end
  bool truncated() const { return truncated_; }
  static bool is_raw_log(const std::string& path);  // starts with the magic

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  bool truncated_ = false;
};

}  // namespace armtwin::experiments::twin
