#include "sim/render/image.hpp"

#include "sim/io/text_io.hpp"
#include "sim/render/osmesa_context.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace armtwin::sim::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through longjmp by default; these turn them into a flag we can throw from
// outside the libpng frames.
struct PngErr {
  std::string message;
};
void on_png_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngErr*>(png_get_error_ptr(png));
  e->message = msg ? msg : "unknown libpng error";
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

}  // namespace

namespace {
void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void flush_nothing(png_structp) {}
}  // namespace

std::vector<uint8_t> encode_png(const Image& image, const std::string& name_for_errors) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw RenderError(name_for_errors + ": image size does not match its pixel buffer");
  PngErr err;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    throw RenderError(name_for_errors + ": libpng could not allocate its state");
  }
  std::vector<uint8_t> out;
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y) rows[y] = const_cast<png_bytep>(image.at(0, y));
  volatile bool ok = false;  // volatile: read after a longjmp
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, &out, append_bytes, flush_nothing);
    // Fast compression: frame sequences and the live view are written at video rates.
    png_set_compression_level(png, 3);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    ok = true;
  }
  png_destroy_write_struct(&png, &info);
  if (!ok) throw RenderError(name_for_errors + ": PNG encoding failed: " + err.message);
  return out;
}

void write_png(const std::string& path, const Image& image) {
  const std::vector<uint8_t> bytes = encode_png(image, path);
  try {
    io::write_file_atomically(
        path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const std::runtime_error& e) {  // also std::filesystem::filesystem_error
    throw RenderError(path + ": " + e.what());
  }
}


Image read_png(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw RenderError(path + ": cannot open: " + std::strerror(errno));
  PngErr err;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw RenderError(path + ": libpng could not allocate its state");
  }
  Image img;
  std::vector<uint8_t> rgba;
  std::vector<png_bytep> rows;  // outside the setjmp block: a longjmp skips no destructor
  volatile bool ok = false;     // volatile: read after a longjmp
  volatile int channels = 0;
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, f.get());
    png_read_info(png, info);
    const int w = static_cast<int>(png_get_image_width(png, info));
    const int h = static_cast<int>(png_get_image_height(png, info));
    const int depth = png_get_bit_depth(png, info);
    const int type = png_get_color_type(png, info);
    if (depth == 8 && (type == PNG_COLOR_TYPE_RGB || type == PNG_COLOR_TYPE_RGB_ALPHA)) {
      channels = type == PNG_COLOR_TYPE_RGB ? 3 : 4;
      rgba.resize(static_cast<size_t>(w) * h * channels);
      rows.resize(h);
      for (int y = 0; y < h; ++y) rows[y] = &rgba[static_cast<size_t>(y) * w * channels];
      png_read_image(png, rows.data());
      png_read_end(png, nullptr);
      img.width = w;
      img.height = h;
      ok = true;
    } else {
      err.message = "not an 8-bit RGB/RGBA PNG";
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw RenderError(path + ": PNG read failed: " + err.message);
  img.rgb.resize(static_cast<size_t>(img.width) * img.height * 3);
  for (size_t i = 0, n = static_cast<size_t>(img.width) * img.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + c] = rgba[channels * i + c];
  return img;
}

}  // namespace armtwin::sim::render
