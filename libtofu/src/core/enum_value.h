// The integer a caller stored in an enum field of a def struct. A C caller
// may store any int there, and reading a value outside the enumerators'
// range as the C++ enum type is undefined (UBSan's -fsanitize=enum stops
// on it), so the checks read the field's bytes as an int.
#pragma once

#include <cstring>

namespace tofu {

template <class E>
int enum_value(const E& field) {
  static_assert(sizeof(E) == sizeof(int), "a C enum field is an int");
  int v;
  std::memcpy(&v, &field, sizeof v);
  return v;
}

}  // namespace tofu
