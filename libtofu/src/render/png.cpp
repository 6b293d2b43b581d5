// tofu_write_png: an RGBA image (top row first) to a PNG file with libpng.
// libpng reports errors by longjmp: nothing with a destructor lives in the
// function that calls setjmp.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "tofu/tofu_render.h"

namespace {

struct PngMessage {
  char text[256];
};

void on_error(png_structp png, png_const_charp message) {
  auto* m = static_cast<PngMessage*>(png_get_error_ptr(png));
  std::snprintf(m->text, sizeof m->text, "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

// 0 on success, else libpng's message in *m.
int write(std::FILE* f, const uint8_t* rgba, uint32_t width, uint32_t height, PngMessage* m) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, m, on_error, on_warning);
  if (!png) return 1;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return 1;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (uint32_t y = 0; y < height; ++y) png_write_row(png, rgba + size_t(y) * width * 4);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return 0;
}

}  // namespace

extern "C" tofu_status tofu_write_png(const char* path, const uint8_t* rgba, uint32_t width, uint32_t height) {
  using tofu::fail;
  if (!path || !*path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL or empty");
  if (!rgba) return fail(TOFU_E_INVALID_ARGUMENT, "rgba is NULL");
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    return fail(TOFU_E_INVALID_ARGUMENT, "image size %u x %u is out of range", width, height);
  std::FILE* f = std::fopen(path, "wb");
  if (!f) return fail(TOFU_E_IO, "cannot create %s: %s", path, std::strerror(errno));
  PngMessage m{};
  std::snprintf(m.text, sizeof m.text, "libpng failed");
  const int bad = write(f, rgba, width, height, &m);
  const bool close_failed = std::fclose(f) != 0;
  if (bad) return fail(TOFU_E_IO, "cannot write %s: %s", path, m.text);
  if (close_failed) return fail(TOFU_E_IO, "cannot write %s (disk full?)", path);
  return TOFU_OK;
}
