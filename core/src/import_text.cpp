// SPDX-License-Identifier: GPL-3.0-or-later
#include "import_text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace allanite::detail {
namespace {

struct Line {
  std::string_view text;
  std::int64_t number = 0;
  std::size_t offset = 0;
};

bool isBlankChar(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (isBlankChar(s.front()) || s.front() == '\v' || s.front() == '\f')) s.remove_prefix(1);
  while (!s.empty() && (isBlankChar(s.back()) || s.back() == '\v' || s.back() == '\f')) s.remove_suffix(1);
  return s;
}

// "#", "//", "%" (after leading blanks). Returns the length of the marker, 0 if not a comment.
std::size_t commentMarker(std::string_view t) {
  if (t.empty()) return 0;
  if (t[0] == '#' || t[0] == '%') return 1;
  if (t.size() >= 2 && t[0] == '/' && t[1] == '/') return 2;
  return 0;
}

// Splits the lines of a sample. Stops before an unterminated last line unless `complete`.
std::vector<Line> sampleLines(std::string_view s, bool complete, std::size_t max_lines) {
  std::vector<Line> out;
  std::size_t i = 0;
  std::int64_t number = 1;
  while (i < s.size() && out.size() < max_lines) {
    std::size_t j = i;
    while (j < s.size() && s[j] != '\n' && s[j] != '\r') ++j;
    if (j == s.size() && !complete) break;
    out.push_back({s.substr(i, j - i), number++, i});
    if (j < s.size()) {
      if (s[j] == '\r' && j + 1 < s.size() && s[j + 1] == '\n') ++j;
      else if (s[j] == '\r' && j + 1 == s.size() && !complete) { out.pop_back(); break; }
      ++j;
    }
    i = j;
  }
  return out;
}

// Splits a line into trimmed, unquoted fields.
std::vector<std::string> splitFields(std::string_view line, char delim, bool whitespace) {
  std::vector<std::string> out;
  std::size_t i = 0;
  const std::size_t n = line.size();
  if (whitespace) {
    while (i < n) {
      while (i < n && isBlankChar(line[i])) ++i;
      if (i >= n) break;
      std::string f;
      if (line[i] == '"') {
        ++i;
        while (i < n) {
          if (line[i] == '"') {
            if (i + 1 < n && line[i + 1] == '"') { f += '"'; i += 2; continue; }
            ++i;
            break;
          }
          f += line[i++];
        }
        while (i < n && !isBlankChar(line[i])) f += line[i++];
      } else {
        while (i < n && !isBlankChar(line[i])) f += line[i++];
      }
      out.push_back(std::move(f));
    }
    return out;
  }
  for (;;) {
    std::size_t start = i;
    while (i < n && line[i] != delim && line[i] == ' ') ++i;
    std::string f;
    if (i < n && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < n) {
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') { f += '"'; i += 2; continue; }
          ++i;
          closed = true;
          break;
        }
        f += line[i++];
      }
      while (i < n && line[i] != delim) {
        if (!closed || !isBlankChar(line[i])) f += line[i];
        ++i;
      }
    } else {
      i = start;
      while (i < n && line[i] != delim) f += line[i++];
      f = std::string(trim(f));
    }
    out.push_back(std::move(f));
    if (i >= n) break;
    ++i;  // the delimiter
  }
  return out;
}

bool isNumber(std::string_view f, char point) {
  f = trim(f);
  if (f.empty()) return false;
  NumScan s = scanNumber(f.data(), f.data() + f.size(), point);
  return s.ok && s.end == f.data() + f.size();
}

int countNumeric(const std::vector<std::string>& fields, char point) {
  int k = 0;
  for (const auto& f : fields) k += isNumber(f, point) ? 1 : 0;
  return k;
}

std::string lower(std::string_view s) {
  std::string o(s);
  for (auto& c : o)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return o;
}

bool looksLikeTimeName(std::string_view name) {
  std::string n = lower(trim(name));
  while (!n.empty() && (n[0] == '#' || n[0] == ' ' || n[0] == '%')) n.erase(0, 1);
  if (n.empty()) return false;
  auto starts = [&](std::string_view p) { return n.compare(0, p.size(), p) == 0; };
  if (n == "t" || n == "ts" || n == "sec" || n == "seconds" || n == "stamp") return true;
  if (starts("time") || starts("timestamp") || starts("tick") || n.find("stamp") != std::string::npos || starts("t[") || starts("t (") || starts("t(") || starts("t_") ||
      starts("t ["))
    return true;
  return false;
}

// The time unit named in a column name: "time_ns", "#timestamp [ns]", "t (ms)".
std::optional<TimeUnit> unitFromName(std::string_view name) {
  std::string n = lower(name);
  std::vector<std::string> tokens;
  std::string cur;
  for (std::size_t i = 0; i < n.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(n[i]);
    bool word = std::isalnum(c) || c >= 0x80;
    if (word) cur += static_cast<char>(c);
    if (!word || i + 1 == n.size()) {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
    }
  }
  for (std::size_t i = 1; i < tokens.size(); ++i) {
    if (auto u = parseTimeUnit(tokens[i])) return u;
  }
  return std::nullopt;
}

bool isValidUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) return false;
    for (int k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    if (len == 2 && c < 0xC2) return false;
    i += static_cast<std::size_t>(len);
  }
  return true;
}

Error makeError(ErrorCode code, std::string message, const std::string& path, std::int64_t line = 0,
                std::int64_t column = 0) {
  return Error{code, std::move(message), path, line, column};
}

}  // namespace

std::string toUtf8(std::string_view text, bool* converted) {
  if (converted) *converted = false;
  if (isValidUtf8(text)) return std::string(text);
  if (converted) *converted = true;
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::optional<std::string> utf16ToUtf8(std::string_view b, bool le) {
  std::string out;
  out.reserve(b.size() / 2);
  auto unit = [&](std::size_t i) {
    auto lo = static_cast<unsigned char>(b[i]), hi = static_cast<unsigned char>(b[i + 1]);
    return le ? static_cast<std::uint32_t>(lo | (hi << 8)) : static_cast<std::uint32_t>(hi | (lo << 8));
  };
  std::size_t i = 0;
  while (i + 1 < b.size()) {
    std::uint32_t u = unit(i);
    i += 2;
    if (u >= 0xD800 && u < 0xDC00) {
      if (i + 1 >= b.size()) return std::nullopt;
      std::uint32_t v = unit(i);
      if (v < 0xDC00 || v >= 0xE000) return std::nullopt;
      i += 2;
      u = 0x10000 + ((u - 0xD800) << 10) + (v - 0xDC00);
    } else if (u >= 0xDC00 && u < 0xE000) {
      return std::nullopt;
    }
    if (u == 0) return std::nullopt;  // NUL in text: binary
    if (u < 0x80) {
      out += static_cast<char>(u);
    } else if (u < 0x800) {
      out += static_cast<char>(0xC0 | (u >> 6));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else if (u < 0x10000) {
      out += static_cast<char>(0xE0 | (u >> 12));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (u >> 18));
      out += static_cast<char>(0x80 | ((u >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    }
  }
  if (i != b.size()) return std::nullopt;  // odd byte count
  return out;
}

std::int64_t countLines(const char* p, const char* end) {
  const auto n = static_cast<std::size_t>(end - p);
  // Counts '\n' and '\r' bytes eight at a time (SWAR: a byte equal to c becomes a zero byte of
  // w ^ c*0x01..01, and zero bytes are found with the classic carry-free test).
  constexpr std::uint64_t kOnes = 0x0101010101010101ull, kLow7 = 0x7F7F7F7F7F7F7F7Full;
  auto zeroBytes = [](std::uint64_t x) { return ~(((x & kLow7) + kLow7) | x | kLow7); };
  std::int64_t nl = 0, cr = 0;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    // 0x80 per matching byte -> 0x01 per byte -> their sum in the top byte (no popcnt needed)
    nl += static_cast<std::int64_t>(((zeroBytes(w ^ (kOnes * '\n')) >> 7) * kOnes) >> 56);
    cr += static_cast<std::int64_t>(((zeroBytes(w ^ (kOnes * '\r')) >> 7) * kOnes) >> 56);
  }
  for (; i < n; ++i) {
    nl += p[i] == '\n';
    cr += p[i] == '\r';
  }
  if (cr == 0) return nl;
  std::int64_t lines = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (p[k] == '\n') ++lines;
    else if (p[k] == '\r' && !(k + 1 < n && p[k + 1] == '\n')) ++lines;
  }
  return lines;
}

const char* nextLineStart(const char* p, const char* end) {
  while (p < end && *p != '\n' && *p != '\r') ++p;
  if (p < end && *p == '\r') {
    ++p;
    if (p < end && *p == '\n') ++p;
    return p;
  }
  if (p < end) ++p;
  return p;
}

void RegionState::reset(const Layout& layout, std::int64_t first_line) {
  *this = RegionState{};
  line = first_line;
  frac_digits.assign(static_cast<std::size_t>(layout.axes()), 0);
  exponent.assign(static_cast<std::size_t>(layout.axes()), 0);
}

std::int64_t RegionState::lineOfRow(std::int64_t row) const {
  auto it = std::upper_bound(jumps.begin(), jumps.end(), row,
                             [](std::int64_t r, const LineJump& j) { return r < j.row; });
  if (it == jumps.begin()) return 0;
  --it;
  return it->line + (row - it->row);
}

// ---- layout detection, one step per function -------------------------------------------------

namespace {

// Binary junk: NUL or other control bytes in the sample.
std::optional<Error> checkText(std::string_view sample, const std::string& path) {
  std::int64_t line = 1, col = 1;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(sample[i]);
    if (c == '\n' || (c == '\r' && !(i + 1 < sample.size() && sample[i + 1] == '\n'))) {
      ++line;
      col = 1;
      continue;
    }
    if (c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f') {
      char hex[8];
      static const char* digits = "0123456789abcdef";
      hex[0] = '0'; hex[1] = 'x'; hex[2] = digits[c >> 4]; hex[3] = digits[c & 15]; hex[4] = 0;
      return makeError(ErrorCode::Encoding,
                       std::string("binary data (byte ") + hex + "): not a text file" +
                           (c == 0 ? " (UTF-16 text needs a byte-order mark)" : ""), path, line, col);
    }
    ++col;
  }
  return std::nullopt;
}

// The sample's lines and which of them hold content (neither blank nor comment).
struct SampleLines {
  std::vector<Line> lines;
  std::vector<const Line*> content;
  std::vector<const Line*> tail;  // the last (up to 20) content lines
};

Result<SampleLines> splitSample(std::string_view sample, bool complete, const std::string& path) {
  SampleLines S;
  S.lines = sampleLines(sample, complete, 4000);
  for (const auto& ln : S.lines)
    if (static_cast<std::int64_t>(ln.text.size()) > kMaxLineLength)
      return makeError(ErrorCode::Layout, "line longer than 1 MiB", path, ln.number);
  if (S.lines.empty() && !sample.empty() && !complete)
    return makeError(ErrorCode::Layout, "line longer than 1 MiB", path, 1);
  std::int64_t n_comment = 0;
  for (const auto& ln : S.lines) {
    auto t = trim(ln.text);
    if (t.empty()) continue;
    if (commentMarker(t)) ++n_comment;
    else S.content.push_back(&ln);
  }
  if (S.content.empty()) {
    if (!complete) return makeError(ErrorCode::Layout, "no data in the first lines of the file", path);
    if (sample.empty()) return makeError(ErrorCode::Layout, "the file is empty", path);
    if (n_comment == 0) return makeError(ErrorCode::Layout, "the file has only blank lines", path);
    return makeError(ErrorCode::Layout, "the file has only comment lines, no data", path,
                     S.lines.empty() ? 0 : S.lines.back().number);
  }
  const std::size_t tail_n = std::min<std::size_t>(20, S.content.size());
  S.tail.assign(S.content.end() - static_cast<std::ptrdiff_t>(tail_n), S.content.end());
  return S;
}

// The most common of the counts and how often it occurs (ties: the first, or with `last_tie`
// the largest count).
std::pair<int, std::size_t> mostCommon(std::vector<int> counts, bool last_tie) {
  std::sort(counts.begin(), counts.end());
  int best = counts.empty() ? -1 : counts[0];
  std::size_t best_n = 0;
  for (std::size_t i = 0; i < counts.size();) {
    std::size_t j = i;
    while (j < counts.size() && counts[j] == counts[i]) ++j;
    if (j - i > best_n || (last_tie && j - i == best_n)) {
      best_n = j - i;
      best = counts[i];
    }
    i = j;
  }
  return {best, best_n};
}

// The delimiter: the candidate with a constant field count (> 1) over the tail lines.
void detectDelimiter(const std::vector<const Line*>& tail, const ImportOptions& opt, Layout& L) {
  // The most common field count if at least 70 % of the tail lines have it (a bad row or a
  // header with another count does not hide the delimiter), else -1.
  auto consistentCount = [&](char d, bool ws) -> int {
    std::vector<int> counts;
    for (const auto* ln : tail) counts.push_back(static_cast<int>(splitFields(ln->text, d, ws).size()));
    auto [best, best_n] = mostCommon(counts, false);
    return 10 * best_n >= 7 * counts.size() ? best : -1;
  };
  if (opt.delimiter) {
    L.delim = *opt.delimiter;
    L.whitespace = L.delim == ' ';
    return;
  }
  for (char d : {'\t', ';', ','}) {
    if (d == ',' && opt.decimal_comma) continue;
    if (consistentCount(d, false) <= 1) continue;
    if (d == '\t') {
      // tab mixed with spaces inside fields: whitespace runs are the real separator
      bool inner_blank = false;
      for (const auto* ln : tail)
        for (const auto& f : splitFields(ln->text, d, false))
          if (f.find(' ') != std::string::npos) inner_blank = true;
      if (inner_blank && consistentCount(' ', true) > 1) continue;
    }
    L.delim = d;
    return;
  }
  if (consistentCount(' ', true) > 1) {
    L.delim = ' ';
    L.whitespace = true;
    return;
  }
  // one column (or inconsistent lines): comma, the field-count check reports the problem
  L.delim = opt.decimal_comma ? ';' : ',';
  for (char d : {'\t', ';', ','}) {
    if (d == ',' && opt.decimal_comma) continue;
    if (tail.back()->text.find(d) != std::string_view::npos) {
      L.delim = d;
      return;
    }
  }
}

std::vector<std::string> fieldsOf(const Layout& L, std::string_view t) { return splitFields(t, L.delim, L.whitespace); }

bool fieldCountOk(const Layout& L, const std::vector<std::string>& f) {
  return static_cast<int>(f.size()) == L.nfields || (static_cast<int>(f.size()) == L.nfields + 1 && f.back().empty());
}

// The field count: the most common over the tail (the tail is consistent when auto-detected);
// a trailing delimiter on every line is an empty last field, not a column.
void countFields(const std::vector<const Line*>& tail, Layout& L) {
  std::vector<int> counts;
  for (const auto* ln : tail) counts.push_back(static_cast<int>(fieldsOf(L, ln->text).size()));
  L.nfields = mostCommon(counts, true).first;
  if (!L.whitespace && L.nfields > 1) {
    bool all_empty_last = true;
    for (const auto* ln : tail) {
      auto f = fieldsOf(L, ln->text);
      if (static_cast<int>(f.size()) != L.nfields || !f.back().empty()) all_empty_last = false;
    }
    if (all_empty_last) --L.nfields;
  }
}

bool dataLike(const Layout& L, const Line* ln) {
  auto f = fieldsOf(L, ln->text);
  if (!fieldCountOk(L, f)) return false;
  int k = countNumeric(f, L.point);
  return k >= 1 && 2 * k >= L.nfields;
}

// Without any data-like line: the error that names the first field that is not a number, on
// the first line after a would-be header.
Error noDataError(const SampleLines& S, bool complete, const Layout& L, const std::string& path) {
  const auto& content = S.content;
  if (!complete) return makeError(ErrorCode::Layout, "no numeric data rows in the first lines of the file", path);
  if (content.size() == 1 && countNumeric(fieldsOf(L, content[0]->text), L.point) == 0)
    return makeError(ErrorCode::Layout, "header only: the file has no data rows", path, content[0]->number);
  const Line* bad = content[0];
  const bool alpha = std::any_of(content[0]->text.begin(), content[0]->text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  });
  if (content.size() > 1 && alpha && countNumeric(fieldsOf(L, content[0]->text), L.point) == 0) bad = content[1];
  auto f = fieldsOf(L, bad->text);
  std::size_t search = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::size_t at = f[i].empty() ? std::string_view::npos : bad->text.find(f[i], search);
    if (at != std::string_view::npos) search = at + f[i].size();
    if (isNumber(f[i], L.point)) continue;
    std::string msg = "field " + std::to_string(i + 1) + " '" + f[i].substr(0, 40) + "' is not a number";
    if (f[i].empty()) msg = "empty field " + std::to_string(i + 1) + ": a number is required";
    else if (L.point == '.' && L.delim != ',' && f[i].find(',') != std::string::npos &&
             f[i].find('.') == std::string::npos)
      msg += " (a decimal comma? use --decimal-comma)";
    return makeError(ErrorCode::Number, msg, path, bad->number,
                     at == std::string_view::npos ? 0 : static_cast<std::int64_t>(at) + 1);
  }
  return makeError(ErrorCode::Layout, "no numeric data rows found", path, bad->number);
}

// The data start: the first data-like line followed by another data-like line within the next
// two (or the last line): one bad row early in the data does not move the start past it.
Result<std::size_t> findDataStart(const SampleLines& S, bool complete, Layout& L, const std::string& path) {
  const auto& content = S.content;
  for (std::size_t i = 0; i < content.size(); ++i) {
    if (!dataLike(L, content[i])) continue;
    bool ok = i + 1 == content.size();
    for (std::size_t k = i + 1; k < std::min(content.size(), i + 3) && !ok; ++k) ok = dataLike(L, content[k]);
    if (ok) {
      L.data_offset = content[i]->offset;
      L.data_line = content[i]->number;
      return i;
    }
  }
  return noDataError(S, complete, L, path);
}

// The header: the content line just before the data, or a "#timestamp,..." comment line.
std::vector<std::string> findHeader(const SampleLines& S, std::size_t start, Layout& L) {
  if (start > 0) {
    const Line* h = S.content[start - 1];
    auto f = fieldsOf(L, h->text);
    if (fieldCountOk(L, f)) {
      L.has_header = true;
      L.header_line = h->number;
      return f;
    }
  }
  for (auto it = S.lines.rbegin(); it != S.lines.rend(); ++it) {
    if (it->number >= L.data_line) continue;
    auto t = trim(it->text);
    if (t.empty()) continue;
    std::size_t m = commentMarker(t);
    if (!m) break;  // content line in between: no comment header
    auto f = fieldsOf(L, trim(t.substr(m)));
    if (fieldCountOk(L, f) && countNumeric(f, L.point) == 0) {
      L.has_header = true;
      L.header_line = it->number;
      return f;
    }
    break;
  }
  return {};
}

// The preamble: everything before the data that is not the header.
void countPreamble(const SampleLines& S, Layout& L) {
  for (const auto& ln : S.lines) {
    if (ln.number >= L.data_line) break;
    if (ln.number == L.header_line) continue;
    auto t = trim(ln.text);
    if (t.empty()) continue;
    if (commentMarker(t)) {
      if (!L.comment_lines) L.comment_first = ln.number;
      ++L.comment_lines;
    } else {
      if (!L.preamble_lines) L.preamble_first = ln.number;
      ++L.preamble_lines;
    }
  }
  if (L.preamble_lines > 0)
    L.warnings.push_back({WarningCode::Preamble, std::to_string(L.preamble_lines) + " preamble line(s) before the " +
                                          (L.has_header ? "header" : "data") + " skipped",
                          L.preamble_first, 0});
}

// Column names: Latin-1 bytes become UTF-8; empty names are colN; duplicates get "#2".
void nameColumns(const std::vector<std::string>& header, Layout& L) {
  L.names.resize(static_cast<std::size_t>(L.nfields));
  bool latin1 = false;
  for (int i = 0; i < L.nfields; ++i) {
    std::string name = i < static_cast<int>(header.size()) ? header[static_cast<std::size_t>(i)] : std::string();
    bool conv = false;
    name = toUtf8(name, &conv);
    latin1 = latin1 || conv;
    if (name.empty()) {
      name = "col" + std::to_string(i + 1);
      if (L.has_header)
        L.warnings.push_back({WarningCode::ColumnName, "column " + std::to_string(i + 1) + " has no name; called " + name,
                              L.header_line, 0});
    }
    for (int k = 0; k < i; ++k) {
      if (L.names[static_cast<std::size_t>(k)] == name) {
        std::string renamed = name + "#" + std::to_string(i + 1);
        L.warnings.push_back({WarningCode::ColumnName, "duplicate column name '" + name + "' (columns " +
                                                 std::to_string(k + 1) + " and " + std::to_string(i + 1) +
                                                 "); column " + std::to_string(i + 1) + " called '" + renamed + "'",
                              L.header_line, 0});
        name = renamed;
        break;
      }
    }
    L.names[static_cast<std::size_t>(i)] = name;
  }
  if (latin1)
    L.warnings.push_back({WarningCode::Latin1Header, "the header is not UTF-8; read as Latin-1", L.header_line, 0});
}

// A column given by name (exact, then case-insensitive) or 1-based index.
Result<int> findColumn(const Layout& L, const std::string& spec, const char* what, const std::string& path) {
  bool digits = !spec.empty() && std::all_of(spec.begin(), spec.end(), [](char c) { return isDigit(c); });
  if (digits) {
    long long idx = 0;
    for (char c : spec) idx = std::min<long long>(idx * 10 + (c - '0'), 1LL << 40);
    if (idx < 1 || idx > L.nfields)
      return makeError(ErrorCode::Layout,
                       std::string(what) + " " + spec + " does not exist: the file has " +
                           std::to_string(L.nfields) + " column(s)",
                       path, L.has_header ? L.header_line : L.data_line);
    return static_cast<int>(idx - 1);
  }
  for (int i = 0; i < L.nfields; ++i)
    if (L.names[static_cast<std::size_t>(i)] == spec) return i;
  std::string ls = lower(spec);
  for (int i = 0; i < L.nfields; ++i)
    if (lower(L.names[static_cast<std::size_t>(i)]) == ls) return i;
  std::string list;
  for (const auto& n : L.names) list += (list.empty() ? "" : ", ") + n;
  return makeError(ErrorCode::Layout, std::string("no ") + what + " named '" + spec + "' (columns: " + list + ")",
                   path, L.has_header ? L.header_line : L.data_line);
}

// The time column (given, or by its name when numeric on the first data line) and its unit.
std::optional<Error> pickTimeColumn(const std::vector<std::string>& first_fields, const ImportOptions& opt, Layout& L,
                                    const std::string& path) {
  if (opt.time_column) {
    auto r = findColumn(L, *opt.time_column, "time column", path);
    if (!r) return r.error();
    L.time_col = r.value();
  } else if (!opt.no_time_column && L.has_header) {
    for (int i = 0; i < L.nfields; ++i)
      if (looksLikeTimeName(L.names[static_cast<std::size_t>(i)]) &&
          isNumber(first_fields[static_cast<std::size_t>(i)], L.point)) {
        L.time_col = i;
        break;
      }
  }
  if (L.time_col < 0 && !opt.rate_hz) {
    std::string list;
    for (const auto& n : L.names) list += (list.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::Time,
                     "no time column found (columns: " + list + "); give --rate HZ or --time-column NAME|INDEX",
                     path, L.has_header ? L.header_line : L.data_line);
  }
  if (L.time_col >= 0) {
    if (opt.time_unit) {
      L.time_unit = *opt.time_unit;
    } else if (auto u = unitFromName(L.names[static_cast<std::size_t>(L.time_col)])) {
      L.time_unit = *u;
    }
  }
  return std::nullopt;
}

// The axis columns: given, or every numeric column of the first data line but the time.
std::optional<Error> pickAxes(const std::vector<std::string>& first_fields, const ImportOptions& opt, Layout& L,
                              const std::string& path) {
  if (!opt.columns.empty()) {
    for (const auto& spec : opt.columns) {
      auto r = findColumn(L, spec, "column", path);
      if (!r) return r.error();
      if (r.value() == L.time_col)
        return makeError(ErrorCode::Usage, "column '" + spec + "' is the time column; it cannot also be an axis", path);
      if (std::find(L.axis_cols.begin(), L.axis_cols.end(), r.value()) != L.axis_cols.end())
        return makeError(ErrorCode::Usage, "column '" + spec + "' is selected twice", path);
      L.axis_cols.push_back(r.value());
    }
  } else {
    for (int i = 0; i < L.nfields; ++i) {
      if (i == L.time_col) continue;
      if (isNumber(first_fields[static_cast<std::size_t>(i)], L.point)) {
        L.axis_cols.push_back(i);
      } else {
        L.warnings.push_back({WarningCode::IgnoredColumn,
                              "column '" + L.names[static_cast<std::size_t>(i)] + "' is not numeric; not imported",
                              L.data_line, 0});
      }
    }
  }
  if (L.axis_cols.empty()) return makeError(ErrorCode::Layout, "no numeric columns to import", path, L.data_line);
  return std::nullopt;
}

}  // namespace

std::optional<Error> assignAxisFactors(const ImportOptions& opt, Layout& L, const std::string& path) {
  const std::size_t na = L.axis_cols.size();
  if (!opt.scales.empty() && opt.scales.size() != 1 && opt.scales.size() != na)
    return makeError(ErrorCode::Usage, "--scale has " + std::to_string(opt.scales.size()) + " values for " +
                                           std::to_string(na) + " axes (give one, or one per axis)", path);
  if (!opt.units.empty() && opt.units.size() != 1 && opt.units.size() != na)
    return makeError(ErrorCode::Usage, "--unit has " + std::to_string(opt.units.size()) + " values for " +
                                           std::to_string(na) + " axes (give one, or one per axis)", path);
  for (std::size_t k = 0; k < na; ++k) {
    double scale = opt.scales.empty() ? 1.0 : opt.scales.size() == 1 ? opt.scales[0] : opt.scales[k];
    if (!std::isfinite(scale) || scale == 0.0)
      return makeError(ErrorCode::Usage, "--scale must be finite and non-zero", path);
    UnitConversion conv{1.0, ""};
    if (!opt.units.empty()) {
      const std::string& u = opt.units.size() == 1 ? opt.units[0] : opt.units[k];
      auto c = lookupInputUnit(u, opt.kind);
      if (!c)
        return makeError(ErrorCode::Usage, "unknown unit '" + u + "' for " + std::string(dataKindName(opt.kind)) +
                                               " data (e.g. g, mg, m/s^2, deg/s, deg/h, rad/s; increment/phase: "
                                               "m/s, deg, rad; counts)", path);
      conv = *c;
    }
    L.factors.push_back(scale * conv.factor);
    L.units.push_back(conv.si_unit);
  }
  L.role.assign(static_cast<std::size_t>(L.nfields), -1);
  if (L.time_col >= 0) L.role[static_cast<std::size_t>(L.time_col)] = -2;
  for (std::size_t k = 0; k < na; ++k) L.role[static_cast<std::size_t>(L.axis_cols[k])] = static_cast<int>(k);
  return std::nullopt;
}

Result<Layout> analyzeLayout(std::string_view sample, bool complete, const ImportOptions& opt,
                             const std::string& path) {
  Layout L;
  L.point = opt.decimal_comma ? ',' : '.';
  if (opt.decimal_comma && opt.delimiter && *opt.delimiter == ',')
    return makeError(ErrorCode::Usage, "--decimal-comma needs a delimiter other than comma", path);
  if (auto err = checkText(sample, path)) return *err;
  auto lines = splitSample(sample, complete, path);
  if (!lines) return lines.error();
  const SampleLines& S = lines.value();
  detectDelimiter(S.tail, opt, L);
  countFields(S.tail, L);
  auto start = findDataStart(S, complete, L, path);
  if (!start) return start.error();
  const auto header = findHeader(S, start.value(), L);
  countPreamble(S, L);
  nameColumns(header, L);
  const auto first_fields = fieldsOf(L, S.content[start.value()]->text);
  if (auto err = pickTimeColumn(first_fields, opt, L, path)) return *err;
  if (auto err = pickAxes(first_fields, opt, L, path)) return *err;
  if (auto err = assignAxisFactors(opt, L, path)) return *err;
  return L;
}

// ---- the row parser: the hot loop ----------------------------------------------------------

namespace {

constexpr std::int64_t kCheckpointEvery = 4096;

std::string fieldLabel(const Layout& L, int f) {
  if (f < L.nfields) return "field " + std::to_string(f + 1) + " ('" + L.names[static_cast<std::size_t>(f)] + "')";
  return "field " + std::to_string(f + 1);
}

std::string shown(const char* b, const char* e) {
  std::string s(b, static_cast<std::size_t>(std::min<std::ptrdiff_t>(e - b, 40)));
  for (auto& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  if (e - b > 40) s += "...";
  return s;
}

}  // namespace

// parseLines for any layout, line by line.
[[gnu::noinline]] static const char* parseAnyLines(const Layout& L, const char* p, const char* end, bool at_eof,
                                            const std::string& path, double time_unit_s, RegionState& st,
                                            const RowOutput& out) {
  const char delim = L.delim;
  const bool ws = L.whitespace;
  const bool tab_delim = !ws && delim == '\t';
  const char point = L.point;
  const bool dcomma = point == ',';
  const int nfields = L.nfields;
  const int* role = L.role.data();
  const double* factors = L.factors.data();
  double values[64];
  std::vector<double> values_big;
  double* vals = values;
  if (L.axes() > 64) {
    values_big.resize(static_cast<std::size_t>(L.axes()));
    vals = values_big.data();
  }
  const bool has_time = L.time_col >= 0;
  bool fast = nfields > 0;
  std::int64_t fast_hits = 0, fast_misses = 0;

  auto fail = [&](ErrorCode code, std::string msg, std::int64_t line, std::int64_t col) -> const char* {
    st.error = Error{code, std::move(msg), path, line, col};
    return nullptr;
  };
  auto isEol = [&](const char* q) { return q >= end || *q == '\n' || *q == '\r'; };
  auto skipBlanks = [&](const char* q) {
    if (tab_delim) {
      while (q < end && *q == ' ') ++q;
    } else {
      while (q < end && (*q == ' ' || *q == '\t')) ++q;
    }
    return q;
  };

  while (p < end) {
    const char* line_start = p;
    const std::int64_t line = st.line;
    const char* q = p;
    while (q < end && (*q == ' ' || *q == '\t')) ++q;
    // blank line
    if (isEol(q)) {
      p = nextLineStart(q, end);
      if (q < end || p != line_start) {
        if (!st.blank) st.blank_first = line;
        ++st.blank;
        ++st.line;
      }
      continue;
    }
    // comment line
    if (*q == '#' || *q == '%' || (*q == '/' && q + 1 < end && q[1] == '/')) {
      p = nextLineStart(q, end);
      if (!st.comment) st.comment_first = line;
      ++st.comment;
      ++st.line;
      continue;
    }
    if (st.rows >= out.capacity) {  // full: the caller flushes and calls again
      st.fast_rows += fast_hits;
      return line_start;
    }

    // fields
    int f = 0;
    bool have_t = false;
    TimeFixed t = 0;
    // Stores the number [nb, ne) (scanned as s) of a field with role r, an axis (r >= 0) or the
    // time (-2; `integral` cleared when the stamp is not a whole number of units): false when it
    // is out of range. Both loops below store through it.
    auto store = [&](const NumScan& s, const char* nb, const char* ne, int r, bool& integral)
                     __attribute__((always_inline)) -> bool {
      if (r == -2) {
        if (!scannedTimeFixed(s, t, integral) && !toTimeFixed(nb, ne, point, t, integral)) return false;
        have_t = true;
        return true;
      }
      double v = 0;
      if (convertNumber(s, nb, ne, dcomma, v) != NumStatus::Ok) return false;
      vals[r] = v * factors[r];
      int& fd = st.frac_digits[static_cast<std::size_t>(r)];
      if (s.frac_digits > fd) fd = s.frac_digits;
      if (s.exponent) st.exponent[static_cast<std::size_t>(r)] = 1;
      return true;
    };
    // The plain row first: numbers only, each directly followed by the delimiter (whitespace
    // mode: a blank run) and the last by the line end. Anything else (blanks around a field,
    // quotes, text, a bad number, a trailing delimiter, the buffer's last bytes) is left to the
    // general loop below, which parses the line again from its start with the same result.
    const char* eol = nullptr;
    if (fast && q == line_start) {
      const char* c = line_start;
      bool integral = st.time_integral;
      for (; f < nfields; ++f) {
        const NumScan s = scanNumberInline(c, end, point);
        const char* e = s.end;
        if (!s.ok || e >= end) break;
        const int r = role[f];
        if (r != -1 && !store(s, c, e, r, integral)) break;
        if (f + 1 == nfields) {
          if ((*e != '\n' && *e != '\r') || e - line_start > kMaxLineLength) break;
          eol = e;
          break;
        }
        if (ws) {
          if (*e != ' ' && *e != '\t') break;
          c = e + 1;
          while (c < end && (*c == ' ' || *c == '\t')) ++c;
        } else {
          if (*e != delim) break;
          c = e + 1;
        }
      }
      if (eol) {
        st.time_integral = st.time_integral && integral;
        ++fast_hits;
      } else {
        f = 0;
        have_t = false;
        // rows of another shape: the general loop only, once they are more than a fifth of the rows
        if (++fast_misses > 64 && fast_misses * 4 > fast_hits) fast = false;
      }
    }
    if (!eol) {
    const char* pos = ws ? q : line_start;
    bool row_error = false;
    ErrorCode err_code = ErrorCode::Number;
    std::string err_msg;
    std::int64_t err_col = 0;
    bool err_at_eol = false;
    // Stores the valid number [nb, ne) of field f with role r; false (error noted) when out of range.
    auto takeValue = [&](const char* nb, const char* ne, const NumScan& s, int r, const char* fstart) {
      bool integral = true;
      if (!store(s, nb, ne, r, integral)) {
        row_error = true;
        err_col = fstart - line_start + 1;
        if (r == -2) {
          err_code = ErrorCode::Time;
          err_msg = "time stamp '" + shown(nb, ne) + "' is out of range";
        } else {
          err_msg = fieldLabel(L, f) + " '" + shown(nb, ne) + "' is out of the range of a double";
        }
        return false;
      }
      if (r == -2) st.time_integral = st.time_integral && integral;
      return true;
    };
    for (;;) {
      pos = skipBlanks(pos);
      const char* fstart = pos;
      const int r = f < nfields ? role[f] : -1;
      if (r != -1 && (pos >= end || *pos != '"')) {
        NumScan s = scanNumber(pos, end, point);
        const char* after = skipBlanks(s.end);
        bool term = isEol(after) || (ws ? (after != s.end) : *after == delim);
        if (!s.ok || !term) {
          row_error = true;
          err_col = fstart - line_start + 1;
          // find the field end for the message
          const char* fe = fstart;
          while (!isEol(fe) && (ws ? (*fe != ' ' && *fe != '\t') : *fe != delim)) ++fe;
          err_at_eol = isEol(fe) && fe >= end;
          for (const char* c = fstart; c < fe; ++c)
            if (!(isDigit(*c) || *c == '+' || *c == '-' || *c == '.' || *c == 'e' || *c == 'E' || *c == point))
              err_at_eol = false;
          std::string text = shown(fstart, fe);
          std::string tl = text;
          for (auto& c : tl) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
          if (fe == fstart) {
            err_msg = "empty " + fieldLabel(L, f) + ": a number is required";
          } else if (tl == "nan" || tl == "+nan" || tl == "-nan" || tl.find("inf") != std::string::npos) {
            err_msg = fieldLabel(L, f) + " is '" + text + "': NaN and infinity are not accepted";
          } else if (!dcomma && !ws && delim != ',' && text.find(',') != std::string::npos &&
                     text.find('.') == std::string::npos) {
            err_msg = fieldLabel(L, f) + " '" + text + "' is not a number (a decimal comma? use --decimal-comma)";
          } else {
            err_msg = fieldLabel(L, f) + " '" + text + "' is not a number";
          }
          break;
        }
        if (!takeValue(pos, s.end, s, r, fstart)) break;
        pos = after;
      } else if (pos < end && *pos == '"') {
        // quoted field: find the closing quote ("" escapes); a number inside is taken as is
        const char* qs = pos + 1;
        const char* qe = qs;
        bool closed = false;
        while (qe < end && *qe != '\n' && *qe != '\r') {
          if (*qe == '"') {
            if (qe + 1 < end && qe[1] == '"') { qe += 2; continue; }
            closed = true;
            break;
          }
          ++qe;
        }
        if (!closed) {
          if (at_eof && isEol(qe) && qe >= end) {
            row_error = true;
            err_code = ErrorCode::Layout;
            err_col = -1;  // truncated last line
            err_at_eol = true;
            break;
          }
          return fail(ErrorCode::Layout, "unterminated quote in " + fieldLabel(L, f), line, fstart - line_start + 1);
        }
        const char* after = skipBlanks(qe + 1);
        if (!(isEol(after) || (ws ? after != qe + 1 : *after == delim))) {
          return fail(ErrorCode::Layout, "text after the closing quote in " + fieldLabel(L, f), line,
                      after - line_start + 1);
        }
        if (r != -1) {
          const char* ib = qs;
          const char* ie = qe;
          while (ib < ie && (*ib == ' ' || *ib == '\t')) ++ib;
          while (ie > ib && (ie[-1] == ' ' || ie[-1] == '\t')) --ie;
          NumScan s = scanNumber(ib, ie, point);
          if (!s.ok || s.end != ie) {
            row_error = true;
            err_col = fstart - line_start + 1;
            err_msg = fieldLabel(L, f) + " \"" + shown(ib, ie) + "\" is not a number";
            break;
          }
          if (!takeValue(ib, ie, s, r, fstart)) break;
        }
        pos = after;
      } else {
        // a field we do not read: skip it, refusing control bytes
        while (pos < end) {
          char c = *pos;
          if (c == '\n' || c == '\r') break;
          if (ws ? (c == ' ' || c == '\t') : c == delim) break;
          if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
            return fail(ErrorCode::Encoding, "binary data (control byte) in " + fieldLabel(L, f), line,
                        pos - line_start + 1);
          }
          ++pos;
        }
      }
      // pos is at a delimiter, a blank run (whitespace mode) or the line end
      ++f;
      if (isEol(pos)) break;
      if (ws) {
        pos = skipBlanks(pos);
        if (isEol(pos)) break;
      } else {
        ++pos;  // the delimiter
      }
      if (pos - line_start > kMaxLineLength) break;
    }
    // end of the line
    eol = pos;
    while (!isEol(eol)) ++eol;  // only reached after a number error
    const bool last_unterminated = eol >= end && at_eof;
    if (eol - line_start > kMaxLineLength)
      return fail(ErrorCode::Layout, "line longer than 1 MiB", line, 0);
    bool count_ok = f == nfields;
    if (!row_error && f == nfields + 1 && !ws) {
      // a trailing delimiter: the extra field must be empty
      const char* b = eol;
      while (b > line_start && (b[-1] == ' ' || b[-1] == '\t')) --b;
      count_ok = b > line_start && b[-1] == delim;
    }
    if (last_unterminated && ((row_error && err_at_eol) || (!row_error && f < nfields))) {
      // a cut-off last line: skipped with a warning
      st.truncated = true;
      st.truncated_line = line;
      st.truncated_reason = row_error && err_col > 0 ? err_msg : "only " + std::to_string(f) + " of " +
                                                                   std::to_string(nfields) + " fields";
      p = eol;
      ++st.line;
      continue;
    }
    if (row_error) {
      if (err_col < 0) return fail(ErrorCode::Layout, "unterminated quote", line, 0);
      return fail(err_code, err_msg, line, err_col);
    }
    if (!count_ok) {
      if (f < nfields)
        return fail(ErrorCode::Layout,
                    "too few fields: " + std::to_string(f) + " instead of " + std::to_string(nfields), line, 0);
      return fail(ErrorCode::Layout,
                  "too many fields: " + std::to_string(f) + " instead of " + std::to_string(nfields), line, 0);
    }
    }  // the general loop
    // store the row
    const std::int64_t row = st.rows;
    for (int k = 0, na = L.axes(); k < na; ++k) out.axes[k][row] = vals[k];
    if (has_time) {
      if (!have_t) return fail(ErrorCode::Time, "missing time stamp", line, 0);
      if (!st.have_time) {
        st.have_time = true;
        st.first_time = t;
        out.dt[row] = 0.0f;
      } else {
        TimeFixed d = t - st.prev_time;
        if (d <= 0) st.events.push_back({row, d});
        const float step = static_cast<float>(timeFixedToDouble(d) * time_unit_s);
        out.dt[row] = step;
        // an exact stamp where the step grows (a likely gap: a run may start here)
        if (row > 0 && step > 1.25f * out.dt[row - 1] && row % kCheckpointEvery != 0)
          st.checkpoints.push_back({row, t});
      }
      if (row % kCheckpointEvery == 0) st.checkpoints.push_back({row, t});
      st.prev_time = t;
    }
    if (line != st.next_expected_line) st.jumps.push_back({row, line});
    st.next_expected_line = line + 1;
    st.rows = row + 1;
    ++st.line;
    p = nextLineStart(eol, end);
  }
  st.fast_rows += fast_hits;
  return p;
}

const char* parseLines(const Layout& L, const char* p, const char* end, bool at_eof, const std::string& path,
                       double time_unit_s, RegionState& st, const RowOutput& out) {
  // Every field an axis, in order, and no time column: the runs of plain rows go to
  // plainAxisRows, each line between them to parseAnyLines on its own (the same result as one
  // call over the whole text), and the rest too once most lines are not plain.
  bool plain = !L.whitespace && L.time_col < 0 && L.nfields == L.axes() && L.nfields > 0 && L.nfields <= 64;
  for (int f = 0; plain && f < L.nfields; ++f) plain = L.role[static_cast<std::size_t>(f)] == f;
  std::int64_t runs = 0, misses = 0;
  while (plain && p < end) {
    const std::int64_t before = st.rows;
    p = plainAxisRows(L, p, end, st, out);
    if (p >= end || end - p < 64 || st.rows >= out.capacity) break;
    ++runs;
    if (st.rows == before && ++misses > 64 && misses * 4 > runs) break;
    const char* next = nextLineStart(p, end);  // the line plainAxisRows left, with its terminator
    if (next >= end) break;
    p = parseAnyLines(L, p, next, false, path, time_unit_s, st, out);
    if (!p) return nullptr;
  }
  return parseAnyLines(L, p, end, at_eof, path, time_unit_s, st, out);
}

}  // namespace allanite::detail
