// Small helpers over the HDF5 C API for recordings and checkpoints: owned
// handles, typed attributes and datasets, and errors turned into a
// tofu_status with a sentence (never HDF5's own stack printed to stderr).
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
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

// Every libtofu call into libhdf5 holds this (TOFU_H5_BEGIN), and the
// isolated check (h5_isolate.h) forks holding it: no libtofu thread is then
// inside libhdf5, holding its global lock, when the child starts.
inline std::recursive_mutex& io_mutex() {
  static std::recursive_mutex m;
  return m;
}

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
template <> inline hid_t native<int64_t>() { return H5T_NATIVE_INT64; }

// On-disk types: little-endian, fixed size.
template <class T> hid_t stored();
template <> inline hid_t stored<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t stored<uint32_t>() { return H5T_STD_U32LE; }
template <> inline hid_t stored<uint64_t>() { return H5T_STD_U64LE; }
template <> inline hid_t stored<uint8_t>() { return H5T_STD_U8LE; }
template <> inline hid_t stored<int32_t>() { return H5T_STD_I32LE; }
template <> inline hid_t stored<int64_t>() { return H5T_STD_I64LE; }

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

// libhdf5 1.10.8 copies what the shape and type ask for, whatever a damaged
// file really stores: check the stored bytes before every read.
inline void check_attr_storage(hid_t a, size_t element, hsize_t n, const char* name, const std::string& file) {
  if (element == 0 || element > 4096) raise(TOFU_E_PARSE, file + ": attribute '" + name + "' has a bad element size");
  if (H5Aget_storage_size(a) < n * element)
    raise(TOFU_E_PARSE, file + ": attribute '" + name + "' stores fewer bytes than its shape needs (damaged)");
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
  check_attr_storage(a.get(), H5Tget_size(t.get()), n, name, file);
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
  check_attr_storage(a.get(), size, 1, name, file);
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

// A dataset's storage must hold what its shape needs: compact and contiguous
// data at least the shape's bytes (and inside the file), chunks no larger
// than the dataset or 64 MiB. Else libhdf5 reads past a buffer or allocates
// what the damaged size says.
inline void check_storage(hid_t d, hid_t t, const std::vector<hsize_t>& dims, const char* name, const std::string& file) {
  const std::string what = file + ": dataset '" + name + "'";
  const size_t element = H5Tget_size(t);
  if (element == 0 || element > 16) raise(TOFU_E_PARSE, what + " has a bad element size");
  hsize_t need = element;
  for (hsize_t x : dims) {
    if (x != 0 && need > (hsize_t(1) << 62) / x) raise(TOFU_E_PARSE, what + " is larger than any file");
    need *= x;
  }
  Handle dcpl = plist(H5Dget_create_plist(d));
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  const auto too_short = [&](hsize_t stored) {
    raise(TOFU_E_PARSE, what + " stores " + std::to_string(stored) + " bytes, its shape needs " + std::to_string(need) +
                            " (damaged)");
  };
  if (layout == H5D_COMPACT) {
    const hsize_t stored = H5Dget_storage_size(d);
    if (stored < need) too_short(stored);
  } else if (layout == H5D_CONTIGUOUS) {
    const hsize_t stored = H5Dget_storage_size(d);  // 0: never written, read as the fill value
    if (stored != 0 && stored < need) too_short(stored);
    const haddr_t at = H5Dget_offset(d);
    Handle f(H5Iget_file_id(d), H5Fclose);
    hsize_t size = 0;
    if (stored != 0 && at != HADDR_UNDEF && H5Fget_filesize(f.get(), &size) >= 0 && (at > size || need > size - at))
      raise(TOFU_E_PARSE, what + " lies past the end of the file (damaged or truncated)");
  } else if (layout == H5D_CHUNKED) {
    hsize_t chunk[32];
    const int rank = H5Pget_chunk(dcpl.get(), 32, chunk);
    if (rank != int(dims.size())) raise(TOFU_E_PARSE, what + " has chunks of another rank (damaged)");
    hsize_t bytes = element;
    for (int i = 0; i < rank; ++i) {
      if (chunk[i] == 0 || bytes > (hsize_t(1) << 62) / chunk[i]) raise(TOFU_E_PARSE, what + " has a bad chunk size");
      bytes *= chunk[i];
    }
    if (bytes > std::max<hsize_t>(need, hsize_t(64) << 20))
      raise(TOFU_E_PARSE, what + " has chunks of " + std::to_string(bytes) + " bytes (damaged)");
  } else {
    raise(TOFU_E_PARSE, what + " has a storage layout libtofu does not write");
  }
}

// Opens a dataset and checks its rank, its type class, (where given, not
// 0) its dimensions and its storage (check_storage); returns the dimensions.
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
  check_storage(d.get(), t.get(), dims, name, file);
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
#define TOFU_H5_BEGIN                                                     \
  try {                                                                   \
    const std::lock_guard<std::recursive_mutex> tofu_h5_lock(::tofu::h5::io_mutex()); \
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
