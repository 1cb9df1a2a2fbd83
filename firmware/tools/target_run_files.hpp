// The host side of a firmware-in-the-loop run, shared by its tools (firmware/tools/fw_tool.cpp,
// tests/firmware/ports/filters_tool.cpp): reading and writing the files a run exchanges with the
// target, the statistics of the instruction counts it sends back, the byte-for-byte comparison
// of two outputs, and a main() that reports an exception as the tool's error.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/record/record_format.hpp"
#include "sim/io/text_io.hpp"

namespace armtwin::firmware::tools {

inline std::vector<uint8_t> read_file(const std::string& path) {
  const std::optional<std::string> bytes = sim::io::read_whole_file(path);
  if (!bytes) throw std::runtime_error(path + ": cannot open");
  return {bytes->begin(), bytes->end()};
}

inline void write_bytes(const std::string& path, const std::vector<uint8_t>& data) {
  sim::io::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
}

// The little-endian u32 words of a file (the target's instruction counts), in whole rows of
// `per_row` words; a message and an empty list if it holds no row.
inline std::vector<uint32_t> read_counts(const std::string& path, std::size_t per_row = 1) {
  const std::vector<uint8_t> d = read_file(path);
  std::vector<uint32_t> c(d.size() / (4 * per_row) * per_row);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = record::get_u32(&d[4 * i]);
  if (c.empty()) std::fprintf(stderr, "%s: no instruction counts\n", path.c_str());
  return c;
}

// "instructions per <what> update (<how>N updates): min, median, mean, p99, max"; c not empty.
inline void print_instruction_stats(const char* what, const char* how, std::vector<uint32_t> c) {
  std::sort(c.begin(), c.end());
  double sum = 0;
  for (uint32_t v : c) sum += v;
  std::printf(
      "instructions per %s update (%s%zu updates): min %u, median %u, mean %.0f, p99 %u, "
      "max %u\n",
      what, how, c.size(), c.front(), c[c.size() / 2], sum / static_cast<double>(c.size()),
      c[c.size() * 99 / 100], c.back());
}

// Compares two outputs of header_bytes then records of record_bytes (4-byte fields) byte for
// byte; on a difference prints where, as "(<record> k, field i of <fields>)". Returns 0 if equal.
inline int compare_outputs(const std::string& a_path, const std::string& b_path,
                           std::size_t header_bytes, std::size_t record_bytes, const char* record,
                           const char* fields) {
  const std::vector<uint8_t> a = read_file(a_path);
  const std::vector<uint8_t> b = read_file(b_path);
  if (a == b) {
    std::printf("compare: %zu bytes, bit-identical\n", a.size());
    return 0;
  }
  const std::size_t n = std::min(a.size(), b.size());
  std::size_t i = 0;
  while (i < n && a[i] == b[i]) ++i;
  std::printf("compare: sizes %zu and %zu, first difference at byte %zu", a.size(), b.size(), i);
  if (i >= header_bytes) {
    const std::size_t k = (i - header_bytes) / record_bytes;
    const std::size_t field = ((i - header_bytes) % record_bytes) / 4;
    std::printf(" (%s %zu, field %zu of %s)", record, k, field, fields);
  }
  std::printf("\n");
  return 1;
}

// run() as a tool's main: an exception is printed as "<tool>: <what>" and exits 1.
template <typename F>
int run_tool(const char* tool, F&& run) {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    return 1;
  }
}

}  // namespace armtwin::firmware::tools
