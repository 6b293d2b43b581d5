// Reading a damaged HDF5 file in a throw-away process first. libhdf5 1.10.8
// (Debian 12) trusts the lengths in a damaged file: it reads past its
// buffers, segfaults, or callocs gigabytes (docs/reliability.md). libtofu
// cannot check a file before libhdf5 parses it, so the complete read is run
// once in a forked child, with the crash signals at their default, a capped
// address space and a time limit; the host reads the same bytes only if the
// child got through them. Set TOFU_HDF5_NO_ISOLATION=1 to skip the child
// (debugging with gdb; the host is then exposed to libhdf5's bugs).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace tofu::h5 {

// Runs `read` in a forked child. Returns if it completed with no error;
// raises the error it gave (same status and sentence) if it failed cleanly;
// raises TOFU_E_IO "<path> is damaged: the HDF5 library failed reading it
// (...)" if the child died (signal, sanitizer report, memory or time limit).
// `image_bytes` scales the child's memory and time limits.
// The caller holds io_mutex() (h5.h), so no libtofu thread is inside libhdf5
// (holding its global lock) across the fork.
void check_in_child(const std::string& path, uint64_t image_bytes, const std::function<void()>& read);

// The same for a read that answers a count and a note (a recording's
// intact frames, and where they stop): returns the count the child's `read`
// returned, its note in *note. With `died` given, a child that died sets
// *died to the sentence above and returns 0 instead of raising (the caller
// may try a smaller read).
uint64_t count_in_child(const std::string& path, uint64_t image_bytes,
                        const std::function<uint64_t(std::string* note)>& read, std::string* note,
                        std::string* died = nullptr);

}  // namespace tofu::h5
