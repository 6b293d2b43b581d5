#include "io/h5_image.h"

#include <hdf5_hl.h>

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

}  // namespace

Image load_image(const std::string& path) {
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
  return im;
}

Handle open_image(const Image& image) {
  // DONT_COPY: HDF5 reads our buffer in place; DONT_RELEASE: we free it.
  const unsigned flags = H5LT_FILE_IMAGE_DONT_COPY | H5LT_FILE_IMAGE_DONT_RELEASE;
  Handle f = file(H5LTopen_file_image(const_cast<unsigned char*>(image.bytes.data()), image.bytes.size(), flags));
  if (!f.ok()) raise(TOFU_E_IO, image.path + ": HDF5 could not open it (truncated or damaged?)");
  return f;
}

}  // namespace tofu::h5
