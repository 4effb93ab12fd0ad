// Locale-free number and string formatting for the text files Allanite writes (CSV, JSON, YAML).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

namespace allanite {

// `digits` significant digits in the shorter of fixed/scientific form; "nan", "inf", "-inf".
std::string formatNumber(double value, int digits);
// The shortest text that reads back to exactly `value` (std::to_chars round trip).
std::string formatExact(double value);
// JSON number: the exact round-trip form, or `null` for NaN and infinities (JSON has none).
std::string jsonNumber(double value);
// JSON string literal with the required escapes (input is taken as UTF-8 and passed through).
std::string jsonString(std::string_view text);
// CSV field after RFC 4180: quoted (with doubled quotes) only when it holds , " CR or LF.
std::string csvField(std::string_view text);

}  // namespace allanite
