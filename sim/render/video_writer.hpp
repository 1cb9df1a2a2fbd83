// MP4 video through Debian's ffmpeg (raw RGB frames on a pipe), and numbered PNG frame sequences.
#pragma once

#include "sim/render/image.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

namespace armtwin::sim::io {
class AtomicFile;
}  // namespace armtwin::sim::io

namespace armtwin::sim::render {

// "libx264" when this ffmpeg has it, else "mpeg4"; throws RenderError when ffmpeg is missing.
std::string video_encoder();

// Pipes frames to `ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v <encoder>
// -pix_fmt yuv420p` writing "<path>.tmp" (mp4 container) of a sim::io::AtomicFile; close()
// renames it to `path`. Destroyed without close(), it discards the temporary file.
class VideoWriter {
 public:
  // fps as a rational (fps_num / fps_den frames per second); width and height even [px].
  VideoWriter(const std::string& path, int width, int height, int fps_num, int fps_den = 1);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const Image& frame);  // throws RenderError on a size mismatch or a broken pipe
  void close();                    // waits for ffmpeg; throws RenderError if it failed
  int64_t frames() const { return frames_; }
  const std::string& encoder() const { return encoder_; }

 private:
  std::string path_, encoder_;
  int width_, height_;
  std::unique_ptr<io::AtomicFile> file_;  // the temporary ffmpeg writes; null after close()
  std::FILE* pipe_ = nullptr;
  int64_t frames_ = 0;
};

// Path of frame `index` in a sequence: "<dir>/<prefix>_000123.png".
std::string frame_path(const std::string& dir, int64_t index, const std::string& prefix = "frame");

// Writes every `every_n`-th offered sample as a numbered PNG (sample 0, N, 2N, ...).
class FrameSequence {
 public:
  FrameSequence(std::string dir, int every_n, std::string prefix = "frame");
  bool wants(int64_t sample_index) const { return sample_index % every_n_ == 0; }
  // Writes the next frame; returns its path.
  std::string write(const Image& frame);
  int64_t frames() const { return next_; }

 private:
  std::string dir_, prefix_;
  int every_n_;
  int64_t next_ = 0;
};

}  // namespace armtwin::sim::render
