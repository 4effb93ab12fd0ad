// MATLAB .mat reader (libmatio: v5, v7 compressed and v7.3/HDF5 files): every real numeric
// variable of rank 1 or 2 (double, single, integer classes), columns converted from MATLAB's
// column-major order.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <hdf5.h>
#include <matio.h>
#include <zlib.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <span>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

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

// How many values a MAT v5 file's numeric variable `want` holds (matio fills a variable whose
// dimensions claim more values than its data element holds with whatever memory held): the values
// of the real part's data element, uncompressed or zlib-compressed (v7). Only the variable asked
// for is inflated to its end; the others are skipped after their name. nullopt when not found.
class Mat5Held {
 public:
  // `f`: the file (any position), `swap`: its endian indicator says the other byte order.
  static std::optional<std::uint64_t> of(std::FILE* f, bool swap, const std::string& want) {
    Mat5Held h(want);
    h.swap_ = swap;
    if (std::fseek(f, 128, SEEK_SET) == 0) h.scan(f);
    return h.found_;
  }

 private:
  explicit Mat5Held(const std::string& want) : want_(want) {}
  static constexpr std::uint32_t kMiMatrix = 14, kMiCompressed = 15;
  static constexpr std::size_t kHead = 65536;  // a matrix's sub-elements before its data fit here

  void scan(std::FILE* f) {
    std::vector<std::uint8_t> buf(kHead);
    while (!found_) {
      std::uint8_t tag[8];
      if (std::fread(tag, 1, 8, f) != 8) return;
      const std::uint32_t type = u32(tag), bytes = u32(tag + 4);
      const long start = std::ftell(f);
      if (type == kMiMatrix) {
        const std::size_t got = std::fread(buf.data(), 1, std::min<std::size_t>(bytes, kHead), f);
        std::fseek(f, 0, SEEK_END);
        const long end = std::ftell(f);
        // what the matrix holds is bounded by the file, whatever its tag claims
        const std::uint64_t body = std::min<std::uint64_t>(bytes, static_cast<std::uint64_t>(end - start));
        matrix(std::span<const std::uint8_t>(buf.data(), got), body);
      } else if (type == kMiCompressed) {
        compressed(f, bytes);
      }
      // uncompressed elements are padded to 8 bytes, compressed ones are not
      const std::uint64_t next = static_cast<std::uint64_t>(start) +
                                 (type == kMiCompressed ? bytes : (std::uint64_t{bytes} + 7) / 8 * 8);
      if (std::fseek(f, static_cast<long>(next), SEEK_SET) != 0) return;
    }
  }
  std::uint32_t u32(const std::uint8_t* p) const {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return swap_ ? __builtin_bswap32(v) : v;
  }
  static std::size_t typeSize(std::uint32_t t) {
    switch (t) {
      case 1: case 2: return 1;            // miINT8, miUINT8
      case 3: case 4: return 2;            // miINT16, miUINT16
      case 5: case 6: case 7: return 4;    // miINT32, miUINT32, miSINGLE
      case 9: case 12: case 13: return 8;  // miDOUBLE, miINT64, miUINT64
      default: return 0;
    }
  }
  // The sub-element at p (normal or small format): its type and payload; p moves to the next one.
  bool element(std::span<const std::uint8_t> in, std::size_t& p, std::uint32_t& type,
               std::span<const std::uint8_t>& data) const {
    if (p > in.size() || in.size() - p < 8) return false;
    const std::uint32_t tag = u32(&in[p]);
    if (tag >> 16) {  // small data element: size in the upper half, data in the next 4 bytes
      type = tag & 0xFFFF;
      if ((tag >> 16) > 4) return false;
      data = in.subspan(p + 4, tag >> 16);
      p += 8;
      return true;
    }
    type = tag;
    const std::size_t n = std::min<std::size_t>(u32(&in[p + 4]), in.size() - p - 8);
    data = in.subspan(p + 8, n);
    p += 8 + (n + 7) / 8 * 8;
    return true;
  }
  // Whether a matrix element whose first bytes are `head` is the numeric variable asked for; p is
  // then at its real part.
  bool wanted(std::span<const std::uint8_t> head, std::size_t& p) const {
    p = 0;
    std::uint32_t type = 0;
    std::span<const std::uint8_t> flags, dims, name;
    if (!element(head, p, type, flags) || flags.size() < 4) return false;
    const std::uint32_t cls = u32(flags.data()) & 0xFF;
    if (cls < 6 || cls > 15) return false;  // mxDOUBLE_CLASS .. mxUINT64_CLASS
    if (!element(head, p, type, dims) || !element(head, p, type, name)) return false;
    return std::string_view(reinterpret_cast<const char*>(name.data()), name.size()) == want_;
  }
  // A matrix element whose first bytes are `head` and whose payload is `body` bytes in all.
  void matrix(std::span<const std::uint8_t> head, std::uint64_t body) {
    std::size_t p = 0;
    if (!wanted(head, p)) return;
    if (p > head.size() || head.size() - p < 8) {
      found_ = 0;
      return;
    }
    const std::uint32_t tag = u32(&head[p]);
    std::uint32_t type = 0;
    std::uint64_t n = 0;
    if (tag >> 16) {
      type = tag & 0xFFFF;
      n = tag >> 16;
    } else {
      type = tag;
      n = std::min<std::uint64_t>(u32(&head[p + 4]), body > p + 8 ? body - p - 8 : 0);
    }
    const std::size_t size = typeSize(type);
    found_ = size ? n / size : 0;
  }
  // A compressed element of `bytes` at the file position: its head is inflated, and only when it is
  // the variable asked for the rest (into a sink), so that what it holds is bounded by what inflates.
  void compressed(std::FILE* f, std::uint32_t bytes) {
    z_stream s{};
    if (inflateInit(&s) != Z_OK) return;
    std::vector<std::uint8_t> in(65536), head(kHead + 8), sink(65536);
    std::size_t head_len = 0;
    std::uint64_t left = bytes;
    int rc = Z_OK;
    bool checked = false, is_wanted = false;
    while (rc == Z_OK) {
      if (s.avail_in == 0) {
        const std::size_t got = left ? std::fread(in.data(), 1, std::min<std::uint64_t>(left, in.size()), f) : 0;
        if (got == 0) break;
        left -= got;
        s.next_in = in.data();
        s.avail_in = static_cast<uInt>(got);
      }
      const bool keep = head_len < head.size();
      if (!keep && !checked) {
        checked = true;
        std::size_t p = 0;
        is_wanted = head_len >= 8 && u32(head.data()) == kMiMatrix &&
                    wanted(std::span<const std::uint8_t>(head.data() + 8, head_len - 8), p);
        if (!is_wanted) break;  // another variable: not inflated further
      }
      const std::size_t room = keep ? head.size() - head_len : sink.size();
      s.next_out = keep ? head.data() + head_len : sink.data();
      s.avail_out = static_cast<uInt>(room);
      rc = inflate(&s, Z_NO_FLUSH);
      if (keep) head_len += room - s.avail_out;
    }
    const std::uint64_t total = s.total_out;
    inflateEnd(&s);
    if (checked && !is_wanted) return;
    if (head_len < 8 || u32(head.data()) != kMiMatrix) return;
    const std::uint64_t body = std::min<std::uint64_t>(u32(&head[4]), total - 8);
    matrix(std::span<const std::uint8_t>(head.data() + 8, head_len - 8), body);
  }

  std::string want_;
  bool swap_ = false;
  std::optional<std::uint64_t> found_;
};

// A MAT file opened once per call: its 128-byte header read and checked once (text from
// "MATLAB" as formatOfHead knows it, then the endian indicator; matio would read anything else
// as a MAT v4 file, unsupported here, taking its garbage for sizes); matio opened on the very
// file checked (/proc/self/fd/N, not the path again); the same stream for Mat5Held.
class MatFile {
 public:
  MatFile() = default;
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;
  ~MatFile() {
    if (mat_) Mat_Close(mat_);
    if (f_) std::fclose(f_);
  }
  Status open(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // v7.3: libhdf5's errors come back through matio, unprinted
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) return Error::io(std::string("cannot open the file: ") + std::strerror(errno), path);
    char h[128];
    const bool full = std::fread(h, 1, sizeof h, f_) == sizeof h;
    if (!full || formatOfHead(std::string_view(h, sizeof h)) != LogFormat::Mat ||
        !((h[126] == 'I' && h[127] == 'M') || (h[126] == 'M' && h[127] == 'I')))
      return Error::format("not a MAT v5, v7 or v7.3 file (no MATLAB header of 128 bytes)", path);
    swap_ = h[126] == 'M';
    const std::string same = "/proc/self/fd/" + std::to_string(::fileno(f_));
    mat_ = Mat_Open(::access(same.c_str(), R_OK) == 0 ? same.c_str() : path.c_str(), MAT_ACC_RDONLY);
    if (!mat_) return Error::format("not a readable MAT file (corrupt or truncated?)", path);
    return Ok{};
  }
  [[nodiscard]] mat_t* mat() const { return mat_; }
  // What the v5/v7 data element of variable `name` holds (Mat5Held).
  std::optional<std::uint64_t> held(const std::string& name) const { return Mat5Held::of(f_, swap_, name); }

 private:
  std::FILE* f_ = nullptr;
  mat_t* mat_ = nullptr;
  bool swap_ = false;
};

template <class T, class Out>
void convert(const void* data, std::size_t d0, std::size_t d1, Out* out) {
  const T* p = static_cast<const T*>(data);
  for (std::size_t j = 0; j < d1; ++j)
    for (std::size_t i = 0; i < d0; ++i) out[i * d1 + j] = static_cast<Out>(p[i + j * d0]);
}

// Reads variable a (as listed) whole into row-major `out` (a.d0 * a.d1 values). matio reads a
// variable in one call: progress is reported around it (its reads keep runInChild's watchdog content).
template <class Out>
Status readVar(const std::string& path, const NamedArray& a, Out* out, const ChildProgress& progress) {
  const std::string& name = a.name;
  MatFile file;
  if (auto st = file.open(path); !st) return st;
  progress(0.05);
  Var var{Mat_VarRead(file.mat(), name.c_str())};
  if (!var.v || !var.v->data)
    return Error::format("variable " + name + " cannot be read (corrupt or truncated?)", path);
  progress(0.7);
  const std::size_t d0 = var.v->dims[0], d1 = var.v->rank >= 2 ? var.v->dims[1] : 1;
  if (!className(var.v->class_type)) return Error::format("variable " + name + " is not numeric", path);
  if (static_cast<std::int64_t>(d0) != a.d0 || static_cast<std::int64_t>(d1) != a.d1)
    return Error::format("variable " + name + " is " + std::to_string(d0) + "x" + std::to_string(d1) +
                             " when read but was listed as " + std::to_string(a.d0) + "x" + std::to_string(a.d1) +
                             " (corrupt?)", path);
  std::size_t n = 0, bytes = 0;
  const std::size_t size = Mat_SizeOfClass(var.v->class_type);
  // A corrupt file may claim more values than it holds: check before reading any of them.
  if (__builtin_mul_overflow(d0, d1, &n) || size == 0 || __builtin_mul_overflow(n, size, &bytes) ||
      var.v->nbytes < bytes)
    return Error::format("variable " + name + " holds fewer values than its size", path);
  // v5/v7: what the variable's data element holds (v7.3 is HDF5, which checks its own sizes)
  if (Mat_GetVersion(file.mat()) != MAT_FT_MAT73) {
    const auto held = file.held(name);
    if (held && *held < n)
      return Error::format("variable " + name + " is " + std::to_string(d0) + "x" + std::to_string(d1) + " but holds " +
                               std::to_string(*held) + " values (corrupt or truncated?)",
                           path);
    progress(0.9);
  }
  const void* p = var.v->data;
  switch (var.v->class_type) {
    case MAT_C_DOUBLE: convert<double>(p, d0, d1, out); break;
    case MAT_C_SINGLE: convert<float>(p, d0, d1, out); break;
    case MAT_C_INT8: convert<std::int8_t>(p, d0, d1, out); break;
    case MAT_C_UINT8: convert<std::uint8_t>(p, d0, d1, out); break;
    case MAT_C_INT16: convert<std::int16_t>(p, d0, d1, out); break;
    case MAT_C_UINT16: convert<std::uint16_t>(p, d0, d1, out); break;
    case MAT_C_INT32: convert<std::int32_t>(p, d0, d1, out); break;
    case MAT_C_UINT32: convert<std::uint32_t>(p, d0, d1, out); break;
    case MAT_C_INT64: convert<std::int64_t>(p, d0, d1, out); break;
    case MAT_C_UINT64: convert<std::uint64_t>(p, d0, d1, out); break;
    default: return Error::format("variable " + name + " is not numeric", path);
  }
  progress(1.0);
  return Ok{};
}

Result<std::vector<NamedArray>> listMat(const std::string& path) {
  MatFile file;
  if (auto st = file.open(path); !st) return st.error();
  std::vector<NamedArray> arrays;
  for (;;) {
    Var info{Mat_VarReadNextInfo(file.mat())};
    if (!info.v) break;
    const char* cls = className(info.v->class_type);
    if (!cls || info.v->isComplex || info.v->rank < 1 || info.v->rank > 2 || !info.v->name) continue;
    NamedArray a;
    a.name = info.v->name;
    a.type = cls;
    a.d0 = static_cast<std::int64_t>(info.v->dims[0]);
    a.d1 = info.v->rank == 2 ? static_cast<std::int64_t>(info.v->dims[1]) : 1;
    a.integer = info.v->class_type != MAT_C_DOUBLE && info.v->class_type != MAT_C_SINGLE;
    arrays.push_back(std::move(a));
  }
  return arrays;
}

}  // namespace

// libmatio reads v7.3 files through libhdf5, and either can crash on a corrupt file: every call
// runs in a child process (isolatedArrayReader, log_child.cpp).
std::unique_ptr<LogReader> matReader(const std::string& path) {
  ArrayLibrary lib;
  lib.name = "libmatio";
  lib.list = listMat;
  lib.read = [](const std::string& p, const NamedArray& a, double* out, const ChildProgress& progress) {
    return readVar(p, a, out, progress);
  };
  lib.read_int = [](const std::string& p, const NamedArray& a, std::int64_t* out, const ChildProgress& progress) {
    return readVar(p, a, out, progress);
  };
  return isolatedArrayReader(path, "variable", std::move(lib));
}

}  // namespace allanite::detail
