// Writes the seed corpus: make_seeds DIR (the committed files are its output for
// tests/experiments/twin/fuzz/corpus; the regression test checks they still match).
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/experiments/twin/fuzz/seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  for (const auto& [name, bytes] : armtwin::experiments::twin::fuzz::make_seeds()) {
    const std::string path = std::string(argv[1]) + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("%s: %zu bytes\n", path.c_str(), bytes.size());
  }
  return 0;
}
