// Strict, locale-free number scanning for the importer (internal).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <system_error>

namespace allanite::detail {

enum class NumStatus : std::uint8_t { Ok, Empty, Invalid, NonFinite, Range };

// Scans a decimal number [+-]? (d+ ('.' d*)? | '.' d+) ([eE][+-]?d+)? starting at p (no leading
// blanks). `comma` is the decimal separator in decimal-comma mode ('.' otherwise). Returns the end
// of the longest valid prefix (p if none), the count of fraction digits and whether an exponent
// was present. A caller checks that the number is followed by a blank or the field end.
struct NumScan {
  const char* end = nullptr;
  int frac_digits = 0;
  bool exponent = false;
  bool ok = false;
};

inline bool isDigit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

inline NumScan scanNumber(const char* p, const char* end, char point) {
  NumScan s;
  const char* q = p;
  if (q < end && (*q == '+' || *q == '-')) ++q;
  const char* int_begin = q;
  while (q < end && isDigit(*q)) ++q;
  bool have_int = q != int_begin;
  bool have_frac = false;
  if (q < end && *q == point) {
    ++q;
    const char* fb = q;
    while (q < end && isDigit(*q)) ++q;
    s.frac_digits = static_cast<int>(q - fb);
    have_frac = q != fb;
  }
  if (!have_int && !have_frac) {
    s.end = p;
    return s;
  }
  if (q < end && (*q == 'e' || *q == 'E')) {
    const char* e = q + 1;
    if (e < end && (*e == '+' || *e == '-')) ++e;
    const char* eb = e;
    while (e < end && isDigit(*e)) ++e;
    if (e == eb) {  // "1e": not a number
      s.end = q;
      s.ok = false;
      return s;
    }
    q = e;
    s.exponent = true;
  }
  s.end = q;
  s.ok = true;
  return s;
}

// Converts a scanned number [p, end) to double. Handles '+' and a decimal comma.
inline NumStatus convertNumber(const char* p, const char* end, bool decimal_comma, double& out) {
  if (p < end && *p == '+') ++p;
  if (decimal_comma) {
    char buf[128];
    const std::size_t n = static_cast<std::size_t>(end - p);
    if (n >= sizeof buf) return NumStatus::Range;
    std::memcpy(buf, p, n);
    for (std::size_t i = 0; i < n; ++i)
      if (buf[i] == ',') buf[i] = '.';
    auto r = std::from_chars(buf, buf + n, out);
    if (r.ec == std::errc::result_out_of_range) return NumStatus::Range;
    if (r.ec != std::errc() || r.ptr != buf + n) return NumStatus::Invalid;
    return NumStatus::Ok;
  }
  auto r = std::from_chars(p, end, out);
  if (r.ec == std::errc::result_out_of_range) return NumStatus::Range;
  if (r.ec != std::errc() || r.ptr != end) return NumStatus::Invalid;
  return NumStatus::Ok;
}

// Exact time stamps: value * 1e-18 in the time unit, as a 128-bit integer, so that epoch seconds
// with 9 decimals and int64 nanosecond ticks near 2^63 keep every digit.
using TimeFixed = __int128;
inline constexpr int kTimeFracDigits = 18;

// Parses the scanned number [p, end) exactly; false when it does not fit (|t| >~ 1.7e20 units).
inline bool toTimeFixed(const char* p, const char* end, char point, TimeFixed& out, bool& integral) {
  bool neg = false;
  if (p < end && (*p == '+' || *p == '-')) {
    neg = *p == '-';
    ++p;
  }
  // Collect the significant digits and the decimal exponent.
  constexpr TimeFixed kLimit = static_cast<TimeFixed>(1) << 124;
  TimeFixed mant = 0;
  int exp10 = 0;          // value = mant * 10^exp10
  bool dropped_nonzero = false;
  bool in_frac = false;
  for (; p < end; ++p) {
    char c = *p;
    if (c == point) {
      in_frac = true;
      continue;
    }
    if (!isDigit(c)) break;
    if (mant < kLimit / 10) {
      mant = mant * 10 + (c - '0');
      if (in_frac) --exp10;
    } else {
      if (!in_frac) ++exp10;
      if (c != '0') dropped_nonzero = true;
    }
  }
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool eneg = false;
    if (p < end && (*p == '+' || *p == '-')) {
      eneg = *p == '-';
      ++p;
    }
    int e = 0;
    for (; p < end && isDigit(*p); ++p) {
      if (e < 100000) e = e * 10 + (*p - '0');
    }
    exp10 += eneg ? -e : e;
  }
  (void)dropped_nonzero;
  int shift = exp10 + kTimeFracDigits;  // value * 1e18 = mant * 10^shift
  integral = true;
  if (shift < 0) {
    // digits below 1e-18 of the unit: truncated (far below any clock resolution)
    for (; shift < 0 && mant != 0; ++shift) {
      if (mant % 10 != 0) integral = false;
      mant /= 10;
    }
    shift = 0;
  }
  for (; shift > 0; --shift) {
    if (mant > kLimit / 10) return false;
    mant *= 10;
  }
  // integral: no non-zero digit below the unit (i.e. below 1e18 in fixed units)
  constexpr TimeFixed kOne = static_cast<TimeFixed>(1000000000) * 1000000000;
  if (mant % kOne != 0) integral = false;
  out = neg ? -mant : mant;
  return true;
}

inline double timeFixedToDouble(TimeFixed v) {
  // Split to keep precision: the conversion of a 128-bit integer to double rounds once.
  return static_cast<double>(v) * 1e-18;
}

// v * 1e-18 * 10^-unit_exp seconds with one correct rounding when v has few significant digits
// (1e7 ns -> exactly the double nearest 0.01), else the plain conversion.
inline double timeFixedToSeconds(TimeFixed v, int unit_exp) {
  if (v == 0) return 0.0;
  const bool neg = v < 0;
  TimeFixed m = neg ? -v : v;
  int e = -kTimeFracDigits - unit_exp;
  while (m % 10 == 0) {
    m /= 10;
    ++e;
  }
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (m < (static_cast<TimeFixed>(1) << 53) && e >= -22 && e <= 22) {
    double r = e >= 0 ? static_cast<double>(m) * kPow10[e] : static_cast<double>(m) / kPow10[-e];
    return neg ? -r : r;
  }
  return static_cast<double>(v) * 1e-18 * (unit_exp == 0 ? 1.0 : unit_exp == 3 ? 1e-3 : unit_exp == 6 ? 1e-6 : 1e-9);
}

}  // namespace allanite::detail
