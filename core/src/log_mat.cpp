// MATLAB .mat reader (libmatio: v5, v7 compressed and v7.3/HDF5 files): every real numeric
// variable of rank 1 or 2 (double, single, integer classes), columns converted from MATLAB's
// column-major order.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <matio.h>

#include <memory>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

struct Mat {
  mat_t* m = nullptr;
  ~Mat() {
    if (m) Mat_Close(m);
  }
};
struct Var {
  matvar_t* v = nullptr;
  ~Var() {
    if (v) Mat_VarFree(v);
  }
};

const char* className(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    default: return nullptr;
  }
}

template <class T, class Out>
void convert(const void* data, std::size_t n, std::size_t d0, std::size_t d1, std::vector<Out>& out) {
  const T* p = static_cast<const T*>(data);
  out.resize(n);
  for (std::size_t j = 0; j < d1; ++j)
    for (std::size_t i = 0; i < d0; ++i) out[i * d1 + j] = static_cast<Out>(p[i + j * d0]);
}

// Reads variable `name` whole into row-major `out`.
template <class Out>
Status readVar(const std::string& path, const std::string& name, std::vector<Out>& out) {
  Mat mat{Mat_Open(path.c_str(), MAT_ACC_RDONLY)};
  if (!mat.m) return Error::format("not a readable MAT file", path);
  Var var{Mat_VarRead(mat.m, name.c_str())};
  if (!var.v || !var.v->data)
    return Error::format("variable " + name + " cannot be read (corrupt or truncated?)", path);
  const std::size_t d0 = var.v->dims[0], d1 = var.v->rank >= 2 ? var.v->dims[1] : 1;
  if (!className(var.v->class_type)) return Error::format("variable " + name + " is not numeric", path);
  std::size_t n = 0, bytes = 0;
  const std::size_t size = Mat_SizeOfClass(var.v->class_type);
  // A corrupt file may claim more values than it holds: check before reading any of them.
  if (__builtin_mul_overflow(d0, d1, &n) || size == 0 || __builtin_mul_overflow(n, size, &bytes) ||
      var.v->nbytes < bytes)
    return Error::format("variable " + name + " holds fewer values than its size", path);
  const void* p = var.v->data;
  switch (var.v->class_type) {
    case MAT_C_DOUBLE: convert<double>(p, n, d0, d1, out); break;
    case MAT_C_SINGLE: convert<float>(p, n, d0, d1, out); break;
    case MAT_C_INT8: convert<std::int8_t>(p, n, d0, d1, out); break;
    case MAT_C_UINT8: convert<std::uint8_t>(p, n, d0, d1, out); break;
    case MAT_C_INT16: convert<std::int16_t>(p, n, d0, d1, out); break;
    case MAT_C_UINT16: convert<std::uint16_t>(p, n, d0, d1, out); break;
    case MAT_C_INT32: convert<std::int32_t>(p, n, d0, d1, out); break;
    case MAT_C_UINT32: convert<std::uint32_t>(p, n, d0, d1, out); break;
    case MAT_C_INT64: convert<std::int64_t>(p, n, d0, d1, out); break;
    case MAT_C_UINT64: convert<std::uint64_t>(p, n, d0, d1, out); break;
    default: return Error::format("variable " + name + " is not numeric", path);
  }
  return Ok{};
}

Result<std::unique_ptr<LogReader>> openMat(const std::string& path) {
  Mat mat{Mat_Open(path.c_str(), MAT_ACC_RDONLY)};
  if (!mat.m) return Error::format("not a readable MAT file (corrupt or truncated?)", path);
  std::vector<NamedArray> arrays;
  for (;;) {
    Var info{Mat_VarReadNextInfo(mat.m)};
    if (!info.v) break;
    const char* cls = className(info.v->class_type);
    if (!cls || info.v->isComplex || info.v->rank < 1 || info.v->rank > 2 || !info.v->name) continue;
    NamedArray a;
    a.name = info.v->name;
    a.type = cls;
    a.d0 = static_cast<std::int64_t>(info.v->dims[0]);
    a.d1 = info.v->rank == 2 ? static_cast<std::int64_t>(info.v->dims[1]) : 1;
    a.integer = info.v->class_type != MAT_C_DOUBLE && info.v->class_type != MAT_C_SINGLE;
    const std::string name = a.name;
    a.load = [path, name](std::vector<double>& out) { return readVar(path, name, out); };
    if (a.integer) a.load_int = [path, name](std::vector<std::int64_t>& out) { return readVar(path, name, out); };
    arrays.push_back(std::move(a));
  }
  return arrayReader(std::move(arrays), path, "variable");
}

}  // namespace

std::unique_ptr<LogReader> matReader(const std::string& path) {
  return lazyReader([path] { return openMat(path); });
}

}  // namespace allanite::detail
