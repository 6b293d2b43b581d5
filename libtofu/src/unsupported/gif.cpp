// The scene movie's GIF writer when libtofu is built without giflib
// (TOFU_WITH_GIF off or libgif-dev not found): open says so.
#include "core/error.h"
#include "scene/gif.h"

namespace tofu::scene {

GifWriter::~GifWriter() = default;

tofu_status GifWriter::open(const std::string&, uint32_t, uint32_t, uint32_t) {
  return fail(TOFU_E_UNSUPPORTED, "movies are not built into this libtofu: install giflib (libgif-dev) and build "
                                  "with -DTOFU_WITH_GIF=ON");
}
tofu_status GifWriter::add(const uint8_t*) { return fail(TOFU_E_STATE, "the GIF is not open"); }
tofu_status GifWriter::close() { return TOFU_OK; }

}  // namespace tofu::scene
