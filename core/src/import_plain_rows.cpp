// The plain-row run of the row parser (internal), in a file of its own: in import_text.cpp its
// code would change how the compiler inlines the general loop, which the other layouts run.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "import_text.hpp"

namespace allanite::detail {

// Each line's numbers are scanned, converted and checked as the plain-row path of parseLines
// does, without its per-line bookkeeping: the blank and comment tests, the time branch, the row
// and line counters in memory, and the line-jump test, which only the run's first row can need.
const char* plainAxisRows(const Layout& L, const char* p, const char* end, RegionState& st, const RowOutput& out) {
  double vals[64];
  const char delim = L.delim;
  const char point = L.point;
  const bool dcomma = point == ',';
  const int nfields = L.nfields;
  const double* factors = L.factors.data();
  int* frac = st.frac_digits.data();
  char* exponent = st.exponent.data();
  double* const* axes = out.axes;
  std::int64_t row = st.rows, line = st.line;
  const std::int64_t first_row = row;
  while (row < out.capacity && end - p >= 64) {
    const char* c = p;
    const char* next = nullptr;
    for (int f = 0;; ++f) {
      const NumScan s = scanNumberInline(c, end, point);
      const char* e = s.end;
      if (!s.ok || e >= end - 1) break;
      double v = 0;
      if (convertNumber(s, c, e, dcomma, v) != NumStatus::Ok) break;
      vals[f] = v * factors[f];
      if (s.frac_digits > frac[f]) frac[f] = s.frac_digits;
      if (s.exponent) exponent[f] = 1;
      if (f + 1 == nfields) {
        if (e - p > kMaxLineLength) break;
        if (*e == '\n') next = e + 1;
        else if (*e == '\r' && e[1] == '\n') next = e + 2;
        break;
      }
      if (*e != delim) break;
      c = e + 1;
    }
    if (!next) break;
    for (int k = 0; k < nfields; ++k) axes[k][row] = vals[k];
    if (row == first_row && line != st.next_expected_line) st.jumps.push_back({row, line});
    ++row;
    ++line;
    p = next;
  }
  if (row != first_row) {
    st.next_expected_line = line;
    st.fast_rows += row - first_row;
    st.rows = row;
    st.line = line;
  }
  return p;
}

}  // namespace allanite::detail
