// The per-block extremes of one axis's samples, so that the time-series view's min/max envelope
// of any range (a whole 10-hour log or a zoom into it) reads the blocks inside the range and the
// samples at its two ends only, instead of every sample of the range at each redraw.
// Qt-free. SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "allanite/series.hpp"

namespace allanite::ui {

class EnvelopeIndex {
 public:
  static constexpr std::int64_t kBlock = 256;  // samples per block: 1/16 of the samples' memory

  EnvelopeIndex() = default;
  // Scans samples once (finite values; they must outlive no use: extremes() takes them again).
  explicit EnvelopeIndex(std::span<const double> samples);

  // The first smallest and the last largest of samples[b, e), b < e, with their indices: what
  // std::minmax_element returns, from the blocks inside the range and the samples outside them.
  struct Extremes {
    std::int64_t lo = 0, hi = 0;
    double lo_value = 0.0, hi_value = 0.0;
  };
  [[nodiscard]] Extremes extremes(std::span<const double> samples, std::int64_t b, std::int64_t e) const;
  [[nodiscard]] std::int64_t size() const { return size_; }

 private:
  std::int64_t size_ = 0;
  std::vector<double> min_, max_;             // per block
  std::vector<std::uint8_t> min_at_, max_at_;  // their offsets within the block
};

// One index per axis of a run, shared by the document and the time-series view.
using RunEnvelopes = std::shared_ptr<const std::vector<EnvelopeIndex>>;
// The indexes of every run of the session, in run order, on up to two threads (thread-safe).
std::vector<RunEnvelopes> buildEnvelopes(const Session& session);

}  // namespace allanite::ui
