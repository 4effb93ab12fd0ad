// HDF5 reader (libhdf5, C API): every integer or floating-point dataset of rank 1 or 2 in the file,
// found by visiting all links, read as doubles (time stamps as 64-bit integers when stored so).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <hdf5.h>

#include <memory>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

struct File {
  hid_t id = H5I_INVALID_HID;
  ~File() {
    if (id >= 0) H5Fclose(id);
  }
};

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

struct Visit {
  std::vector<NamedArray>* out;
  std::shared_ptr<File> file;
  std::string path;
};

std::string typeName(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t bits = H5Tget_size(type) * 8;
  if (cls == H5T_FLOAT) return "float" + std::to_string(bits);
  const bool sign = H5Tget_sign(type) == H5T_SGN_2;
  return std::string(sign ? "int" : "uint") + std::to_string(bits);
}

template <class T>
Status readAll(const std::shared_ptr<File>& file, const std::string& name, const std::string& path, hid_t mem_type,
               std::vector<T>& out, std::int64_t count) {
  Handle ds{H5Dopen2(file->id, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) return Error::format("dataset " + name + " cannot be opened", path);
  out.resize(static_cast<std::size_t>(count));
  if (count > 0 && H5Dread(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    return Error::format("dataset " + name + " cannot be read (corrupt or an unsupported filter)", path);
  return Ok{};
}

herr_t visitLink(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* v = static_cast<Visit*>(data);
  if (info->type != H5L_TYPE_HARD) return 0;
  Handle obj{H5Oopen(group, name, H5P_DEFAULT), H5Oclose};
  if (obj.id < 0 || H5Iget_type(obj.id) != H5I_DATASET) return 0;
  Handle type{H5Dget_type(obj.id), H5Tclose};
  const H5T_class_t cls = H5Tget_class(type.id);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) return 0;
  Handle space{H5Dget_space(obj.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) return 0;
  hsize_t dims[2] = {1, 1};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  NamedArray a;
  a.name = std::string("/") + name;
  a.type = typeName(type.id);
  a.d0 = static_cast<std::int64_t>(dims[0]);
  a.d1 = rank == 2 ? static_cast<std::int64_t>(dims[1]) : 1;
  a.integer = cls == H5T_INTEGER;
  const std::int64_t count = a.d0 * a.d1;
  auto file = v->file;
  const std::string dname = a.name, path = v->path;
  a.load = [file, dname, path, count](std::vector<double>& out) {
    return readAll(file, dname, path, H5T_NATIVE_DOUBLE, out, count);
  };
  if (a.integer)
    a.load_int = [file, dname, path, count](std::vector<std::int64_t>& out) {
      return readAll(file, dname, path, H5T_NATIVE_INT64, out, count);
    };
  v->out->push_back(std::move(a));
  return 0;
}

Result<std::unique_ptr<LogReader>> openHdf5(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as values, not printed
  auto file = std::make_shared<File>();
  file->id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file->id < 0) return Error::format("not a readable HDF5 file (corrupt or truncated?)", path);
  std::vector<NamedArray> arrays;
  Visit v{&arrays, file, path};
  if (H5Lvisit(file->id, H5_INDEX_NAME, H5_ITER_INC, visitLink, &v) < 0)
    return Error::format("the HDF5 file's groups cannot be read (corrupt?)", path);
  return arrayReader(std::move(arrays), path, "dataset");
}

}  // namespace

std::unique_ptr<LogReader> hdf5Reader(const std::string& path) {
  return lazyReader([path] { return openHdf5(path); });
}

}  // namespace allanite::detail
