// An 8-bit RGB image (rows top to bottom) and PNG files written with libpng.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace armtwin::sim::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3 bytes, row 0 at the top

  const uint8_t* at(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
};

// The image as PNG file bytes (fast compression); throws RenderError naming name_for_errors.
std::vector<uint8_t> encode_png(const Image& image, const std::string& name_for_errors = "image");
// Writes `path` through "<path>.tmp" and a rename, so a reader never sees half a file; creates
// the parent directories.
// Throws RenderError naming the path.
void write_png(const std::string& path, const Image& image);
// Reads an 8-bit RGB or RGBA PNG (alpha dropped); throws RenderError naming the path.
Image read_png(const std::string& path);

}  // namespace armtwin::sim::render
