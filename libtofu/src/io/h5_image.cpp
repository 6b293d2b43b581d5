#include "io/h5_image.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace tofu::h5 {

namespace {

// HDF5 looks for its superblock signature at 0, 512, 1024, 2048, ...
bool has_signature(const std::vector<unsigned char>& b) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (uint64_t at = 0; at + 8 <= b.size(); at = at ? 2 * at : 512)
    if (std::memcmp(b.data() + at, sig, 8) == 0) return true;
  return false;
}

// The end of file the superblock at offset 0 records (versions 0 to 3,
// 8-byte addresses, little-endian), or 0 if it cannot tell.
uint64_t stored_end_of_file(const std::vector<unsigned char>& b) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 16 || std::memcmp(b.data(), sig, 8) != 0) return 0;
  const unsigned version = b[8];
  size_t offsets = 0, at = 0;
  if (version == 0 || version == 1) {
    offsets = b[13];
    at = (version == 0 ? 24 : 28) + 2 * offsets;  // after the base and free-space addresses
  } else if (version == 2 || version == 3) {
    offsets = b[9];
    at = 12 + 2 * offsets;  // after the base and superblock-extension addresses
  }
  if (offsets != 8 || at + 8 > b.size()) return 0;
  uint64_t eof = 0;
  for (int i = 7; i >= 0; --i) eof = (eof << 8) | b[at + size_t(i)];
  return eof;
}

}  // namespace

Image load_image(const std::string& path, bool fill_cut_end) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) raise(TOFU_E_IO, path + ": no such file");
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) raise(TOFU_E_IO, path + ": cannot read its size (" + ec.message() + ")");
  if (size > kMaxImageBytes)
    raise(TOFU_E_IO, path + ": " + std::to_string(size) + " bytes, more than the " +
                         std::to_string(kMaxImageBytes >> 20) + " MiB this library reads into memory");
  Image im;
  im.path = path;
  im.bytes.resize(size_t(size));
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(im.bytes.data()), std::streamsize(size)) ||
      in.peek() != std::ifstream::traits_type::eof())
    raise(TOFU_E_IO, path + ": cannot read it (changed while being read?)");
  if (!has_signature(im.bytes)) raise(TOFU_E_PARSE, path + ": not an HDF5 file (or truncated before its header)");
  if (fill_cut_end) {
    const uint64_t end = stored_end_of_file(im.bytes);
    if (end > im.bytes.size()) {
      // The zeros are allocated and written: a few damaged header bytes
      // must not make a small file cost gigabytes.
      if (end > kMaxImageBytes)
        raise(TOFU_E_PARSE, path + ": its header records a length of " + std::to_string(end) + " bytes, more than the " +
                                std::to_string(kMaxImageBytes >> 20) + " MiB this library reads into memory (damaged?)");
      if (end > kMaxCutShortFactor * size)
        raise(TOFU_E_PARSE, path + ": its header records a length of " + std::to_string(end) + " bytes, more than " +
                                std::to_string(kMaxCutShortFactor) + " x the " + std::to_string(size) +
                                " it has (damaged, or cut to less than a quarter of its length)");
      im.missing_bytes = end - im.bytes.size();
      im.bytes.resize(size_t(end), 0);
    }
  }
  return im;
}

namespace {

// File-image callbacks that let the core driver read the Image's bytes in
// place: every "allocation" of the image is those bytes, every copy of them
// onto themselves a no-op, and nothing is freed (the Image owns them).
// Read-only: growing the image (a write) fails. (H5LTopen_file_image does
// the same but leaks 72 bytes per open in libhdf5 1.10.8.)
const Image& of(void* udata) { return *static_cast<const Image*>(udata); }
void* image_malloc(size_t size, H5FD_file_image_op_t, void* udata) {
  const Image& im = of(udata);
  return size == im.bytes.size() ? const_cast<unsigned char*>(im.bytes.data()) : nullptr;
}
void* image_memcpy(void* dest, const void* src, size_t size, H5FD_file_image_op_t, void* udata) {
  const Image& im = of(udata);
  return dest == src && dest == im.bytes.data() && size <= im.bytes.size() ? dest : nullptr;
}
void* image_realloc(void*, size_t, H5FD_file_image_op_t, void*) { return nullptr; }
herr_t image_free(void*, H5FD_file_image_op_t, void*) { return 0; }
void* udata_copy(void* udata) { return udata; }
herr_t udata_free(void*) { return 0; }

}  // namespace

Handle open_image(const Image& image) {
  void* udata = const_cast<Image*>(&image);
  H5FD_file_image_callbacks_t cb = {image_malloc, image_memcpy, image_realloc, image_free,
                                    udata_copy,   udata_free,   udata};
  // Each open a name of its own: the core driver tells open files apart by name.
  static unsigned long serial = 0;  // under io_mutex
  const std::string name = "tofu-image-" + std::to_string(++serial);
  Handle fapl = plist(H5Pcreate(H5P_FILE_ACCESS));
  Handle f;
  if (fapl.ok() && !image.bytes.empty() && H5Pset_fapl_core(fapl.get(), 65536, 0) >= 0 &&
      H5Pset_file_image_callbacks(fapl.get(), &cb) >= 0 &&
      H5Pset_file_image(fapl.get(), const_cast<unsigned char*>(image.bytes.data()), image.bytes.size()) >= 0)
    f = file(H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!f.ok()) raise(TOFU_E_IO, image.path + ": HDF5 could not open it (truncated or damaged?)");
  return f;
}

}  // namespace tofu::h5
