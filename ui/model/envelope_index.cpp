// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/envelope_index.hpp"

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>

namespace allanite::ui {
namespace {

using Extremes = EnvelopeIndex::Extremes;

// std::minmax_element's answer for samples[b, e): the first smallest and the last largest.
Extremes scan(const double* s, std::int64_t b, std::int64_t e) {
  Extremes x{b, b, s[b], s[b]};
  for (std::int64_t i = b + 1; i < e; ++i) {
    if (s[i] < x.lo_value) {
      x.lo_value = s[i];
      x.lo = i;
    }
    if (!(s[i] < x.hi_value)) {
      x.hi_value = s[i];
      x.hi = i;
    }
  }
  return x;
}

// The extremes of two neighbouring pieces, a before b, with the same ties as one scan.
void merge(Extremes& a, const Extremes& b) {
  if (b.lo_value < a.lo_value) {
    a.lo_value = b.lo_value;
    a.lo = b.lo;
  }
  if (!(b.hi_value < a.hi_value)) {
    a.hi_value = b.hi_value;
    a.hi = b.hi;
  }
}

}  // namespace

EnvelopeIndex::EnvelopeIndex(std::span<const double> samples) : size_(static_cast<std::int64_t>(samples.size())) {
  const std::int64_t blocks = size_ / kBlock;  // whole blocks only: a range's tail is scanned
  min_.resize(static_cast<std::size_t>(blocks));
  max_.resize(static_cast<std::size_t>(blocks));
  min_at_.resize(static_cast<std::size_t>(blocks));
  max_at_.resize(static_cast<std::size_t>(blocks));
  for (std::int64_t k = 0; k < blocks; ++k) {
    const Extremes x = scan(samples.data(), k * kBlock, (k + 1) * kBlock);
    const auto i = static_cast<std::size_t>(k);
    min_[i] = x.lo_value;
    max_[i] = x.hi_value;
    min_at_[i] = static_cast<std::uint8_t>(x.lo - k * kBlock);
    max_at_[i] = static_cast<std::uint8_t>(x.hi - k * kBlock);
  }
}

EnvelopeIndex::Extremes EnvelopeIndex::extremes(std::span<const double> samples, std::int64_t b, std::int64_t e) const {
  const std::int64_t first_block = (b + kBlock - 1) / kBlock;                   // first whole block in range
  const std::int64_t end_block = std::min<std::int64_t>(e / kBlock, static_cast<std::int64_t>(min_.size()));
  if (end_block <= first_block) return scan(samples.data(), b, e);
  const std::int64_t inner_b = first_block * kBlock, inner_e = end_block * kBlock;
  Extremes x = b < inner_b ? scan(samples.data(), b, inner_b) : Extremes{};
  bool have = b < inner_b;
  for (std::int64_t k = first_block; k < end_block; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const Extremes blk{k * kBlock + min_at_[i], k * kBlock + max_at_[i], min_[i], max_[i]};
    if (have) {
      merge(x, blk);
    } else {
      x = blk;
      have = true;
    }
  }
  if (inner_e < e) merge(x, scan(samples.data(), inner_e, e));
  return x;
}

std::vector<RunEnvelopes> buildEnvelopes(const Session& session) {
  std::vector<std::vector<EnvelopeIndex>> built(session.runs.size());
  std::vector<std::pair<std::size_t, std::size_t>> axes;  // (run, axis)
  std::int64_t total = 0;
  for (std::size_t r = 0; r < session.runs.size(); ++r) {
    built[r].resize(session.runs[r].axes.size());
    for (std::size_t a = 0; a < session.runs[r].axes.size(); ++a) {
      axes.emplace_back(r, a);
      total += static_cast<std::int64_t>(session.runs[r].axes[a].data.size());
    }
  }
  // One scan of every sample (a 10-hour 6-axis log: 2.2e8 samples, a few hundred ms); the
  // axes alternate between two threads when there is much to scan.
  auto build = [&](std::size_t from, std::size_t step) {
    for (std::size_t k = from; k < axes.size(); k += step) {
      const auto [r, a] = axes[k];
      built[r][a] = EnvelopeIndex(session.runs[r].axes[a].data);
    }
  };
  std::thread other;
  std::exception_ptr failed;
  if (total >= (std::int64_t{1} << 22) && axes.size() >= 2) {
    try {
      other = std::thread([&] {
        try {
          build(1, 2);
        } catch (...) {
          failed = std::current_exception();
        }
      });
    } catch (const std::system_error&) {  // no thread: all on this one
    }
  }
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{other};
  build(0, other.joinable() ? 2 : 1);
  if (other.joinable()) other.join();
  if (failed) std::rethrow_exception(failed);
  std::vector<RunEnvelopes> out;
  for (auto& run : built) out.push_back(std::make_shared<const std::vector<EnvelopeIndex>>(std::move(run)));
  return out;
}

}  // namespace allanite::ui
