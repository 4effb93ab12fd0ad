// HDF5 reader (libhdf5, C API): every integer or floating-point dataset of rank 1 or 2 in the file,
// found by visiting all links, read as doubles (time stamps as 64-bit integers when stored so).
// libhdf5 can crash on a corrupt file, so it is only ever called in a child process
// (isolatedArrayReader, log_child.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <hdf5.h>

#include <algorithm>
#include <memory>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

std::string typeName(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t bits = H5Tget_size(type) * 8;
  if (cls == H5T_FLOAT) return "float" + std::to_string(bits);
  const bool sign = H5Tget_sign(type) == H5T_SGN_2;
  return std::string(sign ? "int" : "uint") + std::to_string(bits);
}

herr_t visitLink(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* out = static_cast<std::vector<NamedArray>*>(data);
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
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0) return 0;
  NamedArray a;
  a.name = std::string("/") + name;
  a.type = typeName(type.id);
  a.d0 = static_cast<std::int64_t>(dims[0]);
  a.d1 = rank == 2 ? static_cast<std::int64_t>(dims[1]) : 1;
  a.integer = cls == H5T_INTEGER;
  out->push_back(std::move(a));
  return 0;
}

Result<std::vector<NamedArray>> listHdf5(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as values, not printed
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) return Error::format("not a readable HDF5 file (corrupt or truncated?)", path);
  std::vector<NamedArray> arrays;
  if (H5Lvisit(file.id, H5_INDEX_NAME, H5_ITER_INC, visitLink, &arrays) < 0)
    return Error::format("the HDF5 file's groups cannot be read (corrupt?)", path);
  return arrays;
}

// Reads dataset a (as listed) into out as mem_type, in slabs of whole rows (whole chunks when the
// dataset is chunked), reporting progress after each.
template <class T>
Status readHdf5(const std::string& path, const NamedArray& a, hid_t mem_type, T* out, const ChildProgress& progress) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) return Error::format("not a readable HDF5 file (corrupt or truncated?)", path);
  Handle ds{H5Dopen2(file.id, a.name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) return Error::format("dataset " + a.name + " cannot be opened", path);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  hsize_t dims[2] = {1, 1};
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0 ||
      static_cast<std::int64_t>(dims[0]) != a.d0 || static_cast<std::int64_t>(rank == 2 ? dims[1] : 1) != a.d1)
    return Error::format("dataset " + a.name + " changed its size while being read", path);
  if (a.d0 == 0 || a.d1 == 0) return Ok{};
  const hsize_t cols = rank == 2 ? dims[1] : 1;
  // rows per slab: about 1 M values, a whole number of chunks
  hsize_t chunk_rows = 1;
  {
    Handle plist{H5Dget_create_plist(ds.id), H5Pclose};
    hsize_t chunk[2] = {1, 1};
    if (plist.id >= 0 && H5Pget_layout(plist.id) == H5D_CHUNKED && H5Pget_chunk(plist.id, 2, chunk) == rank &&
        chunk[0] > 0)
      chunk_rows = chunk[0];
  }
  hsize_t rows = std::max<hsize_t>(1, (hsize_t{1} << 20) / cols);
  rows = std::max(chunk_rows, rows / chunk_rows * chunk_rows);
  for (hsize_t r0 = 0; r0 < dims[0]; r0 += rows) {
    const hsize_t n = std::min(rows, dims[0] - r0);
    const hsize_t start[2] = {r0, 0}, count[2] = {n, cols};
    const hsize_t mem_count = n * cols;
    Handle mem{H5Screate_simple(1, &mem_count, nullptr), H5Sclose};
    if (mem.id < 0 || H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dread(ds.id, mem_type, mem.id, space.id, H5P_DEFAULT, out + r0 * cols) < 0)
      return Error::format("dataset " + a.name + " cannot be read (corrupt or an unsupported filter)", path);
    progress(static_cast<double>(r0 + n) / static_cast<double>(dims[0]));
  }
  return Ok{};
}

}  // namespace

std::unique_ptr<LogReader> hdf5Reader(const std::string& path) {
  ArrayLibrary lib;
  lib.name = "libhdf5";
  lib.list = listHdf5;
  lib.read = [](const std::string& p, const NamedArray& a, double* out, const ChildProgress& progress) {
    return readHdf5(p, a, H5T_NATIVE_DOUBLE, out, progress);
  };
  lib.read_int = [](const std::string& p, const NamedArray& a, std::int64_t* out, const ChildProgress& progress) {
    return readHdf5(p, a, H5T_NATIVE_INT64, out, progress);
  };
  return isolatedArrayReader(path, "dataset", std::move(lib));
}

}  // namespace allanite::detail
