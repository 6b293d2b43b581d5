// Small helpers over the HDF5 C API for recordings and checkpoints: owned
// handles, typed attributes and datasets, and errors turned into a
// tofu_status with a sentence (never HDF5's own stack printed to stderr).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"

namespace tofu::h5 {

// Thrown inside io/ and caught at the C entry points.
struct Error {
  tofu_status status;
  std::string message;
};
[[noreturn]] inline void raise(tofu_status s, const std::string& m) { throw Error{s, m}; }

// HDF5 prints its error stack by default: silence it once.
inline void quiet() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

inline Handle file(hid_t id) { return Handle(id, H5Fclose); }
inline Handle group(hid_t id) { return Handle(id, H5Gclose); }
inline Handle dataset(hid_t id) { return Handle(id, H5Dclose); }
inline Handle space(hid_t id) { return Handle(id, H5Sclose); }
inline Handle plist(hid_t id) { return Handle(id, H5Pclose); }
inline Handle attribute(hid_t id) { return Handle(id, H5Aclose); }
inline Handle type(hid_t id) { return Handle(id, H5Tclose); }

template <class T> hid_t native();
template <> inline hid_t native<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t native<uint32_t>() { return H5T_NATIVE_UINT32; }
template <> inline hid_t native<uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t native<uint8_t>() { return H5T_NATIVE_UINT8; }
template <> inline hid_t native<int32_t>() { return H5T_NATIVE_INT32; }

// On-disk types: little-endian, fixed size.
template <class T> hid_t stored();
template <> inline hid_t stored<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t stored<uint32_t>() { return H5T_STD_U32LE; }
template <> inline hid_t stored<uint64_t>() { return H5T_STD_U64LE; }
template <> inline hid_t stored<uint8_t>() { return H5T_STD_U8LE; }
template <> inline hid_t stored<int32_t>() { return H5T_STD_I32LE; }

// ---- attributes
template <class T>
void write_attr(hid_t obj, const char* name, const T* v, hsize_t n) {
  Handle sp = space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
  Handle a = attribute(H5Acreate2(obj, name, stored<T>(), sp.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.ok() || H5Awrite(a.get(), native<T>(), v) < 0) raise(TOFU_E_IO, std::string("cannot write attribute ") + name);
}
template <class T>
void write_attr(hid_t obj, const char* name, T v) {
  write_attr(obj, name, &v, 1);
}
inline void write_attr_string(hid_t obj, const char* name, const std::string& v) {
  Handle t = type(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), v.size() + 1);
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  Handle sp = space(H5Screate(H5S_SCALAR));
  Handle a = attribute(H5Acreate2(obj, name, t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.ok() || H5Awrite(a.get(), t.get(), v.c_str()) < 0) raise(TOFU_E_IO, std::string("cannot write attribute ") + name);
}

// Reads n values of an attribute; a missing or misshapen one is a parse error.
template <class T>
void read_attr(hid_t obj, const char* name, T* v, hsize_t n, const std::string& file) {
  if (H5Aexists(obj, name) <= 0) raise(TOFU_E_PARSE, file + ": attribute '" + name + "' is missing");
  Handle a = attribute(H5Aopen(obj, name, H5P_DEFAULT));
  Handle sp = space(H5Aget_space(a.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(sp.get());
  Handle t = type(H5Aget_type(a.get()));
  if (!a.ok() || count != hssize_t(n) || H5Tget_class(t.get()) != H5Tget_class(stored<T>()))
    raise(TOFU_E_PARSE, file + ": attribute '" + name + "' has the wrong type or size");
  if (H5Aread(a.get(), native<T>(), v) < 0) raise(TOFU_E_IO, file + ": cannot read attribute '" + name + "'");
}
template <class T>
T read_attr(hid_t obj, const char* name, const std::string& file) {
  T v{};
  read_attr(obj, name, &v, 1, file);
  return v;
}
inline std::string read_attr_string(hid_t obj, const char* name, const std::string& file) {
  if (H5Aexists(obj, name) <= 0) raise(TOFU_E_PARSE, file + ": attribute '" + name + "' is missing");
  Handle a = attribute(H5Aopen(obj, name, H5P_DEFAULT));
  Handle t = type(H5Aget_type(a.get()));
  if (!a.ok() || H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0)
    raise(TOFU_E_PARSE, file + ": attribute '" + name + "' is not a fixed-length string");
  const size_t size = H5Tget_size(t.get());
  if (size == 0 || size > 4096) raise(TOFU_E_PARSE, file + ": attribute '" + name + "' has a bad size");
  std::string s(size, '\0');
  if (H5Aread(a.get(), t.get(), s.data()) < 0) raise(TOFU_E_IO, file + ": cannot read attribute '" + name + "'");
  s.resize(std::strlen(s.c_str()));
  return s;
}

// ---- whole datasets (checkpoints, the mesh)
template <class T>
void write_dataset(hid_t where, const char* name, const T* data, std::vector<hsize_t> dims, int compression = 0) {
  Handle sp = space(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  Handle dcpl = plist(H5Pcreate(H5P_DATASET_CREATE));
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  if (compression > 0 && total > 0) {
    H5Pset_chunk(dcpl.get(), int(dims.size()), dims.data());
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), unsigned(compression));
  }
  Handle d = dataset(H5Dcreate2(where, name, stored<T>(), sp.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!d.ok()) raise(TOFU_E_IO, std::string("cannot create dataset ") + name);
  if (total > 0 && H5Dwrite(d.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    raise(TOFU_E_IO, std::string("cannot write dataset ") + name);
}

// Opens a dataset and checks its rank, its type class and (where given, not
// 0) its dimensions; returns the dimensions.
inline Handle open_checked(hid_t where, const char* name, H5T_class_t cls, std::vector<hsize_t>& dims,
                           const std::vector<hsize_t>& expect, const std::string& file) {
  if (H5Lexists(where, name, H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, file + ": dataset '" + name + "' is missing");
  Handle d = dataset(H5Dopen2(where, name, H5P_DEFAULT));
  if (!d.ok()) raise(TOFU_E_PARSE, file + ": '" + name + "' is not a dataset");
  Handle t = type(H5Dget_type(d.get()));
  if (H5Tget_class(t.get()) != cls) raise(TOFU_E_PARSE, file + ": dataset '" + name + "' has the wrong type");
  Handle sp = space(H5Dget_space(d.get()));
  const int rank = H5Sget_simple_extent_ndims(sp.get());
  if (rank != int(expect.size())) raise(TOFU_E_PARSE, file + ": dataset '" + name + "' has rank " + std::to_string(rank) +
                                                          ", expected " + std::to_string(expect.size()));
  dims.assign(size_t(rank), 0);
  H5Sget_simple_extent_dims(sp.get(), dims.data(), nullptr);
  for (size_t i = 0; i < expect.size(); ++i)
    if (expect[i] && dims[i] != expect[i])
      raise(TOFU_E_PARSE, file + ": dataset '" + name + "' has dimension " + std::to_string(i) + " = " +
                              std::to_string(dims[i]) + ", expected " + std::to_string(expect[i]));
  return d;
}

template <class T>
std::vector<T> read_dataset(hid_t where, const char* name, const std::vector<hsize_t>& expect, const std::string& file) {
  std::vector<hsize_t> dims;
  Handle d = open_checked(where, name, H5Tget_class(stored<T>()), dims, expect, file);
  hsize_t total = 1;
  for (hsize_t x : dims) total *= x;
  std::vector<T> v(total);
  if (total > 0 && H5Dread(d.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    raise(TOFU_E_IO, file + ": cannot read dataset '" + name + "' (truncated file?)");
  return v;
}

}  // namespace tofu::h5

// Runs a body of io/ behind the C ABI.
#define TOFU_H5_BEGIN \
  try {               \
    ::tofu::h5::quiet();
#define TOFU_H5_END                                                              \
  }                                                                              \
  catch (const ::tofu::h5::Error& e) {                                           \
    return ::tofu::fail(e.status, "%s", e.message.c_str());                      \
  }                                                                              \
  catch (const std::bad_alloc&) {                                                \
    return ::tofu::fail(TOFU_E_OUT_OF_MEMORY, "out of memory");                  \
  }                                                                              \
  catch (const std::exception& e) {                                              \
    return ::tofu::fail(TOFU_E_IO, "%s", e.what());                              \
  }
