// Strict, locale-free number scanning for the importer (internal).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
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
  bool negative = false;
  int sig_digits = 0;        // significant digits collected in mant (more than 19: mant is not exact)
  std::uint64_t mant = 0;    // value = mant * 10^exp10 when sig_digits <= 19
  int exp10 = 0;
};

inline bool isDigit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

// An exponent [eE][+-]?d+ at q, if any: moves q past it, sets e10 and s.exponent. False for
// "e" without digits ("1e" is not a number: s.end = q, s.ok = false).
inline bool scanExponent(const char*& q, const char* end, NumScan& s, int& e10) {
  if (!(q < end && (*q == 'e' || *q == 'E'))) return true;
  const char* e = q + 1;
  bool eneg = false;
  if (e < end && (*e == '+' || *e == '-')) {
    eneg = *e == '-';
    ++e;
  }
  const char* eb = e;
  for (; e < end && isDigit(*e); ++e)
    if (e10 < 100000) e10 = e10 * 10 + (*e - '0');
  if (e == eb) {
    s.end = q;
    s.ok = false;
    return false;
  }
  if (eneg) e10 = -e10;
  q = e;
  s.exponent = true;
  return true;
}

inline NumScan scanNumberBytes(const char* p, const char* end, char point) {
  NumScan s;
  const char* q = p;
  if (q < end && (*q == '+' || *q == '-')) {
    s.negative = *q == '-';
    ++q;
  }
  std::uint64_t m = 0;
  int sig = 0, dropped = 0;
  const char* int_begin = q;
  for (; q < end && isDigit(*q); ++q) {
    if (sig == 0 && *q == '0') continue;
    if (sig < 19) {
      m = m * 10 + static_cast<std::uint64_t>(*q - '0');
      ++sig;
    } else {
      ++dropped;
      ++sig;
    }
  }
  bool have_int = q != int_begin;
  bool have_frac = false;
  int frac_taken = 0;
  if (q < end && *q == point) {
    ++q;
    const char* fb = q;
    for (; q < end && isDigit(*q); ++q) {
      if (sig == 0 && *q == '0') {
        ++frac_taken;
        continue;
      }
      if (sig < 19) {
        m = m * 10 + static_cast<std::uint64_t>(*q - '0');
        ++frac_taken;
      }
      ++sig;
    }
    s.frac_digits = static_cast<int>(q - fb);
    have_frac = q != fb;
  }
  if (!have_int && !have_frac) {
    s.end = p;
    return s;
  }
  int e10 = 0;
  if (!scanExponent(q, end, s, e10)) return s;
  s.end = q;
  s.ok = true;
  s.mant = m;
  s.sig_digits = sig;
  s.exp10 = e10 + dropped - frac_taken;
  return s;
}

// The leading decimal digits of the 8 bytes at p (0..8 of them) and their value: SWAR, a byte
// is a digit when (c ^ '0') < 10, and the digits are combined pairwise in three multiplies
// (as in Lemire, "Fast number parsing", 2021). *zeros: how many of them are leading '0's.
[[gnu::always_inline]] inline int eightDigits(const char* p, std::uint64_t& value, int* zeros = nullptr) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  const std::uint64_t x = v ^ 0x3030303030303030ull;
  const std::uint64_t non_digit = (((x & 0x7F7F7F7F7F7F7F7Full) + 0x7676767676767676ull) | x) & 0x8080808080808080ull;
  const int k = non_digit ? std::countr_zero(non_digit) >> 3 : 8;
  if (k == 0) {
    value = 0;
    if (zeros) *zeros = 0;
    return 0;
  }
  std::uint64_t d = x << (8 * (8 - k));  // the k digits, left-padded with zeros
  if (zeros) *zeros = d ? (std::countr_zero(d) >> 3) - (8 - k) : k;  // the first digit is byte 8 - k of d
  d = (d * 10 + (d >> 8)) & 0x00FF00FF00FF00FFull;
  d = (d * 100 + (d >> 16)) & 0x0000FFFF0000FFFFull;
  d = (d * 10000 + (d >> 32)) & 0xFFFFFFFFull;
  value = d;
  return k;
}

// scanNumberBytes with the digits read eight at a time: the same result (the mantissa may keep
// leading zeros, which do not change its value; sig_digits does not count them). Needs 40
// readable bytes from p; numbers of more than 19 significant digits (or 25 digits with the
// leading zeros) and the last bytes of a buffer take the byte-wise scan.
[[gnu::always_inline]] inline NumScan scanNumberInline(const char* p, const char* end, char point) {
  if (end - p < 40) return scanNumberBytes(p, end, point);
  static constexpr std::uint64_t kScale[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
  NumScan s;
  const char* q = p;
  // the sign without a branch: in logged noise it is a coin toss the predictor cannot learn
  s.negative = *q == '-';
  q += static_cast<int>(s.negative) | static_cast<int>(*q == '+');
  std::uint64_t m = 0, v = 0;
  int k = 0, total = 0, lead = 0, z = 0;
  const char* int_begin = q;
  do {
    k = eightDigits(q, v, &z);
    if (m == 0) lead += z;
    m = m * kScale[k] + v;
    q += k;
    total += k;
  } while (k == 8 && total <= 19);
  const bool have_int = q != int_begin;
  int frac = 0;
  if (k < 8 && *q == point) {
    ++q;
    do {
      k = eightDigits(q, v, &z);
      if (m == 0) lead += z;
      m = m * kScale[k] + v;
      q += k;
      total += k;
      frac += k;
    } while (k == 8 && total <= 19);
  }
  // digits left unread, or more than a uint64 holds exactly
  if (k == 8 || total - lead > 19) return scanNumberBytes(p, end, point);
  if (!have_int && frac == 0) {
    s.end = p;
    return s;
  }
  s.frac_digits = frac;
  int e10 = 0;
  if (!scanExponent(q, end, s, e10)) return s;
  s.end = q;
  s.ok = true;
  s.mant = m;
  s.sig_digits = total - lead;
  s.exp10 = e10 - frac;
  return s;
}

// The same, not forced inline (the cold call sites).
inline NumScan scanNumber(const char* p, const char* end, char point) { return scanNumberInline(p, end, point); }

// Converts a scanned number [p, end) to double. Handles '+' and a decimal comma. Out of line:
// the fast paths below call it only for what they cannot decide.
[[gnu::noinline, gnu::cold]] inline NumStatus convertNumber(const char* p, const char* end, bool decimal_comma, double& out) {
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

// Powers of five for the Eisel–Lemire conversion (Lemire, "Number parsing at a gigabyte per
// second", Software: Practice and Experience 51(8), 2021, sec. 5): 5^q scaled by 2^k into
// [2^127, 2^128), exact for q >= 0 (5^55 < 2^128) and rounded down for q < 0 (floor(2^k / 5^-q)),
// so that the table is never above the true value and below it by less than one unit.
namespace pow5_detail {
inline constexpr int kMinQ = -54;  // 5^54 < 2^126: the long division below stays in 128 bits
inline constexpr int kMaxQ = 55;
using U128 = unsigned __int128;
constexpr int bitLength(U128 v) {
  int n = 0;
  for (; v != 0; v >>= 1) ++n;
  return n;
}
struct Pow5Table {
  std::uint64_t hi[kMaxQ - kMinQ + 1];
  std::uint64_t lo[kMaxQ - kMinQ + 1];
  bool exponents_ok = true;  // floor(q log2 10) == (217706 q) >> 16 over the range
  constexpr Pow5Table() : hi{}, lo{} {
    for (int q = kMinQ; q <= kMaxQ; ++q) {
      U128 p5 = 1;
      for (int i = 0; i < (q < 0 ? -q : q); ++i) p5 *= 5;
      const int z = bitLength(p5);  // 2^(z-1) <= 5^|q| < 2^z
      U128 t = 0;
      int floor_log2_5q = 0;
      if (q >= 0) {
        t = p5 << (128 - z);
        floor_log2_5q = z - 1;
      } else {
        // floor(2^(127+z) / 5^-q), bit by bit: the leading 1, then 127+z zeros
        U128 rem = 1;
        for (int i = 0; i < 127 + z; ++i) {
          rem <<= 1;
          t <<= 1;
          if (rem >= p5) {
            rem -= p5;
            t |= 1;
          }
        }
        floor_log2_5q = -z;  // 5^q lies in (2^-z, 2^(1-z))
      }
      hi[q - kMinQ] = static_cast<std::uint64_t>(t >> 64);
      lo[q - kMinQ] = static_cast<std::uint64_t>(t);
      if (((217706 * q) >> 16) != q + floor_log2_5q) exponents_ok = false;
    }
  }
};
inline constexpr Pow5Table kPow5{};
static_assert(kPow5.exponents_ok, "(217706 q) >> 16 must be floor(q log2 10) over the table");
static_assert(kPow5.hi[-kMinQ] == std::uint64_t{1} << 63 && kPow5.lo[-kMinQ] == 0, "5^0 is 2^127");
}  // namespace pow5_detail

// w * 10^q correctly rounded to a double (round to nearest, ties to even, as std::from_chars),
// for w != 0 and q in [kMinQ, kMaxQ]: the 64-bit w times the 128-bit power of five gives the
// top 54 bits and the rounding direction. False, leaving `out` alone, when the product cannot
// decide: the value within one unit of the product's 128th bit of a midpoint between two
// doubles (exact midpoints among them); the caller then asks std::from_chars.
[[gnu::always_inline]] inline bool eiselLemire(std::uint64_t w, int q, bool negative, double& out) {
  using pow5_detail::U128;
  const int lz = std::countl_zero(w);
  w <<= lz;
  const auto i = static_cast<std::size_t>(q - pow5_detail::kMinQ);
  const U128 p = static_cast<U128>(w) * pow5_detail::kPow5.hi[i];
  std::uint64_t hi = static_cast<std::uint64_t>(p >> 64), mid = static_cast<std::uint64_t>(p);
  const int upper = static_cast<int>(hi >> 63);  // the product's leading bit: 191 or 190
  const int shift = 9 + upper;                   // hi >> shift: the 53 bits and the round bit
  const std::uint64_t rmask = (std::uint64_t{2} << shift) - 1;  // the round bit and the bits below
  const std::uint64_t half = std::uint64_t{1} << shift;
  // w * lo adds less than one unit to hi: only a hi next to the midpoint needs it.
  if ((hi & rmask) - (half - 1) <= 1) {
    const U128 p2 = static_cast<U128>(w) * pow5_detail::kPow5.lo[i];
    const auto add = static_cast<std::uint64_t>(p2 >> 64);
    mid += add;
    hi += mid < add ? 1 : 0;
    // the true value lies in [hi:mid, hi:mid + 2) units of mid: undecided next to the midpoint
    if (((hi & rmask) == half && mid == 0) || ((hi & rmask) == half - 1 && mid == ~std::uint64_t{0}))
      return false;
  }
  std::uint64_t m = ((hi >> shift) + 1) >> 1;  // 53 bits rounded (no midpoint comes here)
  int biased = ((217706 * q) >> 16) + 63 + upper - lz + 1023;
  if (m == std::uint64_t{1} << 53) {  // rounded up to the next power of two
    m >>= 1;
    ++biased;
  }
  // the table's range keeps the result normal and finite (1e-54 .. 1e74)
  const std::uint64_t bits = (negative ? std::uint64_t{1} << 63 : 0) |
                             (static_cast<std::uint64_t>(biased) << 52) | (m & ((std::uint64_t{1} << 52) - 1));
  out = std::bit_cast<double>(bits);
  return true;
}

// Converts a scanned number [p, end) to double, correctly rounded (as std::from_chars): a
// mantissa below 2^53 times or divided by an exact power of ten <= 1e22 is one correctly rounded
// IEEE multiplication or division (Clinger 1990); other exact mantissas of up to 19 digits take eiselLemire,
// and so do longer ones when their 19-digit truncation w and w + 1 round to the same double (the
// value lies between them). Anything else (far exponents, subnormals, undecided products) goes
// to std::from_chars.
[[gnu::always_inline]] inline NumStatus convertNumber(const NumScan& s, const char* p, const char* end,
                                                     bool decimal_comma, double& out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const bool in_table = s.exp10 >= pow5_detail::kMinQ && s.exp10 <= pow5_detail::kMaxQ;
  if (s.sig_digits <= 19) {
    if (s.mant < (std::uint64_t{1} << 53) && s.exp10 >= -22 && s.exp10 <= 22) {
      // both operands exact: one correctly rounded product or quotient (Clinger 1990); the
      // quotient is the common case of logged values (-0.0104320657 = 104320657 / 1e10)
      const double w = static_cast<double>(s.mant);
      const double v = s.exp10 >= 0 ? w * kPow10[s.exp10] : w / kPow10[-s.exp10];
      out = s.negative ? -v : v;
      return NumStatus::Ok;
    }
    if (s.mant == 0 && in_table) {
      out = s.negative ? -0.0 : 0.0;
      return NumStatus::Ok;
    }
    if (in_table && eiselLemire(s.mant, s.exp10, s.negative, out)) return NumStatus::Ok;
  } else if (in_table && s.mant != 0) {
    double a = 0, b = 0;
    if (eiselLemire(s.mant, s.exp10, s.negative, a) && eiselLemire(s.mant + 1, s.exp10, s.negative, b) &&
        std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) {
      out = a;
      return NumStatus::Ok;
    }
  }
  return convertNumber(p, end, decimal_comma, out);
}

// Exact time stamps: value * 1e-18 in the time unit, as a 128-bit integer, so that epoch seconds
// with 9 decimals and int64 nanosecond ticks near 2^63 keep every digit.
using TimeFixed = __int128;
inline constexpr int kTimeFracDigits = 18;

namespace time_detail {
constexpr TimeFixed pow10(int n) {
  TimeFixed r = 1;
  for (int i = 0; i < n; ++i) r *= 10;
  return r;
}
struct Pow10Table {
  TimeFixed p[38];
  constexpr Pow10Table() : p{} {
    for (int i = 0; i < 38; ++i) p[i] = pow10(i);
  }
};
inline constexpr Pow10Table kPow10{};
}  // namespace time_detail

// Parses the scanned number [p, end) exactly; false when it does not fit (|t| >~ 1.7e20 units).
// `integral` tells whether the value is a whole number of time units.
inline bool toTimeFixed(const char* p, const char* end, char point, TimeFixed& out, bool& integral) {
  bool neg = false;
  if (p < end && (*p == '+' || *p == '-')) {
    neg = *p == '-';
    ++p;
  }
  constexpr TimeFixed kLimit = static_cast<TimeFixed>(1) << 124;
  // Fast path: up to 19 significant digits in a uint64, no exponent.
  std::uint64_t m64 = 0;
  int digits = 0, frac = 0, trailing_zeros = 0;
  bool in_frac = false;
  const char* q = p;
  for (; q < end; ++q) {
    char c = *q;
    if (c == point && !in_frac) {
      in_frac = true;
      continue;
    }
    if (!isDigit(c)) break;
    if (digits == 0 && c == '0') {  // leading zeros do not count
      if (in_frac) ++frac;
      continue;
    }
    if (digits == 19) break;  // slow path
    m64 = m64 * 10 + static_cast<std::uint64_t>(c - '0');
    ++digits;
    if (in_frac) ++frac;
    trailing_zeros = c == '0' ? trailing_zeros + 1 : 0;
  }
  if ((q == end || !(isDigit(*q) || *q == 'e' || *q == 'E' || *q == point)) && frac <= kTimeFracDigits) {
    TimeFixed v = static_cast<TimeFixed>(m64) * time_detail::kPow10.p[kTimeFracDigits - frac];
    integral = frac == 0 || trailing_zeros >= frac || m64 == 0;
    out = neg ? -v : v;
    return true;
  }
  // General path: any digit count, an exponent.
  TimeFixed mant = 0;
  int exp10 = 0;  // value = mant * 10^exp10
  in_frac = false;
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
    } else if (!in_frac) {
      ++exp10;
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
  int shift = exp10 + kTimeFracDigits;  // value * 1e18 = mant * 10^shift
  integral = true;
  if (mant == 0) {  // "0e99999": no scaling loop
    out = 0;
    return true;
  }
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
  constexpr TimeFixed kOne = time_detail::pow10(kTimeFracDigits);
  if (mant % kOne != 0) integral = false;
  out = neg ? -mant : mant;
  return true;
}

// The time stamp of a number scanned as s, exactly as toTimeFixed gives it, when its mantissa is
// exact and it has at most kTimeFracDigits decimals (no multiply can overflow then): false
// otherwise (then toTimeFixed). `integral` is only cleared, and only tested while it is set
// (the caller keeps it for the whole region, so the division runs until one stamp has a fraction).
[[gnu::always_inline]] inline bool scannedTimeFixed(const NumScan& s, TimeFixed& out, bool& integral) {
  if (s.sig_digits > 19 || s.exp10 > 0 || s.exp10 < -kTimeFracDigits) return false;
  const TimeFixed v = static_cast<TimeFixed>(s.mant) * time_detail::kPow10.p[kTimeFracDigits + s.exp10];
  if (integral && s.exp10 < 0 && s.mant % static_cast<std::uint64_t>(time_detail::kPow10.p[-s.exp10]) != 0)
    integral = false;
  out = s.negative ? -v : v;
  return true;
}

inline double timeFixedToDouble(TimeFixed v) {
  // One rounding either way; steps and stamps within int64 (|v| < 9.2e18, 9 s in s units)
  // take the hardware conversion instead of the 128-bit library call.
  const auto n = static_cast<std::int64_t>(v);
  if (n == v) return static_cast<double>(n) * 1e-18;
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
