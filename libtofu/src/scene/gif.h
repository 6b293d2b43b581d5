// An animated GIF written frame by frame through giflib (outputs.movie of a
// scene, docs/scene-format.md): each frame with its own 256-colour palette
// (giflib's median cut), only the rectangle that changed since the last
// frame stored, looping. Every write is checked; close checks the flush and
// the close. Without giflib (TOFU_WITH_GIF off or libgif-dev missing), open
// returns TOFU_E_UNSUPPORTED (src/unsupported/gif.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tofu/tofu.h"

struct GifFileType;

namespace tofu::scene {

class GifWriter {
 public:
  ~GifWriter();
  // Creates the file; delay_cs is the time each frame shows (1/100 s).
  tofu_status open(const std::string& path, uint32_t width, uint32_t height, uint32_t delay_cs);
  // One RGBA frame, top row first, width * height * 4 bytes.
  tofu_status add(const uint8_t* rgba);
  // Writes the trailer and closes; TOFU_E_IO naming the file if any write failed.
  tofu_status close();
  uint64_t frames() const { return frames_; }

 private:
  GifFileType* gif_ = nullptr;
  std::string path_;
  uint32_t width_ = 0, height_ = 0, delay_ = 10;
  uint64_t frames_ = 0;
  std::vector<uint8_t> previous_;  // the last frame's RGBA: what a viewer shows now
};

}  // namespace tofu::scene
