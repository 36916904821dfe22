#include "experiments/io/hdf5.h"

#include <algorithm>
#include <stdexcept>

namespace vfe::h5 {

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

namespace {

// H5Ewalk2 callback: the text after "error message = '" of the first entry that has one.
herr_t FindSystemError(unsigned, const H5E_error2_t* error, void* out) {
  if (error == nullptr || error->desc == nullptr) return 0;
  const std::string desc = error->desc;
  const std::string key = "error message = '";
  const std::size_t at = desc.find(key);
  if (at == std::string::npos) return 0;
  const std::size_t begin = at + key.size();
  const std::size_t end = desc.find('\'', begin);
  if (end == std::string::npos) return 0;
  *static_cast<std::string*>(out) = desc.substr(begin, end - begin);
  return 1;  // the innermost (file driver) entry: stop
}

}  // namespace

std::string SystemErrorSuffix() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, FindSystemError, &reason);
  return reason.empty() ? "" : ": " + reason;
}

void Fail(const std::string& what) {
  throw std::runtime_error("HDF5: " + what + SystemErrorSuffix());
}

hid_t Check(hid_t id, const std::string& what) {
  if (id < 0) Fail(what);
  return id;
}
void Check(herr_t status, const char* what, const std::string& name) {
  if (status < 0) Fail(std::string(what) + " " + name);
}

Handle StringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void WriteAttribute(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, const void* data,
                    hsize_t count) {
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  Handle space(count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose);
  Handle attr(Check(H5Acreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT),
                    std::string("attr ") + name),
              H5Aclose);
  Check(H5Awrite(attr, mem_type, data), "write attribute", name);
}

void WriteStringAttribute(hid_t loc, const char* name, const std::string& value) {
  Handle t = StringType();
  const char* p = value.c_str();
  WriteAttribute(loc, name, t, t, &p);
}

void WriteStringListAttribute(hid_t loc, const char* name, const std::vector<std::string>& values) {
  Handle t = StringType();
  std::vector<const char*> p;
  for (const std::string& v : values) p.push_back(v.c_str());
  WriteAttribute(loc, name, t, t, p.data(), p.size());
}

bool HasAttribute(hid_t loc, const char* name) { return H5Aexists(loc, name) > 0; }

std::string ReadStringAttribute(hid_t loc, const char* name) {
  if (!HasAttribute(loc, name)) return "";
  Handle attr(Check(H5Aopen(loc, name, H5P_DEFAULT), std::string("open attribute ") + name),
              H5Aclose);
  Handle type(H5Aget_type(attr), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING) Fail(std::string("attribute ") + name + " is not a string");
  if (H5Tis_variable_str(type) > 0) {
    Handle t = StringType();
    char* p = nullptr;
    Check(H5Aread(attr, t, &p), "read attribute", name);
    std::string value = p ? p : "";
    H5free_memory(p);
    return value;
  }
  const std::size_t size = H5Tget_size(type);
  std::string buffer(size + 1, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, size + 1);
  Check(H5Aread(attr, mem, buffer.data()), "read attribute", name);
  return buffer.c_str();
}

void WriteDataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                  const std::vector<hsize_t>& dims, const void* data, const char* units) {
  hid_t id =
      H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0 ? H5Dopen2(loc, name.c_str(), H5P_DEFAULT) : -1;
  if (id < 0) {
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    id = Check(
        H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        "create dataset " + name);
  }
  Handle dataset(id, H5Dclose);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  if (n > 0) Check(H5Dwrite(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write", name);
  if (units != nullptr) WriteStringAttribute(dataset, "units", units);
}

void WriteStrings(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  Handle t = StringType();
  std::vector<const char*> p;
  for (const std::string& v : values) p.push_back(v.c_str());
  WriteDataset(loc, name, t, t, {values.size()}, p.data(), "");
}

std::vector<hsize_t> Dims(hid_t dataset) {
  Handle space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

std::vector<std::string> ReadStrings(hid_t loc, const std::string& name) {
  if (H5Lexists(loc, name.c_str(), H5P_DEFAULT) <= 0) return {};
  Handle dataset(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  const std::vector<hsize_t> dims = Dims(dataset);
  const hsize_t n = dims.empty() ? 0 : dims[0];
  std::vector<char*> p(n, nullptr);
  Handle t = StringType();
  if (n > 0) Check(H5Dread(dataset, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "read", name);
  std::vector<std::string> out;
  for (char* s : p) {
    out.emplace_back(s ? s : "");
    H5free_memory(s);
  }
  return out;
}

}  // namespace vfe::h5
