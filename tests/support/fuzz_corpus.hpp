// A fuzz target's check replayed on its committed corpus in the normal suite (GoogleTest; the
// fuzzers themselves include fuzz_files.hpp only).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/fuzz_files.hpp"

namespace armtwin::test {

// Every file of the corpus through `check` (bytes, size -> what broke, "" if nothing): each must
// pass, a failure naming the file. Returns the files, (name, bytes) sorted by name.
template <typename Check>
auto expect_corpus_passes(const std::filesystem::path& dir, Check check) {
  const auto files = corpus_files(dir);
  for (const auto& [name, bytes] : files) EXPECT_EQ(check(bytes.data(), bytes.size()), "") << name;
  return files;
}

}  // namespace armtwin::test
