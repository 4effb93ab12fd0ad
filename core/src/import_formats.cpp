// The input formats besides delimited text: the one list the importer asks (see
// import_internal.hpp), and the binary readers: raw little-endian samples and NumPy .npy.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "import_internal.hpp"
#include "import_text.hpp"
#include "log_reader.hpp"

namespace allanite {

std::optional<RawFormat> parseRawFormat(std::string_view spec) {
  RawFormat f;
  const auto colon = spec.find(':');
  const std::string_view type = spec.substr(0, colon);
  if (type == "f32") f.type = RawType::F32;
  else if (type == "f64") f.type = RawType::F64;
  else if (type == "i16") f.type = RawType::I16;
  else if (type == "i32") f.type = RawType::I32;
  else return std::nullopt;
  if (colon != std::string_view::npos) {
    const std::string_view n = spec.substr(colon + 1);
    if (n.empty() || n.size() > 4) return std::nullopt;
    int c = 0;
    for (char ch : n) {
      if (ch < '0' || ch > '9') return std::nullopt;
      c = c * 10 + (ch - '0');
    }
    if (c < 1 || c > 1024) return std::nullopt;
    f.columns = c;
  }
  return f;
}

std::string rawFormatName(const RawFormat& f) {
  const char* t = f.type == RawType::F32 ? "f32" : f.type == RawType::F64 ? "f64" : f.type == RawType::I16 ? "i16" : "i32";
  return std::string(t) + ":" + std::to_string(f.columns);
}

namespace detail {
namespace {

static_assert(std::endian::native == std::endian::little, "the binary readers assume a little-endian host");

enum class Elem { F32, F64, I16, I32, I64 };
int elemSize(Elem e) { return e == Elem::F32 || e == Elem::I32 ? 4 : e == Elem::F64 || e == Elem::I64 ? 8 : 2; }

// Where the samples are in a binary file.
struct BinaryLayout {
  Elem elem = Elem::F32;
  std::int64_t columns = 1;
  std::int64_t offset = 0;        // byte offset of the first sample
  std::int64_t rows = 0;
  bool column_major = false;      // .npy fortran_order: each column contiguous
  std::string format;             // summary "encoding": "raw f32:6", "npy <f8"
};

Error ioError(const std::string& path, const std::string& what) { return Error::io(what, path); }

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

Result<std::int64_t> openBinary(const std::string& path, Fd& fd) {
  struct stat sb {};
  if (::stat(path.c_str(), &sb) != 0)
    return ioError(path, errno == ENOENT ? "no such file" : std::string("cannot access the file: ") + std::strerror(errno));
  if (S_ISDIR(sb.st_mode)) return ioError(path, "is a directory, not a file");
  fd.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd.fd < 0) return ioError(path, std::string("cannot open the file: ") + std::strerror(errno));
  return static_cast<std::int64_t>(sb.st_size);
}

bool preadAll(int fd, char* dst, std::size_t n, std::int64_t at) {
  while (n > 0) {
    const ssize_t r = ::pread(fd, dst, n, at);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    dst += r;
    at += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// Converts `rows` rows of interleaved samples (row stride `columns`) of column c into out.
template <class T>
void convertColumn(const char* src, std::int64_t rows, std::int64_t columns, std::int64_t c, double* out) {
  const std::size_t stride = static_cast<std::size_t>(columns) * sizeof(T);
  const char* p = src + static_cast<std::size_t>(c) * sizeof(T);
  for (std::int64_t i = 0; i < rows; ++i, p += stride) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

void convert(Elem e, const char* src, std::int64_t rows, std::int64_t columns, std::int64_t c, double* out) {
  switch (e) {
    case Elem::F32: convertColumn<float>(src, rows, columns, c, out); break;
    case Elem::F64: convertColumn<double>(src, rows, columns, c, out); break;
    case Elem::I16: convertColumn<std::int16_t>(src, rows, columns, c, out); break;
    case Elem::I32: convertColumn<std::int32_t>(src, rows, columns, c, out); break;
    case Elem::I64: convertColumn<std::int64_t>(src, rows, columns, c, out); break;
  }
}

// Reads block after block of whole rows (a 4 MiB buffer, allocated once) and hands each to
// `use(rows_in_block, bytes, first_row)`; false from use stops. Column-major files are read
// column by column (use gets one column's block then: columns = 1, and the column index).
template <class Use>
std::optional<Error> forEachBlock(int fd, const BinaryLayout& B, const std::string& path, Use&& use) {
  const std::int64_t es = elemSize(B.elem);
  const std::int64_t row_bytes = es * (B.column_major ? 1 : B.columns);
  const std::int64_t block_rows = std::max<std::int64_t>(1, (std::int64_t{4} << 20) / row_bytes);
  std::vector<char> buf(static_cast<std::size_t>(block_rows * row_bytes));
  const std::int64_t passes = B.column_major ? B.columns : 1;
  for (std::int64_t col = 0; col < passes; ++col) {
    const std::int64_t base = B.offset + col * B.rows * es;
    for (std::int64_t r = 0; r < B.rows; r += block_rows) {
      const std::int64_t n = std::min(block_rows, B.rows - r);
      if (!preadAll(fd, buf.data(), static_cast<std::size_t>(n * row_bytes), base + r * row_bytes))
        return ioError(path, "read error (the file is shorter than its header says?)");
      if (!use(n, static_cast<const char*>(buf.data()), r, col)) return Error::cancelled(path);
    }
  }
  return std::nullopt;
}

std::vector<std::string> columnNames(std::int64_t n) {
  std::vector<std::string> names;
  for (std::int64_t k = 0; k < n; ++k) names.push_back("col" + std::to_string(k + 1));
  return names;
}

Result<ImportResult> readBinary(const std::string& path, const BinaryLayout& B, std::int64_t bytes,
                                const ImportOptions& opt, const ProgressFn& progress) {
  Fd fd;
  auto size = openBinary(path, fd);
  if (!size) return size.error();
  if (B.rows == 0) return Error::layout("the file has no samples", path);
  ImportedColumns cols;
  cols.names = columnNames(B.columns);
  cols.axes.resize(static_cast<std::size_t>(B.columns));
  for (auto& a : cols.axes) {
    a.reserve(static_cast<std::size_t>(B.rows));
#ifdef MADV_HUGEPAGE
    const std::size_t nb = static_cast<std::size_t>(B.rows) * sizeof(double);
    if (nb >= (std::size_t{4} << 20)) {
      auto b = (reinterpret_cast<std::uintptr_t>(a.data()) + 4095) & ~std::uintptr_t{4095};
      auto e = reinterpret_cast<std::uintptr_t>(a.data() + B.rows) & ~std::uintptr_t{4095};
      if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
    }
#endif
    a.resize(static_cast<std::size_t>(B.rows));
  }
  const double total = static_cast<double>(B.rows * (B.column_major ? B.columns : 1));
  double done = 0;
  auto err = forEachBlock(fd.fd, B, path, [&](std::int64_t n, const char* data, std::int64_t first, std::int64_t col) {
    if (B.column_major) {
      convert(B.elem, data, n, 1, 0, cols.axes[static_cast<std::size_t>(col)].data() + first);
    } else {
      for (std::int64_t c = 0; c < B.columns; ++c)
        convert(B.elem, data, n, B.columns, c, cols.axes[static_cast<std::size_t>(c)].data() + first);
    }
    done += static_cast<double>(n);
    return reportProgress(progress, 0.9 * done / total);
  });
  if (err) return *err;
  ImportSummary s;
  s.path = path;
  s.bytes = bytes;
  s.encoding = B.format;
  auto res = importColumns(std::move(cols), opt, std::move(s));
  if (res) reportProgress(progress, 1.0);
  return res;
}

Status streamBinary(const std::string& path, const BinaryLayout& B, std::int64_t bytes, const ImportOptions& opt,
                    const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary_out,
                    const ProgressFn& progress) {
  if (B.column_major)
    return Error::usage("a column-major (Fortran-order) .npy file cannot be streamed; import it whole", path);
  if (!opt.rate_hz) return Error::time("no time stamps in the file; give --rate HZ", path);
  if (B.rows == 0) return Error::layout("the file has no samples", path);
  Fd fd;
  auto size = openBinary(path, fd);
  if (!size) return size.error();
  Layout L;
  L.names = columnNames(B.columns);
  L.nfields = static_cast<int>(B.columns);
  std::vector<std::size_t> picked;
  if (opt.columns.empty()) {
    for (std::int64_t k = 0; k < B.columns; ++k) picked.push_back(static_cast<std::size_t>(k));
  } else {
    for (const auto& spec : opt.columns) {
      auto it = std::find(L.names.begin(), L.names.end(), spec);
      std::size_t k = it != L.names.end() ? static_cast<std::size_t>(it - L.names.begin()) : L.names.size();
      if (it == L.names.end() && !spec.empty() && spec.size() < 6 &&
          std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        const auto idx = static_cast<std::size_t>(std::stoul(spec));
        if (idx >= 1 && idx <= L.names.size()) k = idx - 1;
      }
      if (k >= L.names.size())
        return Error::layout("no column '" + spec + "' (the file has " + std::to_string(B.columns) +
                                 " columns)", path);
      picked.push_back(k);
    }
  }
  for (std::size_t k : picked) L.axis_cols.push_back(static_cast<int>(k));
  if (auto err = assignAxisFactors(opt, L, path)) return *err;
  const double tau0 = 1.0 / *opt.rate_hz;
  const std::size_t na = picked.size();
  std::vector<std::vector<std::unique_ptr<SignalCheck>>> checks(na);
  for (auto& c : checks) c = makeSignalChecks(opt);
  std::vector<std::vector<double>> cols(na);
  std::vector<std::string_view> names;
  for (std::size_t k : picked) names.push_back(L.names[k]);
  std::int64_t delivered = 0;
  auto err = forEachBlock(fd.fd, B, path, [&](std::int64_t n, const char* data, std::int64_t first, std::int64_t) {
    StreamChunk ch;
    ch.first_sample = first;
    ch.first_line = first + 1;
    ch.tau0 = tau0;
    ch.axis_names = names;
    for (std::size_t j = 0; j < na; ++j) {
      auto& v = cols[j];
      v.resize(static_cast<std::size_t>(n));
      convert(B.elem, data, n, B.columns, static_cast<std::int64_t>(picked[j]), v.data());
      if (L.factors[j] != 1.0)
        for (double& x : v) x *= L.factors[j];
      for (std::int64_t i = 0; i < n; ++i)
        if (!std::isfinite(v[static_cast<std::size_t>(i)])) return false;
      for (auto& c : checks[j]) c->add(v.data(), n);
      ch.axes.emplace_back(v.data(), v.size());
    }
    delivered += n;
    if (!sink(ch)) return false;
    return reportProgress(progress, 0.99 * static_cast<double>(delivered) / static_cast<double>(B.rows));
  });
  if (err) {
    if (err->code == ErrorCode::Cancelled && delivered < B.rows) {
      // a non-finite value stops the stream too: say so rather than "cancelled"
      for (const auto& v : cols)
        for (std::size_t i = 0; i < v.size(); ++i)
          if (!std::isfinite(v[i]))
            return Error::number("a non-finite value (NaN or infinity) in the samples", path, delivered + static_cast<std::int64_t>(i) + 1);
    }
    return *err;
  }
  if (summary_out) {
    ImportSummary s;
    s.path = path;
    s.bytes = bytes;
    s.encoding = B.format;
    s.kind = opt.kind;
    s.column_names = L.names;
    for (std::size_t j = 0; j < na; ++j) {
      s.axis_names.push_back(std::string(names[j]));
      s.axis_units.push_back(L.units[j]);
      s.axis_factors.push_back(L.factors[j]);
    }
    s.first_data_line = 1;
    s.lines = s.rows_read = B.rows;
    s.tau0 = tau0;
    s.rate_hz = *opt.rate_hz;
    s.rate_from_option = true;
    s.duration = static_cast<double>(B.rows) * tau0;
    s.runs = 1;
    for (std::size_t j = 0; j < na; ++j)
      for (auto& c : checks[j]) c->report({s.axis_names[j], L.factors[j], 0, true, tau0, opt.kind}, s);
    *summary_out = std::move(s);
  }
  reportProgress(progress, 1.0);
  return Ok{};
}

// ---- raw little-endian samples (--raw TYPE:COLUMNS) ----------------------------------------

Result<BinaryLayout> rawLayout(const std::string& path, const ImportOptions& opt, std::int64_t* bytes) {
  Fd fd;
  auto size = openBinary(path, fd);
  if (!size) return size.error();
  *bytes = size.value();
  const RawFormat& f = *opt.raw;
  BinaryLayout B;
  B.elem = f.type == RawType::F32 ? Elem::F32 : f.type == RawType::F64 ? Elem::F64 : f.type == RawType::I16 ? Elem::I16
                                                                                                              : Elem::I32;
  B.columns = f.columns;
  B.format = "raw " + rawFormatName(f);
  const std::int64_t row = elemSize(B.elem) * B.columns;
  if (size.value() % row != 0)
    return Error::layout("the file size (" + std::to_string(size.value()) + " bytes) is not a whole number of " +
                             rawFormatName(f) + " rows (" + std::to_string(row) + " bytes each)", path);
  B.rows = size.value() / row;
  return B;
}

bool rawClaims(const std::string&, std::string_view, const ImportOptions& opt) { return opt.raw.has_value(); }

Result<ImportResult> rawRead(const std::string& path, const ImportOptions& opt, const ProgressFn& progress) {
  std::int64_t bytes = 0;
  auto B = rawLayout(path, opt, &bytes);
  if (!B) return B.error();
  return readBinary(path, B.value(), bytes, opt, progress);
}

Status rawStream(const std::string& path, const ImportOptions& opt, const std::function<bool(const StreamChunk&)>& sink,
                 ImportSummary* summary, const ProgressFn& progress) {
  std::int64_t bytes = 0;
  auto B = rawLayout(path, opt, &bytes);
  if (!B) return B.error();
  return streamBinary(path, B.value(), bytes, opt, sink, summary, progress);
}

// ---- NumPy .npy (format versions 1-3; numpy.lib.format) -------------------------------------

constexpr std::string_view kNpyMagic = "\x93NUMPY";

bool npyClaims(const std::string&, std::string_view head, const ImportOptions& opt) {
  return !opt.raw && head.substr(0, kNpyMagic.size()) == kNpyMagic;
}

// The value of 'key' in the header dict (a Python literal), trimmed; empty when absent.
std::string_view npyField(std::string_view dict, std::string_view key) {
  for (char q : {'\'', '"'}) {
    const std::string k = std::string(1, q) + std::string(key) + std::string(1, q);
    auto at = dict.find(k);
    if (at == std::string_view::npos) continue;
    at = dict.find(':', at + k.size());
    if (at == std::string_view::npos) return {};
    std::size_t b = at + 1;
    while (b < dict.size() && dict[b] == ' ') ++b;
    std::size_t e = b;
    if (e < dict.size() && dict[e] == '(') {
      e = dict.find(')', e);
      return e == std::string_view::npos ? std::string_view{} : dict.substr(b, e + 1 - b);
    }
    if (e < dict.size() && (dict[e] == '\'' || dict[e] == '"')) {
      const char qq = dict[e];
      e = dict.find(qq, e + 1);
      return e == std::string_view::npos ? std::string_view{} : dict.substr(b + 1, e - b - 1);
    }
    while (e < dict.size() && dict[e] != ',' && dict[e] != '}') ++e;
    while (e > b && dict[e - 1] == ' ') --e;
    return dict.substr(b, e - b);
  }
  return {};
}

Result<BinaryLayout> npyLayout(const std::string& path, std::int64_t* bytes) {
  Fd fd;
  auto size = openBinary(path, fd);
  if (!size) return size.error();
  *bytes = size.value();
  auto bad = [&](const std::string& why) { return Error::layout("not a readable .npy file: " + why, path); };
  char pre[12];
  if (size.value() < 10 || !preadAll(fd.fd, pre, 10, 0)) return bad("too short");
  const int major = static_cast<unsigned char>(pre[6]);
  std::int64_t header_len = 0, header_at = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(pre[8]) | (static_cast<unsigned char>(pre[9]) << 8);
    header_at = 10;
  } else if (major == 2 || major == 3) {
    if (size.value() < 12 || !preadAll(fd.fd, pre, 12, 0)) return bad("too short");
    for (int i = 3; i >= 0; --i) header_len = (header_len << 8) | static_cast<unsigned char>(pre[8 + i]);
    header_at = 12;
  } else {
    return bad("format version " + std::to_string(major) + " is unknown");
  }
  if (header_len <= 0 || header_len > (1 << 20) || header_at + header_len > size.value()) return bad("bad header length");
  std::string dict(static_cast<std::size_t>(header_len), '\0');
  if (!preadAll(fd.fd, dict.data(), dict.size(), header_at)) return bad("cannot read the header");
  const std::string descr(npyField(dict, "descr"));
  BinaryLayout B;
  if (descr == "<f4") B.elem = Elem::F32;
  else if (descr == "<f8") B.elem = Elem::F64;
  else if (descr == "<i2") B.elem = Elem::I16;
  else if (descr == "<i4") B.elem = Elem::I32;
  else if (descr == "<i8") B.elem = Elem::I64;
  else
    return bad("element type '" + descr.substr(0, 40) +
               "' is not one of <f4, <f8, <i2, <i4, <i8 (little-endian floats or integers)");
  const std::string_view order = npyField(dict, "fortran_order");
  if (order != "False" && order != "True") return bad("no fortran_order");
  B.column_major = order == "True";
  std::string_view shape = npyField(dict, "shape");
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')') return bad("no shape");
  std::vector<std::int64_t> dims;
  {
    std::int64_t v = 0;
    bool in = false;
    for (char c : shape.substr(1, shape.size() - 2)) {
      if (c >= '0' && c <= '9') {
        if (v > (std::int64_t{1} << 50)) return bad("shape too large");
        v = v * 10 + (c - '0');
        in = true;
      } else if (c == ',') {
        if (in) dims.push_back(v);
        v = 0;
        in = false;
      } else if (c != ' ' && c != 'L') {
        return bad("malformed shape");
      }
    }
    if (in) dims.push_back(v);
  }
  if (dims.empty() || dims.size() > 2) return bad("a 1-D or 2-D array (rows x columns) is needed");
  B.rows = dims[0];
  B.columns = dims.size() == 2 ? dims[1] : 1;
  if (B.columns < 1 || B.columns > 1024) return bad("between 1 and 1024 columns are needed");
  if (dims.size() == 1) B.column_major = false;
  B.offset = header_at + header_len;
  B.format = "npy " + descr;
  if (B.offset + B.rows * B.columns * elemSize(B.elem) > size.value()) return bad("the file is shorter than its shape");
  return B;
}

Result<ImportResult> npyRead(const std::string& path, const ImportOptions& opt, const ProgressFn& progress) {
  std::int64_t bytes = 0;
  auto B = npyLayout(path, &bytes);
  if (!B) return B.error();
  return readBinary(path, B.value(), bytes, opt, progress);
}

Status npyStream(const std::string& path, const ImportOptions& opt, const std::function<bool(const StreamChunk&)>& sink,
                 ImportSummary* summary, const ProgressFn& progress) {
  std::int64_t bytes = 0;
  auto B = npyLayout(path, &bytes);
  if (!B) return B.error();
  return streamBinary(path, B.value(), bytes, opt, sink, summary, progress);
}

}  // namespace

const std::vector<FormatReader>& formatReaders() {
  // First claim wins; delimited text (plain or .gz) is the fallback when none claims a file.
  static const std::vector<FormatReader> kReaders = {
      {"raw binary", rawClaims, rawRead, rawStream},
      {"NumPy .npy", npyClaims, npyRead, npyStream},
      {"binary log (ROS bag, MCAP, HDF5, MAT)", logClaims, logRead, logStream},  // log_import.cpp
  };
  return kReaders;
}

const FormatReader* findFormatReader(const std::string& path, std::string_view head, const ImportOptions& options) {
  for (const auto& r : formatReaders())
    if (r.claims(path, head, options)) return &r;
  return nullptr;
}

}  // namespace detail
}  // namespace allanite
