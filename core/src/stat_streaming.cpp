// Streaming Allan-family statistics on octave taus: ADEV/HDEV from cluster-sum levels, the
// overlapping ones from a window of the phase and, past the window, from a phase file.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <system_error>
#include <thread>

#include "allanite/confidence.hpp"
#include "allanite/streaming.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

constexpr int kMaxLevels = 62;
constexpr std::int64_t kBlock = 4096;       // terms summed in double before a long double add
constexpr std::int64_t kRead = 131072;      // phase points per read buffer (1 MB)
constexpr std::int64_t kSlack = 2 * 65536;  // window room beyond 2 * keep (one streamFile chunk and more)

std::size_t idx(Statistic s) { return static_cast<std::size_t>(s); }

// TOTVAR's reflected terms (SP 1065: x*_{-j} = 2x_0 - x_j, x*_{N-1+j} = 2x_{N-1} - x_{N-1-j}) at
// centres i in [1, m-1] and [N-m, N-2]; interior centres are the OADEV terms. read(first, count,
// out) gives phase points; needs N >= 2m + 1.
template <class Read>
bool totdevEdges(std::int64_t n, std::int64_t m, Read read, long double& sum) {
  std::vector<double> a(static_cast<std::size_t>(kRead)), b(a.size()), c(a.size());
  double x0 = 0.0, xl = 0.0;
  if (!read(0, 1, &x0) || !read(n - 1, 1, &xl)) return false;
  // start: (2x_0 - x_{m-i}) - 2x_i + x_{i+m}, i = 1 .. m-1
  for (std::int64_t i0 = 1; i0 < m; i0 += kRead) {
    const std::int64_t len = std::min(kRead, m - i0);
    // x_{m-i} for i = i0 .. i0+len-1 is x_{m-i0-len+1} .. x_{m-i0}, reversed
    if (!read(m - i0 - len + 1, len, a.data()) || !read(i0, len, b.data()) || !read(i0 + m, len, c.data()))
      return false;
    double s = 0.0;
    for (std::int64_t k = 0; k < len; ++k) {
      const double t = (2.0 * x0 - a[static_cast<std::size_t>(len - 1 - k)]) - 2.0 * b[static_cast<std::size_t>(k)] +
                       c[static_cast<std::size_t>(k)];
      s += t * t;
    }
    sum += s;
  }
  // end: x_{i-m} - 2x_i + (2x_{N-1} - x_{2N-2-i-m}), i = N-m .. N-2
  for (std::int64_t i0 = n - m; i0 <= n - 2; i0 += kRead) {
    const std::int64_t len = std::min(kRead, n - 1 - i0);
    // x_{2N-2-i-m} for i = i0 .. i0+len-1 runs down from 2N-2-i0-m
    const std::int64_t top = 2 * n - 2 - i0 - m;
    if (!read(i0 - m, len, a.data()) || !read(i0, len, b.data()) || !read(top - len + 1, len, c.data())) return false;
    double s = 0.0;
    for (std::int64_t k = 0; k < len; ++k) {
      const double t = a[static_cast<std::size_t>(k)] - 2.0 * b[static_cast<std::size_t>(k)] +
                       (2.0 * xl - c[static_cast<std::size_t>(len - 1 - k)]);
      s += t * t;
    }
    sum += s;
  }
  return true;
}

}  // namespace

// The overlapping sums of one octave m over term indices j, fed in order (SP 1065):
//   d_j = x_{j+2m} - 2x_{j+m} + x_j             OADEV (j < N-2m); TOTDEV's interior terms
//   h_j = x_{j+3m} - 3x_{j+2m} + 3x_{j+m} - x_j  OHDEV (j < N-3m), = d_{j+m} - d_j
//   MDEV's inner sum s_j = sum_{i=j}^{j+m-1} d_i = s_0 + H_j with H_j = sum_{i<j} h_i, so
//   sum_j s_j^2 = T s_0^2 + 2 s_0 sum_j H_j + sum_j H_j^2 over its T = N-3m+1 terms: s_0 (the
//   first m d's) need not be known before the h's are summed.
struct StreamingAllan::OctaveSums {
  std::int64_t m = 0;
  std::int64_t d_next = 0, h_next = 0;  // next term index of each
  long double dd = 0.0L, hh = 0.0L;     // sums of d^2 and h^2
  long double s0 = 0.0L;                // sum of d_j for j < m
  long double H = 0.0L, sum_H = 0.0L, sum_H2 = 0.0L;

  // d_j for j = d_next .. d_next + count - 1; xk[i] = x_{j + k m} at j = d_next + i.
  void dTerms(const double* x0, const double* x1, const double* x2, std::int64_t count) {
    for (std::int64_t b = 0; b < count; b += kBlock) {
      const std::int64_t e = std::min(count, b + kBlock);
      double a0 = 0.0, a1 = 0.0, s = 0.0;
      const std::int64_t s_end = std::clamp<std::int64_t>(m - (d_next + b), 0, e - b) + b;  // j < m
      std::int64_t i = b;
      for (; i < s_end; ++i) {
        const double d = x2[i] - 2.0 * x1[i] + x0[i];
        s += d;
        a0 += d * d;
      }
      for (; i + 2 <= e; i += 2) {
        const double d0 = x2[i] - 2.0 * x1[i] + x0[i];
        const double d1 = x2[i + 1] - 2.0 * x1[i + 1] + x0[i + 1];
        a0 += d0 * d0;
        a1 += d1 * d1;
      }
      for (; i < e; ++i) {
        const double d = x2[i] - 2.0 * x1[i] + x0[i];
        a0 += d * d;
      }
      dd += static_cast<long double>(a0) + a1;
      s0 += s;
    }
    d_next += count;
  }

  // h_j for j = h_next .. h_next + count - 1 (the MDEV term j is taken with H_j before h_j).
  void hTerms(const double* x0, const double* x1, const double* x2, const double* x3, std::int64_t count) {
    for (std::int64_t b = 0; b < count; b += kBlock) {
      const std::int64_t e = std::min(count, b + kBlock);
      double a = 0.0, hl = 0.0, sh = 0.0, sh2 = 0.0;  // H_j - H at the block start, in double
      for (std::int64_t i = b; i < e; ++i) {
        const double h = x3[i] - 3.0 * x2[i] + 3.0 * x1[i] - x0[i];
        a += h * h;
        sh += hl;
        sh2 += hl * hl;
        hl += h;
      }
      const auto len = static_cast<long double>(e - b);
      hh += a;
      sum_H += len * H + sh;
      sum_H2 += len * H * H + 2.0L * H * sh + sh2;
      H += hl;
    }
    h_next += count;
  }

  // The MDEV numerator once every h (j < N-3m) is in: adds the last term, j = N-3m.
  [[nodiscard]] long double mdevSum(std::int64_t terms) const {
    const long double sH = sum_H + H, sH2 = sum_H2 + H * H;
    return static_cast<long double>(terms) * s0 * s0 + 2.0L * s0 * sH + sH2;
  }
};

std::int64_t StreamingOptions::windowPoints() const {
  int span = 0;
  for (Statistic s : stats) {
    if (s == Statistic::Mdev || s == Statistic::Tdev || s == Statistic::Ohdev) span = 3;
    else if ((s == Statistic::Oadev || s == Statistic::Totdev) && span < 2) span = 2;
  }
  if (span == 0) return 0;
  const std::int64_t m = std::max<std::int64_t>(window_m, 0);
  const bool totdev = std::find(stats.begin(), stats.end(), Statistic::Totdev) != stats.end();
  return 2 * (span * m + 2) + kSlack + (totdev ? 2 * m + 1 : 0);  // TOTDEV also keeps the first 2m + 1
}

const std::vector<DevPoint>* StreamingAllan::Curves::curve(Statistic stat) const {
  for (const auto& c : curves)
    if (c.stat == stat) return &c.points;
  return nullptr;
}

StreamingAllan::StreamingAllan(const StreamingOptions& options) : options_(options) {
  levels_.reserve(kMaxLevels);
  for (Statistic s : options_.stats) want_[idx(s)] = true;
  if (want_[idx(Statistic::Mdev)] || want_[idx(Statistic::Tdev)] || want_[idx(Statistic::Ohdev)]) span_ = 3;
  else if (want_[idx(Statistic::Oadev)] || want_[idx(Statistic::Totdev)]) span_ = 2;
  if (span_ > 0) {
    for (std::int64_t m = 1; m <= options_.window_m && m <= (std::int64_t{1} << 40); m *= 2)
      octaves_.push_back({m});
    // once, at the bound: growing by doubling would touch up to twice the window (the pages of
    // the reserve are only committed as the window fills them)
    const std::int64_t bound = options_.windowPoints();
    hist_.reserve(static_cast<std::size_t>(bound <= (std::int64_t{1} << 32) ? bound : std::int64_t{1} << 24));
  }
}

StreamingAllan::~StreamingAllan() {
  if (spill_) std::fclose(spill_);
}

void StreamingAllan::push(std::span<const double> samples) {
  // With a second thread the increments of this push are kept (16 bytes each, a buffer reused
  // from push to push; pushes longer than kOverlapMax go the serial way), the window sums of
  // its phase points run there while this thread takes the cluster levels: each sum sees the
  // same values in the same order as the serial loop.
  constexpr std::size_t kOverlapMax = std::size_t{1} << 20;
  const bool overlap = options_.threads >= 2 && span_ > 0 && !octaves_.empty() && samples.size() >= 4096 &&
                       samples.size() <= kOverlapMax;
  if (overlap) incs_.clear();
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
          if (span_ > 0) hist_.push_back(0.0);
          continue;
        }
        u = static_cast<long double>(v) - last_phase_sample_;
        last_phase_sample_ = v;
        break;
    }
    const long double w = addPhase(u);
    if (overlap) incs_.push_back(w);
    else addLevels(w);
  }
  if (overlap) {
    // The window octaves on a second thread beside the levels; without a thread this one does
    // both. The thread is joined on every way out (a joinable std::thread must not be destroyed).
    std::thread window;
    try {
      window = std::thread([this] { windowChunk(); });
    } catch (const std::system_error&) {
    }
    struct Join {
      std::thread& t;
      ~Join() {
        if (t.joinable()) t.join();
      }
    } join{window};
    for (long double w : incs_) addLevels(w);
    if (!window.joinable()) windowChunk();
  } else if (span_ > 0) {
    windowChunk();
  }
  if (overlap || span_ > 0) {
    const std::int64_t top = octaves_.empty() ? 0 : octaves_.back().m;
    if (static_cast<std::int64_t>(hist_.size()) > 2 * (span_ * top + 2) + kSlack / 2) compact();
  }
}


void StreamingAllan::windowChunk() {
  // TOTDEV's start edges of the window octaves read x_0 .. x_{2m}, kept before the window moves.
  if (want_[idx(Statistic::Totdev)] && !octaves_.empty() && hist_base_ == 0) {
    const auto want = static_cast<std::size_t>(2 * octaves_.back().m + 1);
    for (std::size_t i = head_.size(); i < want && i < hist_.size(); ++i) head_.push_back(hist_[i]);
  }
  const bool want_h = want_[idx(Statistic::Ohdev)] || want_[idx(Statistic::Mdev)] || want_[idx(Statistic::Tdev)];
  const std::int64_t end = hist_base_ + static_cast<std::int64_t>(hist_.size());  // global index past the last point
  const double* x = hist_.data();
  for (auto& o : octaves_) {
    const std::int64_t m = o.m;
    if (const std::int64_t count = end - 2 * m - o.d_next; count > 0) {
      const double* p = x + (o.d_next - hist_base_);
      o.dTerms(p, p + m, p + 2 * m, count);
    }
    if (!want_h) continue;
    if (const std::int64_t count = end - 3 * m - o.h_next; count > 0) {
      const double* p = x + (o.h_next - hist_base_);
      o.hTerms(p, p + m, p + 2 * m, p + 3 * m, count);
    }
  }
}

void StreamingAllan::compact() {
  // Keep what the next terms of the longest window octave read (x_j .. x_{j+3m} from the next j),
  // re-basing so that the stored phase stays small (a linear phase drift from the offset
  // estimate would otherwise grow without bound); the dropped points go to the phase file.
  const std::int64_t top = octaves_.empty() ? 0 : octaves_.back().m;
  const auto keep = static_cast<std::size_t>(span_ * top + 2);
  if (hist_.size() <= keep) return;
  const std::size_t drop = hist_.size() - keep;
  if (spill_error_.empty()) {
    if (!spill_) {
      std::error_code ec;
      std::string dir = options_.spill_dir;
      if (dir.empty()) dir = std::filesystem::temp_directory_path(ec).string();
      if (dir.empty()) dir = "/tmp";
      std::string name = dir + "/allanite-phase-XXXXXX";
      const int fd = ::mkstemp(name.data());
      if (fd < 0) {
        spill_error_ = "cannot create the phase file in " + dir + ": " + std::strerror(errno);
      } else {
        ::unlink(name.c_str());  // gone with the process, whatever happens
        spill_ = ::fdopen(fd, "w+b");
        if (!spill_) {
          ::close(fd);
          spill_error_ = "cannot open the phase file in " + dir + ": " + std::strerror(errno);
        }
      }
    }
    std::vector<double> buf(std::min<std::size_t>(drop, 65536));
    for (std::size_t i = 0; spill_ && spill_error_.empty() && i < drop; i += buf.size()) {
      const std::size_t len = std::min(buf.size(), drop - i);
      for (std::size_t k = 0; k < len; ++k) buf[k] = static_cast<double>(hist_[i + k] + shift_);
      if (std::fwrite(buf.data(), sizeof(double), len, spill_) != len)
        spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    }
    spilled_ += static_cast<std::int64_t>(drop);
  }
  const double c = hist_[drop];
  for (std::size_t i = 0; i < keep; ++i) hist_[i] = hist_[drop + i] - c;
  hist_.resize(keep);
  hist_base_ += static_cast<std::int64_t>(drop);
  shift_ += c;
  phase_ -= c;
}

bool StreamingAllan::readPhase(std::int64_t first, std::int64_t count, double* out) {
  if (count <= 0) return true;
  if (first < 0 || first + count > points_) return false;
  if (!spill_) {  // the window never moved: it holds the whole record
    if (hist_base_ != 0) return false;
    std::memcpy(out, hist_.data() + first, static_cast<std::size_t>(count) * sizeof(double));
    return true;
  }
  auto* p = reinterpret_cast<char*>(out);
  std::size_t left = static_cast<std::size_t>(count) * sizeof(double);
  auto at = static_cast<off_t>(first * static_cast<std::int64_t>(sizeof(double)));
  while (left > 0) {
    const ssize_t got = ::pread(::fileno(spill_), p, left, at);
    if (got <= 0) {
      if (got < 0 && errno == EINTR) continue;
      spill_error_ = std::string("cannot read the phase file: ") + (got < 0 ? std::strerror(errno) : "short read");
      return false;
    }
    p += got;
    left -= static_cast<std::size_t>(got);
    at += got;
  }
  return true;
}

bool StreamingAllan::fileOctave(OctaveSums& o, std::int64_t n) {
  const std::int64_t m = o.m;
  const std::int64_t dn = n - 2 * m, hn = std::max<std::int64_t>(0, n - 3 * m);
  const bool want_h = want_[idx(Statistic::Ohdev)] || want_[idx(Statistic::Mdev)] || want_[idx(Statistic::Tdev)];
  std::vector<double> b0(static_cast<std::size_t>(kRead)), b1(b0.size()), b2(b0.size()), b3(b0.size());
  for (std::int64_t j = 0; j < dn; j += kRead) {
    const std::int64_t len = std::min(kRead, dn - j);
    if (!readPhase(j, len, b0.data()) || !readPhase(j + m, len, b1.data()) || !readPhase(j + 2 * m, len, b2.data()))
      return false;
    o.dTerms(b0.data(), b1.data(), b2.data(), len);
    if (!want_h || j >= hn) continue;
    const std::int64_t lh = std::min(len, hn - j);
    if (!readPhase(j + 3 * m, lh, b3.data())) return false;
    o.hTerms(b0.data(), b1.data(), b2.data(), b3.data(), lh);
  }
  return true;
}

long double StreamingAllan::addPhase(long double u) {
  if (!have_offset_) {
    // A constant offset is a linear phase trend, which none of the differences sees; removing
    // the first increment keeps the cluster sums at noise size (1 g on 1e-7 noise).
    offset_ = u;
    have_offset_ = true;
    if (points_ == 0) {  // rate / increment: the origin x_0 = 0
      points_ = 1;
      if (span_ > 0) hist_.push_back(0.0);
    }
  }
  u -= offset_;
  phase_ += u;
  ++points_;
  if (span_ > 0) hist_.push_back(static_cast<double>(phase_));
  return u;
}

void StreamingAllan::addLevels(long double u) {
  // Non-overlapping: the level-0 cluster is the increment itself; complete clusters cascade up.
  if (levels_.empty()) levels_.emplace_back();
  Level& l0 = levels_[0];
  const double c0 = static_cast<double>(u);
  if (l0.clusters >= 1) {
    const double d = c0 - prev0_;
    acc0_[0] += d * d;
  }
  if (l0.clusters >= 2) {
    const double h = c0 - 2.0 * prev0_ + prev20_;
    acc0_[1] += h * h;
  }
  prev20_ = prev0_;
  prev0_ = c0;
  acc0_[2] += c0;
  acc0_[3] += c0 * c0;
  ++l0.clusters;
  if (++acc0_n_ == kBlock) flushLevel0();
  long double c = u;
  for (std::size_t k = 1; k < static_cast<std::size_t>(kMaxLevels); ++k) {
    if (k == levels_.size()) levels_.emplace_back();
    Level& level = levels_[k];
    if (!level.half) {
      level.partial = c;
      level.half = true;
      return;
    }
    c += level.partial;
    level.half = false;
    if (level.clusters >= 1) level.sum_sq_diff += (c - level.prev) * (c - level.prev);
    if (level.clusters >= 2) {
      const long double h = c - 2.0L * level.prev + level.prev2;
      level.sum_sq_diff2 += h * h;
    }
    level.prev2 = level.prev;
    level.prev = c;
    level.sum += c;
    level.sum_sq += c * c;
    ++level.clusters;
  }
}

void StreamingAllan::flushLevel0() {
  if (levels_.empty()) return;
  Level& l0 = levels_[0];
  l0.sum_sq_diff += acc0_[0];
  l0.sum_sq_diff2 += acc0_[1];
  l0.sum += acc0_[2];
  l0.sum_sq += acc0_[3];
  acc0_[0] = acc0_[1] = acc0_[2] = acc0_[3] = 0.0;
  acc0_n_ = 0;
}

Result<StreamingAllan::Curves> StreamingAllan::finish() {
  if (finished_) return Error{ErrorCode::Usage, "finish() was called twice", "", 0, 0};
  finished_ = true;
  if (!(options_.tau0 > 0.0) || !std::isfinite(options_.tau0))
    return Error{ErrorCode::Usage, "the sample period must be positive and finite", "", 0, 0};
  if (non_finite_ > 0)
    return Error{ErrorCode::Number, std::to_string(non_finite_) + " samples are not finite", "", 0, 0};
  if (points_ < 3) return Error{ErrorCode::TooShort, "fewer than 3 phase points", "", 0, 0};
  flushLevel0();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool ci = options_.ci_level > 0.0 && options_.ci_level < 1.0;
  const double t0 = options_.tau0;
  const std::int64_t n = points_;
  auto io = [](const std::string& what) { return Error{ErrorCode::Io, what, "", 0, 0}; };

  // Noise exponent per octave from the B1 ratio of the cluster sums (as identifyNoise: not below
  // 4 clusters, where the previous alpha is carried, and never above the alpha of a shorter tau).
  auto alphas = [&](int dmax) {
    std::vector<std::optional<int>> out;
    std::optional<int> last;
    for (const Level& level : levels_) {
      std::optional<int> alpha = last;
      const std::int64_t terms = level.clusters - 1;
      if (ci && level.clusters >= 4 && terms >= 1) {
        const auto c = static_cast<long double>(level.clusters);
        const long double var = (level.sum_sq - level.sum * level.sum / c) / (c - 1.0L);
        const long double avar = level.sum_sq_diff / (2.0L * terms);
        if (avar > 0.0L) alpha = alphaFromB1(static_cast<double>(var / avar), level.clusters, dmax);
        if (alpha && last && *alpha > *last) alpha = last;
      }
      last = alpha;
      out.push_back(alpha);
    }
    return out;
  };
  const auto alpha2 = alphas(2), alpha3 = alphas(3);
  auto point = [&](Statistic stat, std::int64_t m, long double sum) {
    DevPoint p;
    p.m = m;
    p.tau = static_cast<double>(m) * t0;
    p.n = detail::sumTerms(detail::sumKindOf(stat), n, m);
    p.dev = std::sqrt(detail::varianceFromSum(stat, sum, p.n, m, t0));
    p.dev_lo = p.dev_hi = p.alpha = p.edf = nan;
    const auto k = static_cast<std::size_t>(std::countr_zero(static_cast<std::uint64_t>(m)));
    const auto& alpha = noiseIdMaxDifferences(stat) == 3 ? alpha3 : alpha2;
    if (ci && !alpha.empty()) {
      const std::optional<int> a = alpha[std::min(k, alpha.size() - 1)];
      if (a) {
        p.alpha = *a;
        p.edf = edfFor(stat, *a, m, n);
        const DevInterval iv = chiSquareInterval(p.dev, p.edf, options_.ci_level);
        p.dev_lo = iv.lo;
        p.dev_hi = iv.hi;
      }
    }
    return p;
  };

  Curves out;
  out.samples = samples_;
  for (Statistic stat : options_.stats) out.curves.push_back({stat, {}, {}});
  auto curveOf = [&](Statistic stat) -> std::vector<DevPoint>& {
    for (auto& c : out.curves)
      if (c.stat == stat) return c.points;
    return out.curves.front().points;  // not reached: only requested stats are asked for
  };

  // Non-overlapping ADEV and HDEV from the levels.
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const Level& level = levels_[k];
    const std::int64_t m = std::int64_t{1} << k;
    if (want_[idx(Statistic::Adev)] && level.clusters >= 2 && m <= maxAveragingFactor(Statistic::Adev, n))
      curveOf(Statistic::Adev).push_back(point(Statistic::Adev, m, level.sum_sq_diff));
    if (want_[idx(Statistic::Hdev)] && level.clusters >= 3 && m <= maxAveragingFactor(Statistic::Hdev, n))
      curveOf(Statistic::Hdev).push_back(point(Statistic::Hdev, m, level.sum_sq_diff2));
  }
  if (span_ == 0) return out;

  // Overlapping ones: the window octaves are summed; longer octaves come from the phase file.
  std::int64_t m_top = 0;
  for (Statistic s : options_.stats)
    if (s != Statistic::Adev && s != Statistic::Hdev) m_top = std::max(m_top, maxAveragingFactor(s, n));
  if (spill_) {  // the file gets the window's points too
    std::vector<double> buf(65536);  // converted piece by piece: a copy of the window would double it
    for (std::size_t i = 0; spill_error_.empty() && i < hist_.size(); i += buf.size()) {
      const std::size_t len = std::min(buf.size(), hist_.size() - i);
      for (std::size_t k = 0; k < len; ++k) buf[k] = static_cast<double>(hist_[i + k] + shift_);
      if (std::fwrite(buf.data(), sizeof(double), len, spill_) != len)
        spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    }
    if (spill_error_.empty() && std::fflush(spill_) != 0)
      spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    out.spilled_bytes = n * static_cast<std::int64_t>(sizeof(double));
  }
  if (!spill_error_.empty()) return io(spill_error_);
  std::int64_t m = octaves_.empty() ? 1 : 2 * octaves_.back().m;
  for (; m <= m_top; m *= 2) {
    octaves_.push_back({m});
    if (!fileOctave(octaves_.back(), n)) return io(spill_error_.empty() ? "cannot read the phase" : spill_error_);
  }
  for (auto& o : octaves_) {
    const std::int64_t om = o.m;
    for (Statistic stat : options_.stats) {
      if (stat == Statistic::Adev || stat == Statistic::Hdev || om > maxAveragingFactor(stat, n)) continue;
      long double sum = 0.0L;
      switch (stat) {
        case Statistic::Oadev: sum = o.dd; break;
        case Statistic::Ohdev: sum = o.hh; break;
        case Statistic::Mdev:
        case Statistic::Tdev: sum = o.mdevSum(detail::sumTerms(detail::SumKind::Mdev, n, om)); break;
        case Statistic::Totdev: {
          sum = o.dd;
          const bool window = om <= options_.window_m;
          auto read = [&](std::int64_t first, std::int64_t count, double* dst) {
            if (!window) return readPhase(first, count, dst);
            if (first + count <= static_cast<std::int64_t>(head_.size())) {
              std::copy_n(head_.begin() + first, count, dst);
              return true;
            }
            if (first < hist_base_) return false;
            std::copy_n(hist_.begin() + (first - hist_base_), count, dst);
            return true;
          };
          if (!totdevEdges(n, om, read, sum)) return io(spill_error_.empty() ? "cannot read the phase" : spill_error_);
          break;
        }
        default: break;
      }
      curveOf(stat).push_back(point(stat, om, sum));
    }
  }
  return out;
}

}  // namespace allanite
