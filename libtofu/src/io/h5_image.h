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

// A file cut short is filled up to at most this many times its own size:
// one whose header records a larger end is refused as damaged.
constexpr uint64_t kMaxCutShortFactor = 4;

struct Image {
  std::string path;
  std::vector<unsigned char> bytes;
  uint64_t missing_bytes = 0;  // zeros added past the file's end (load_image's fill_cut_end)
};

// Reads the file; TOFU_E_IO if it is missing, unreadable or too large,
// TOFU_E_PARSE if it has no HDF5 signature (empty, text, truncated).
// fill_cut_end: a file shorter than the end its superblock records (cut
// short) is filled with zeros up to it, so that libhdf5 opens it at all and
// what lay in the lost bytes fails to read (a recording's frames: deflate
// refuses zeros; never for a checkpoint, whose contiguous data would read
// as zeros). A recorded end past kMaxCutShortFactor x the file's size is
// TOFU_E_PARSE before any zeros are allocated (the file's own bytes are read
// first).
Image load_image(const std::string& path, bool fill_cut_end = false);

// Opens the image read-only without copying it (the core driver reads the
// bytes in place): the image must outlive, and stay where it is, as long as
// the returned file handle and every object opened from it.
Handle open_image(const Image& image);

}  // namespace tofu::h5
