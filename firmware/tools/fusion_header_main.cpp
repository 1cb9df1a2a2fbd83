// armtwin_fusion_header FILE OUT: writes the firmware build's fusion-parameter header OUT from a
// fusion file (best.toml of `armtwin tune`); FILE "" gives the defaults. Run by the build
// (firmware/CMakeLists.txt) before any firmware source compiles; OUT is rewritten only when its
// text changes, so an unchanged file rebuilds nothing.
#include "firmware/tools/fusion_file.hpp"

#include "sim/io/text_io.hpp"

#include <cstdio>
#include <stdexcept>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: armtwin_fusion_header FUSION_FILE|\"\" OUT_HEADER\n");
    return 2;
  }
  const std::string file = argv[1], out = argv[2];
  try {
    armtwin::fusion::MahonyEkfParams<float> p{};
    if (!file.empty()) armtwin::firmware::tools::read_fusion_file(file, p);
    const std::string text = armtwin::firmware::tools::fusion_params_header(p, file);
    if (armtwin::sim::io::read_whole_file(out) != text) armtwin::sim::io::write_file_atomically(out, text);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ARMTWIN_FUSION_PARAMS: %s\n", e.what());
    return 1;
  }
}
