// Streaming ADEV (octave, non-overlapping) and OADEV (bounded tau range).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "allanite/confidence.hpp"
#include "allanite/streaming.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

constexpr int kMaxLevels = 62;

}  // namespace

StreamingAllan::StreamingAllan(const StreamingOptions& options) : options_(options) {
  levels_.reserve(kMaxLevels);
  if (options_.max_overlap_m > 0) {
    for (std::int64_t m = 1; m <= options_.max_overlap_m && m <= (std::int64_t{1} << 40); m *= 2) overlap_m_.push_back(m);
    hist_.reserve(static_cast<std::size_t>(4 * overlap_m_.back() + 65536));
    overlap_sum_.assign(overlap_m_.size(), 0.0L);
  }
}

void StreamingAllan::push(std::span<const double> samples) {
  const std::size_t first_new = hist_.size();
  for (double v : samples) {
    ++samples_;
    if (!std::isfinite(v)) {
      ++non_finite_;
      continue;
    }
    long double u = 0.0L;
    switch (options_.kind) {
      case DataKind::Rate: u = static_cast<long double>(options_.tau0) * v; break;
      case DataKind::Increment: u = v; break;
      case DataKind::Phase:
        if (samples_ == 1) {  // the first phase point is the origin
          last_phase_sample_ = v;
          points_ = 1;
          if (!overlap_m_.empty()) hist_.push_back(0.0);
          continue;
        }
        u = static_cast<long double>(v) - last_phase_sample_;
        last_phase_sample_ = v;
        break;
    }
    addIncrement(u);
  }
  if (!overlap_m_.empty()) overlapChunk(first_new);
}

void StreamingAllan::overlapChunk(std::size_t first_new) {
  const auto size = static_cast<std::int64_t>(hist_.size());
  for (std::size_t k = 0; k < overlap_m_.size(); ++k) {
    const std::int64_t m = overlap_m_[k];
    // New points t (global) with t >= 2m; the window keeps >= 2 max_m points before them.
    const std::int64_t lo = std::max<std::int64_t>(static_cast<std::int64_t>(first_new), 2 * m - hist_base_);
    if (lo >= size) continue;
    overlap_sum_[k] += detail::partialSum(detail::SumKind::Oadev, hist_.data(), size, m, lo - 2 * m, size - 2 * m);
  }
  // Drop what no future term needs, re-basing so that the stored phase stays small (a linear
  // phase drift from the offset estimate would otherwise grow without bound).
  const auto keep = static_cast<std::size_t>(2 * overlap_m_.back());
  if (hist_.size() > 2 * keep + 65536) {
    const std::size_t drop = hist_.size() - keep;
    const double c = hist_[drop];
    for (std::size_t i = 0; i < keep; ++i) hist_[i] = hist_[drop + i] - c;
    hist_.resize(keep);
    hist_base_ += static_cast<std::int64_t>(drop);
    phase_ -= c;
  }
}

void StreamingAllan::addIncrement(long double u) {
  if (!have_offset_) {
    // A constant offset is a linear phase trend, which none of the differences sees; removing
    // the first increment keeps the cluster sums at noise size (1 g on 1e-7 noise).
    offset_ = u;
    have_offset_ = true;
    if (points_ == 0) {  // rate / increment: the origin x_0 = 0
      points_ = 1;
      if (!overlap_m_.empty()) hist_.push_back(0.0);
    }
  }
  u -= offset_;
  // Overlapping: the phase point joins the window, summed per chunk in overlapChunk.
  phase_ += u;
  ++points_;
  if (!overlap_m_.empty()) hist_.push_back(static_cast<double>(phase_));
  // Non-overlapping: the level-0 cluster is the increment itself; complete clusters cascade up.
  long double c = u;
  for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxLevels); ++k) {
    if (k == levels_.size()) levels_.emplace_back();
    Level& level = levels_[k];
    if (k > 0) {
      if (!level.half) {
        level.partial = c;
        level.half = true;
        return;
      }
      c += level.partial;
      level.half = false;
    }
    if (level.has_prev) level.sum_sq_diff += (c - level.prev) * (c - level.prev);
    level.prev = c;
    level.has_prev = true;
    level.sum += c;
    level.sum_sq += c * c;
    ++level.clusters;
  }
}

Result<StreamingAllan::Curves> StreamingAllan::finish() const {
  if (!(options_.tau0 > 0.0) || !std::isfinite(options_.tau0))
    return Error{ErrorCode::Usage, "the sample period must be positive and finite", "", 0, 0};
  if (non_finite_ > 0)
    return Error{ErrorCode::Number, std::to_string(non_finite_) + " samples are not finite", "", 0, 0};
  if (points_ < 3) return Error{ErrorCode::TooShort, "fewer than 3 phase points", "", 0, 0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool ci = options_.ci_level > 0.0 && options_.ci_level < 1.0;
  const double t0 = options_.tau0;
  Curves out;
  out.samples = samples_;
  std::vector<std::optional<int>> alphas;
  std::optional<int> last_alpha;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const Level& level = levels_[k];
    const std::int64_t terms = level.clusters - 1;
    if (terms < 1) break;
    const std::int64_t m = std::int64_t{1} << k;
    DevPoint p;
    p.m = m;
    p.tau = static_cast<double>(m) * t0;
    p.n = terms;
    const long double md = static_cast<long double>(m);
    // S_{j+1} - S_j is the phase second difference x_{(j+2)m} - 2x_{(j+1)m} + x_{jm}.
    p.dev = std::sqrt(static_cast<double>(level.sum_sq_diff / (2.0L * terms * md * md * t0 * t0)));
    p.dev_lo = p.dev_hi = p.alpha = p.edf = nan;
    // B1 per octave (as identifyNoise: not below 4 clusters, where the previous alpha is
    // carried, and never above the alpha of a shorter tau).
    std::optional<int> alpha = last_alpha;
    if (ci && level.clusters >= 4) {
      const long double n = static_cast<long double>(level.clusters);
      const long double var = (level.sum_sq - level.sum * level.sum / n) / (n - 1.0L);
      const long double avar = level.sum_sq_diff / (2.0L * terms);
      if (avar > 0.0L) alpha = alphaFromB1(static_cast<double>(var / avar), level.clusters, 2);
      if (alpha && last_alpha && *alpha > *last_alpha) alpha = last_alpha;
    }
    if (ci && alpha) {
      last_alpha = alpha;
      p.alpha = *alpha;
      p.edf = edfFor(Statistic::Adev, *alpha, m, points_);
      const DevInterval iv = chiSquareInterval(p.dev, p.edf, options_.ci_level);
      p.dev_lo = iv.lo;
      p.dev_hi = iv.hi;
    }
    alphas.push_back(alpha);
    out.adev.push_back(p);
  }
  for (std::size_t k = 0; k < overlap_m_.size(); ++k) {
    const std::int64_t m = overlap_m_[k];
    const std::int64_t terms = points_ - 2 * m;
    if (terms < 1) break;
    DevPoint p;
    p.m = m;
    p.tau = static_cast<double>(m) * t0;
    p.n = terms;
    const long double md = static_cast<long double>(m);
    p.dev = std::sqrt(static_cast<double>(overlap_sum_[k] / (2.0L * terms * md * md * t0 * t0)));
    p.dev_lo = p.dev_hi = p.alpha = p.edf = nan;
    if (ci && k < alphas.size() && alphas[k]) {
      p.alpha = *alphas[k];
      p.edf = edfFor(Statistic::Oadev, *alphas[k], m, points_);
      const DevInterval iv = chiSquareInterval(p.dev, p.edf, options_.ci_level);
      p.dev_lo = iv.lo;
      p.dev_hi = iv.hi;
    }
    out.oadev.push_back(p);
  }
  return out;
}

}  // namespace allanite
