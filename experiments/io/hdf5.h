// vfe's one HDF5 layer over the HDF5 C API: identifiers closed by RAII, HDF5's own error printing
// silenced while vfe reads or writes, and the attribute and dataset helpers every vfe file uses.
//
// Every string vfe writes (attributes and string datasets) is a variable-length UTF-8 string;
// ReadStringAttribute also reads fixed-length strings written by other tools. Failures throw
// std::runtime_error("HDF5: ...") naming the object and, when HDF5 recorded one, the operating
// system's reason (": No space left on device"); callers that know the file add its path.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace vfe::h5 {

// Closes an HDF5 identifier with its own close function. An identifier < 0 (a failed call) is not
// closed; ok() tells it.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Silences HDF5's automatic error printing while alive (vfe reports errors itself) and restores
// the previous handler.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Throws std::runtime_error("HDF5: WHAT" + SystemErrorSuffix()): call it right after the failed
// HDF5 call, while the error stack still holds the reason.
[[noreturn]] void Fail(const std::string& what);
// The operating system's reason behind the HDF5 call that just failed, read from HDF5's error
// stack: its file drivers record errno's text there ("..., errno = 28, error message = 'No space
// left on device', ..."), while the API call itself only returns -1. ": <reason>", or "" when the
// stack names no OS error.
std::string SystemErrorSuffix();
// `id` if >= 0, else Fail(what).
hid_t Check(hid_t id, const std::string& what);
// Fail("WHAT NAME") if status < 0.
void Check(herr_t status, const char* what, const std::string& name);

// The variable-length UTF-8 string type of every string vfe writes.
Handle StringType();

// Attributes. A write replaces an attribute of the same name. count = 0 writes a scalar, else a
// 1-D attribute of count elements.
void WriteAttribute(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, const void* data,
                    hsize_t count = 0);
void WriteStringAttribute(hid_t loc, const char* name, const std::string& value);
void WriteStringListAttribute(hid_t loc, const char* name, const std::vector<std::string>& values);
// The attribute's text (variable or fixed length), or "" when absent.
std::string ReadStringAttribute(hid_t loc, const char* name);
bool HasAttribute(hid_t loc, const char* name);

template <typename T>
T ReadScalarAttribute(hid_t loc, const char* name, hid_t mem_type, T fallback) {
  if (!HasAttribute(loc, name)) return fallback;
  Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  T value = fallback;
  Check(H5Aread(attr, mem_type, &value), "read attribute", name);
  return value;
}

// Datasets. WriteDataset writes (creating, or overwriting one of the same shape) a fixed-shape
// dataset with a `units` attribute (none when units is null).
void WriteDataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                  const std::vector<hsize_t>& dims, const void* data, const char* units);
void WriteStrings(hid_t loc, const std::string& name, const std::vector<std::string>& values);
std::vector<hsize_t> Dims(hid_t dataset);
// The strings of a 1-D string dataset; empty when it does not exist.
std::vector<std::string> ReadStrings(hid_t loc, const std::string& name);

template <typename T>
std::vector<T> ReadNumbers(hid_t loc, const std::string& name, hid_t mem_type,
                           std::vector<hsize_t>* dims_out) {
  Handle dataset(Check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open " + name), H5Dclose);
  const std::vector<hsize_t> dims = Dims(dataset);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<T> data(n);
  if (n > 0)
    Check(H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "read", name);
  if (dims_out) *dims_out = dims;
  return data;
}

}  // namespace vfe::h5
