// The page's own files (index.html and the scripts it runs beside three.js and Chart.js),
// embedded into the binary at build time by embed_text.cmake: the live view reads no file of its
// own at run time, installed or not.
#pragma once

#include <cstddef>

namespace armtwin::experiments::twin::web_detail {

struct PageFile {
  const char* name;  // the file's name in experiments/twin/web/ ("index.html", "scene.js")
  const char* text;
};

extern const PageFile kPageFiles[];
extern const std::size_t kPageFileCount;

}  // namespace armtwin::experiments::twin::web_detail
