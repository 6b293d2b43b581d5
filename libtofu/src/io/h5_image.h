// An HDF5 file read into memory once and opened from there (HDF5's file
// image API), so the checked bytes are the used bytes: the isolated check
// (h5_isolate.h) and the real read see the same image, and a file changed
// on disk in between cannot slip past the check.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/h5.h"

namespace tofu::h5 {

// Larger files are refused before anything is allocated for them.
constexpr uint64_t kMaxImageBytes = uint64_t(4) << 30;

struct Image {
  std::string path;
  std::vector<unsigned char> bytes;
};

// Reads the file; TOFU_E_IO if it is missing, unreadable or too large,
// TOFU_E_PARSE if it has no HDF5 signature (empty, text, truncated).
Image load_image(const std::string& path);

// Opens the image read-only without copying it (the core driver reads the
// bytes in place): the image must outlive, and stay where it is, as long as
// the returned file handle and every object opened from it.
Handle open_image(const Image& image);

}  // namespace tofu::h5
