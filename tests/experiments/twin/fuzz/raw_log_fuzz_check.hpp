// What the twin's raw log reader (experiments/twin/raw_log.cpp, RawLogReader) must do with any
// file, as one function shared by the libFuzzer target (clang, sanitizers) and the corpus replay in
// the normal suite (g++). The input is the file's bytes.
//
// The oracle is a second reader over the bytes in memory, from the layout in raw_log.hpp: the
// same chunks (receive time and bytes), the same truncated() at the same place, and where the file
// is malformed (a chunk length outside 1..kRawMaxChunkBytes, a negative receive time) a
// std::runtime_error naming the file (and, for a chunk, its byte offset), nothing else. Writing the
// chunks read back with RawLogWriter gives the file's bytes up to its last complete chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "experiments/twin/raw_log.hpp"
#include "tests/support/fuzz_contract.hpp"

namespace armtwin::experiments::twin::fuzz {

struct RawReference {
  std::string open_error;  // what the constructor must say ("" if it opens)
  std::vector<RawChunk> chunks;
  std::size_t end = 0;  // offset after the last complete chunk
  bool truncated = false;
  std::optional<std::size_t> bad_chunk_at;  // offset of a chunk header with a bad length or time
};

inline uint64_t raw_le(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

inline RawReference raw_reference(const uint8_t* data, std::size_t size) {
  RawReference r;
  if (size < kRawFileHeaderBytes || std::memcmp(data, kRawMagic, sizeof kRawMagic) != 0) {
    r.open_error = "not an armtwin raw log";
    return r;
  }
  if (raw_le(data + 8, 4) != kRawVersion) {
    r.open_error = "raw log version " + std::to_string(raw_le(data + 8, 4));
    return r;
  }
  std::size_t pos = kRawFileHeaderBytes;
  r.end = pos;
  while (pos < size) {
    if (size - pos < kRawChunkHeaderBytes) {
      r.truncated = true;
      break;
    }
    const uint64_t n = raw_le(data + pos + 8, 4);
    if (n == 0 || n > kRawMaxChunkBytes || static_cast<int64_t>(raw_le(data + pos, 8)) < 0) {
      r.bad_chunk_at = pos;
      break;
    }
    if (size - pos - kRawChunkHeaderBytes < n) {
      r.truncated = true;
      break;
    }
    RawChunk c;
    c.rx_ns = static_cast<int64_t>(raw_le(data + pos, 8));
    c.bytes.assign(data + pos + kRawChunkHeaderBytes, data + pos + kRawChunkHeaderBytes + n);
    r.chunks.push_back(std::move(c));
    pos += kRawChunkHeaderBytes + n;
    r.end = pos;
  }
  return r;
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

inline std::string check_raw_log_contract(const uint8_t* data, std::size_t size) {
  const std::string path = test::fuzz_scratch_path("input.atwr");
  const std::string copy = test::fuzz_scratch_path("copy.atwr");
  test::write_scratch(path, data, size);
  const RawReference want = raw_reference(data, size);

  std::vector<RawChunk> got;
  bool truncated = false;
  std::string error;  // what() of the reader's exception
  try {
    RawLogReader reader(path);
    if (!want.open_error.empty()) return "opened a file the reference rejects";
    RawChunk c;
    while (reader.next(c)) {
      got.push_back(c);
      if (got.size() > want.chunks.size()) return "more chunks than the reference";
    }
    truncated = reader.truncated();
  } catch (const std::runtime_error& e) {
    error = e.what();
  } catch (const std::exception& e) {
    return std::string("threw ") + typeid(e).name() + " instead of std::runtime_error: " + e.what();
  } catch (...) {
    return "threw something that is not a std::exception";
  }

  if (!want.open_error.empty()) {
    if (!starts_with(error, path + ": ") || error.find(want.open_error) == std::string::npos)
      return "open error \"" + error + "\", want \"" + want.open_error + "\" naming the file";
    return {};
  }
  if (want.bad_chunk_at) {
    const std::string where = path + ": byte offset " + std::to_string(*want.bad_chunk_at) + ": ";
    if (!starts_with(error, where))
      return "error \"" + error + "\", want it to start \"" + where + "\"";
  } else if (!error.empty()) {
    return "threw \"" + error + "\" for a file the reference reads";
  }
  if (got.size() != want.chunks.size())
    return std::to_string(got.size()) + " chunks, want " + std::to_string(want.chunks.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i].rx_ns != want.chunks[i].rx_ns || got[i].bytes != want.chunks[i].bytes)
      return "chunk " + std::to_string(i) + " differs from the reference";
  if (!want.bad_chunk_at && truncated != want.truncated)
    return std::string("truncated() is ") + (truncated ? "true" : "false") + ", want the opposite";

  // The writer, fed the chunks read, writes the same bytes (the reserved header word as zero).
  {
    RawLogWriter writer(copy);
    for (const RawChunk& c : got) writer.append(c.bytes.data(), c.bytes.size(), c.rx_ns);
    writer.close();
  }
  std::ifstream in(copy, std::ios::binary);
  const std::vector<uint8_t> written{std::istreambuf_iterator<char>(in),
                                     std::istreambuf_iterator<char>()};
  std::vector<uint8_t> expect(data, data + want.end);
  if (expect.size() >= kRawFileHeaderBytes) std::memset(expect.data() + 12, 0, 4);
  if (written != expect) return "RawLogWriter does not give back the chunks' bytes";
  return {};
}

// Runs one input through RawLogReader (and the chunks back through RawLogWriter). Returns "" if the
// reader matched the reference and left no file open, else the first difference.
inline std::string check_raw_log(const uint8_t* data, std::size_t size) {
  return test::closing_its_files([&] { return check_raw_log_contract(data, size); });
}

}  // namespace armtwin::experiments::twin::fuzz
