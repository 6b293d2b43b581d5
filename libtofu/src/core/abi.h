// The ABI's growth rules for structs that start with uint32_t struct_size
// (tofu.h: "each starts with struct_size so the ABI can grow";
// docs/architecture.md "Errors").
//
//  - An input def is read by read_def: this library's defaults, then the
//    caller's first struct_size bytes over them. An older caller's smaller
//    def gets the defaults for the fields it does not know; a newer
//    caller's larger def is accepted when the fields this library does not
//    know are all zero (their default), and refused otherwise.
//  - An output is written by write_out: at most the caller's struct_size
//    bytes (never past an older caller's smaller struct), and struct_size
//    then says how many bytes were written.
//
// So that a prefix is always whole fields: new fields are only ever
// appended past the old sizeof (an old struct's trailing padding is not
// reused), and struct_size is set from sizeof by the caller (the _default()
// functions do it).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "core/error.h"
#include "tofu/tofu.h"

namespace tofu {

// The caller's struct_size, read without assuming more of the struct.
inline uint32_t caller_struct_size(const void* s) {
  uint32_t size;
  std::memcpy(&size, s, sizeof size);
  return size;
}

// *out = the defaults, then the caller's def (`in`, may be NULL: the
// defaults) over them. `type` names the struct in the sentence
// ("tofu_runner_def"). Changes *out only on success.
template <class T>
tofu_status read_def(const T* in, const T& defaults, const char* type, T* out) {
  static_assert(std::is_trivially_copyable<T>::value, "a def is plain data");
  static_assert(offsetof(T, struct_size) == 0, "struct_size comes first");
  T d = defaults;
  if (in != nullptr) {
    const uint32_t size = caller_struct_size(in);
    if (size < sizeof(uint32_t))
      return fail(TOFU_E_INVALID_ARGUMENT, "%s.struct_size is %u: make it with %s_default()", type, size, type);
    if (size > sizeof(T)) {
      const unsigned char* extra = reinterpret_cast<const unsigned char*>(in) + sizeof(T);
      for (size_t i = 0; i < size - sizeof(T); ++i)
        if (extra[i] != 0)
          return fail(TOFU_E_INVALID_ARGUMENT,
                      "%s.struct_size is %u, larger than the %zu bytes this library knows, and the fields past "
                      "them are set: the caller was built with a newer libtofu header than the library loaded",
                      type, size, sizeof(T));
    }
    std::memcpy(static_cast<void*>(&d), in, std::min<size_t>(size, sizeof(T)));
  }
  d.struct_size = static_cast<uint32_t>(sizeof(T));
  *out = d;
  return TOFU_OK;
}

// Writes `value` into the caller's *out: at most its struct_size bytes.
template <class T>
tofu_status write_out(const T& value, const char* type, T* out) {
  static_assert(std::is_trivially_copyable<T>::value, "an output is plain data");
  static_assert(offsetof(T, struct_size) == 0, "struct_size comes first");
  if (out == nullptr) return fail(TOFU_E_INVALID_ARGUMENT, "%s out is NULL", type);
  const uint32_t size = caller_struct_size(out);
  if (size < sizeof(uint32_t))
    return fail(TOFU_E_INVALID_ARGUMENT, "%s.struct_size is %u: set it to sizeof(%s) before the call", type, size,
                type);
  const size_t n = std::min<size_t>(size, sizeof(T));
  T v = value;
  v.struct_size = static_cast<uint32_t>(n);
  std::memcpy(static_cast<void*>(out), &v, n);
  return TOFU_OK;
}

// write_out for the entry points that wrote the whole struct before the
// rule (tofu.h's and tofu_io.h's getters): a struct_size of 0, a zeroed
// struct whose caller never set it (built with this header, as the tests and
// bindings long did), still gets the whole struct; any other size is
// write_out's.
template <class T>
tofu_status write_out_or_whole(const T& value, const char* type, T* out) {
  if (out != nullptr && caller_struct_size(out) == 0) {
    T v = value;
    v.struct_size = static_cast<uint32_t>(sizeof(T));
    std::memcpy(static_cast<void*>(out), &v, sizeof(T));
    return TOFU_OK;
  }
  return write_out(value, type, out);
}

// The same into element i of the caller's array of structs of stride
// `stride` bytes (the caller's struct_size of element 0).
template <class T>
void write_out_element(const T& value, void* array, uint32_t stride, size_t i) {
  const size_t n = std::min<size_t>(stride, sizeof(T));
  T v = value;
  v.struct_size = static_cast<uint32_t>(n);
  std::memcpy(static_cast<unsigned char*>(array) + i * size_t(stride), &v, n);
}

}  // namespace tofu
