// Animated GIF writer for scene movies, through giflib; see gif.h.
#include "scene/gif.h"

#include <fcntl.h>
#include <gif_lib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace tofu::scene {
namespace {

tofu_status gif_error(const std::string& path, int code) {
  const char* why = GifErrorString(code);
  return fail(TOFU_E_IO, "cannot write %s: %s", path.c_str(), why ? why : "giflib error");
}

// The smallest rectangle holding every pixel that differs between a and b
// (RGBA, width x height); a 1 x 1 one at the corner when none does (a frame
// must still be written for its delay).
struct Rect {
  uint32_t x = 0, y = 0, w = 1, h = 1;
};
Rect changed(const uint8_t* a, const uint8_t* b, uint32_t width, uint32_t height) {
  uint32_t x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (uint32_t y = 0; y < height; ++y) {
    const uint8_t* pa = a + 4 * size_t(y) * width;
    const uint8_t* pb = b + 4 * size_t(y) * width;
    for (uint32_t x = 0; x < width; ++x)
      if (std::memcmp(pa + 4 * x, pb + 4 * x, 4) != 0) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (x0 > x1) return {};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

GifWriter::~GifWriter() {
  if (gif_) EGifCloseFile(gif_, nullptr);
}

tofu_status GifWriter::open(const std::string& path, uint32_t width, uint32_t height, uint32_t delay_cs) {
  if (width == 0 || height == 0 || width > 65535 || height > 65535)
    return fail(TOFU_E_INVALID_ARGUMENT, "a GIF frame is 1..65535 pixels a side, got %ux%u", width, height);
  path_ = path;
  width_ = width;
  height_ = height;
  delay_ = delay_cs;
  // Opened here, not by EGifOpenFileName, whose file would be readable by its owner only.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return fail(TOFU_E_IO, "cannot create %s: %s", path.c_str(), std::strerror(errno));
  int err = 0;
  gif_ = EGifOpenFileHandle(fd, &err);  // closes fd at EGifCloseFile
  if (!gif_) {
    ::close(fd);
    return fail(TOFU_E_IO, "cannot create %s: %s", path.c_str(), GifErrorString(err));
  }
  EGifSetGifVersion(gif_, true);  // GIF89a: delays and the loop
  // No global palette: each frame brings its own.
  if (EGifPutScreenDesc(gif_, int(width), int(height), 8, 0, nullptr) == GIF_ERROR) return gif_error(path_, gif_->Error);
  // Loop for ever (the NETSCAPE2.0 application extension, count 0).
  static unsigned char app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  static unsigned char loop[] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif_, sizeof app, app) == GIF_ERROR ||
      EGifPutExtensionBlock(gif_, sizeof loop, loop) == GIF_ERROR || EGifPutExtensionTrailer(gif_) == GIF_ERROR)
    return gif_error(path_, gif_->Error);
  return TOFU_OK;
}

tofu_status GifWriter::add(const uint8_t* rgba) {
  if (!gif_) return fail(TOFU_E_STATE, "the GIF is not open");
  const size_t pixels = size_t(width_) * height_;
  const Rect r = frames_ == 0 ? Rect{0, 0, width_, height_} : changed(rgba, previous_.data(), width_, height_);
  // The rectangle's channels, apart, as GifQuantizeBuffer takes them.
  const size_t n = size_t(r.w) * r.h;
  std::vector<GifByteType> red(n), green(n), blue(n), index(n);
  for (uint32_t y = 0; y < r.h; ++y)
    for (uint32_t x = 0; x < r.w; ++x) {
      const uint8_t* p = rgba + 4 * ((size_t(r.y) + y) * width_ + r.x + x);
      const size_t i = size_t(y) * r.w + x;
      red[i] = p[0], green[i] = p[1], blue[i] = p[2];
    }
  GifColorType palette[256] = {};
  int colours = 256;
  if (GifQuantizeBuffer(r.w, r.h, &colours, red.data(), green.data(), blue.data(), index.data(), palette) ==
      GIF_ERROR)
    return fail(TOFU_E_OUT_OF_MEMORY, "cannot quantize a frame of %s", path_.c_str());
  // giflib gives each palette entry the unweighted mean of its 5-bit colours,
  // shifted back (3.5 too dark a channel on average): the mean of the pixels
  // it stands for instead.
  uint64_t sum[256][3] = {}, count[256] = {};
  for (size_t i = 0; i < n; ++i) {
    const GifByteType k = index[i];
    sum[k][0] += red[i], sum[k][1] += green[i], sum[k][2] += blue[i], ++count[k];
  }
  for (int k = 0; k < 256; ++k)
    if (count[k] > 0) {
      palette[k].Red = GifByteType((sum[k][0] + count[k] / 2) / count[k]);
      palette[k].Green = GifByteType((sum[k][1] + count[k] / 2) / count[k]);
      palette[k].Blue = GifByteType((sum[k][2] + count[k] / 2) / count[k]);
    }
  ColorMapObject* map = GifMakeMapObject(256, palette);
  if (!map) return fail(TOFU_E_OUT_OF_MEMORY, "cannot make a GIF palette");
  GraphicsControlBlock control{};
  control.DisposalMode = DISPOSE_DO_NOT;  // the next frame's rectangle is drawn over this one
  control.DelayTime = int(delay_);
  control.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  const size_t ext_size = EGifGCBToExtension(&control, ext);
  bool ok = EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, int(ext_size), ext) != GIF_ERROR &&
            EGifPutImageDesc(gif_, int(r.x), int(r.y), int(r.w), int(r.h), false, map) != GIF_ERROR;
  for (uint32_t y = 0; ok && y < r.h; ++y) ok = EGifPutLine(gif_, index.data() + size_t(y) * r.w, int(r.w)) != GIF_ERROR;
  GifFreeMapObject(map);
  if (!ok) return gif_error(path_, gif_->Error);
  previous_.assign(rgba, rgba + 4 * pixels);
  ++frames_;
  return TOFU_OK;
}

tofu_status GifWriter::close() {
  if (!gif_) return TOFU_OK;
  int err = 0;
  const int rc = EGifCloseFile(gif_, &err);  // frees gif_ whatever it returns
  gif_ = nullptr;
  if (rc == GIF_ERROR) return gif_error(path_, err);
  return TOFU_OK;
}

}  // namespace tofu::scene
