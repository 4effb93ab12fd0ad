// libFuzzer harness over the importer's text parser (importBuffer). The first byte picks options
// so that the delimiter, decimal-comma, rate, time and gap-policy paths are all reached.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "allanite/import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace allanite;
  if (size < 1) return 0;
  const std::uint8_t sel = data[0];
  ImportOptions o;
  switch (sel & 7) {
    case 1: o.delimiter = ','; break;
    case 2: o.delimiter = ';'; break;
    case 3: o.delimiter = '\t'; break;
    case 4: o.delimiter = ' '; break;
    default: break;
  }
  o.decimal_comma = (sel & 8) != 0 && o.delimiter != ',';
  if (sel & 16) o.rate_hz = 100.0;
  o.gaps = (sel >> 5) % 3 == 0 ? GapPolicy::Stop : (sel >> 5) % 3 == 1 ? GapPolicy::Split : GapPolicy::Ignore;
  if ((sel >> 5) == 7) o.time_unit = TimeUnit::Nanoseconds;
  std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  auto r = importBuffer(text, "fuzz.csv", o);
  if (r) {
    // touch the result so that the sanitizers see every sample
    double sum = 0;
    for (const auto& run : r->runs)
      for (const auto& ax : run.axes)
        for (double v : ax.data) sum += v;
    (void)sum;
  } else {
    (void)r.error().toString();
  }
  return 0;
}
