// How the guard's snapshot (guard.cpp: guard_begin) copies the state a tick
// changes. The snapshot is written every tick and read back only when a tick
// is refused, so a big array goes past the caches by non-temporal stores:
// the copy then neither reads the snapshot's lines in before writing them
// nor pushes out of the cache the arrays the tick's passes read next
// (measured: docs/performance.md, "What a tick streams"). Small arrays copy
// as before; the bytes are the same either way.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tofu {

// From this size an array is streamed: a world's positions from about
// 21,846 nodes (about 150k springs). Measured: the 100k box (15k nodes)
// streamed was 3 % slower; a 10 cm box (about 40k nodes) 7-17 % faster and
// the 1M box about 4 %.
constexpr size_t kStreamSnapshotBytes = size_t(1) << 19;

// bytes from `from` to `to` by non-temporal stores, fenced, so that a later
// read (a rollback, on any thread) sees them.
inline void stream_copy(void* to, const void* from, size_t bytes) {
#if defined(__SSE2__)
  auto* d = static_cast<unsigned char*>(to);
  const auto* s = static_cast<const unsigned char*>(from);
  const size_t head = std::min<size_t>(bytes, (16 - (reinterpret_cast<uintptr_t>(d) & 15)) & 15);
  std::memcpy(d, s, head);
  d += head, s += head, bytes -= head;
  for (; bytes >= 64; d += 64, s += 64, bytes -= 64) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + 16));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + 32));
    const __m128i e = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + 48));
    _mm_stream_si128(reinterpret_cast<__m128i*>(d), a);
    _mm_stream_si128(reinterpret_cast<__m128i*>(d + 16), b);
    _mm_stream_si128(reinterpret_cast<__m128i*>(d + 32), c);
    _mm_stream_si128(reinterpret_cast<__m128i*>(d + 48), e);
  }
  std::memcpy(d, s, bytes);
  _mm_sfence();
#else
  std::memcpy(to, from, bytes);
#endif
}

template <class T>
void save_snapshot(T& to, const T& from) {
  to = from;
}

template <class T, class A>
void save_snapshot(std::vector<T, A>& to, const std::vector<T, A>& from) {
  const size_t bytes = from.size() * sizeof(T);
  if (!std::is_trivially_copyable_v<T> || bytes < kStreamSnapshotBytes) {
    to = from;
    return;
  }
  to.resize(from.size());  // the same size every tick: allocates on the first only
  stream_copy(to.data(), from.data(), bytes);
}

}  // namespace tofu
