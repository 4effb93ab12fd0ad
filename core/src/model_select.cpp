// SPDX-License-Identifier: GPL-3.0-or-later
// Model selection among term sets and the region proposal (see model_select.hpp). Sets of power
// laws are fitted by fitNoiseModel; sets with Gauss-Markov or sinusoid terms by a reweighted
// non-negative least-squares fit of the amplitudes nested in a bounded search over the correlation
// times and the frequency (variable projection, Golub & Pereyra 1973).
#include "allanite/model_select.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <functional>
#include <cmath>
#include <numbers>

#include "allanite/text_format.hpp"
#include "model_error.hpp"

namespace allanite {

std::string ModelTerms::name() const {
  std::string s;
  auto add = [&](std::string_view t) {
    if (!s.empty()) s += ',';
    s += t;
  };
  for (Term t : kAllTerms)
    if (power[static_cast<std::size_t>(termIndex(t))]) add(termName(t));
  for (int k = 1; k <= markov; ++k) add("GM" + std::to_string(k));
  if (sinusoid) add("SIN1");
  return s;
}

int ModelTerms::parameters() const {
  int p = 0;
  for (bool b : power) p += b ? 1 : 0;
  return p + 2 * markov + (sinusoid ? 2 : 0);
}

std::optional<ModelTerms> parseModelTerms(std::string_view text) {
  ModelTerms t;
  t.power.fill(false);
  bool any = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    std::string_view item = text.substr(pos, end - pos);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    pos = end + 1;
    if (item.empty()) return std::nullopt;
    std::string up(item);
    for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (auto term = parseTerm(item)) {
      auto& b = t.power[static_cast<std::size_t>(termIndex(*term))];
      if (b) return std::nullopt;
      b = true;
    } else if (up == "SIN" || up == "SIN1") {
      if (t.sinusoid) return std::nullopt;
      t.sinusoid = true;
    } else if (up.rfind("GM", 0) == 0) {
      int k = 1;
      if (up.size() > 2) {
        const auto r = std::from_chars(up.data() + 2, up.data() + up.size(), k);
        if (r.ec != std::errc{} || r.ptr != up.data() + up.size() || k < 1) return std::nullopt;
        if (k != t.markov + 1 && k <= t.markov) return std::nullopt;  // GM1,GM1
        t.markov = std::max(t.markov, k);
      } else {
        ++t.markov;
      }
      if (t.markov > kMaxMarkov) return std::nullopt;
    } else {
      return std::nullopt;
    }
    any = true;
    if (end == text.size()) break;
  }
  if (!any) return std::nullopt;
  return t;
}

namespace {

// The named components of a model, each with its sigma^2 contribution at tau.
struct Component {
  std::string name;
  std::function<double(double)> avar;
};

std::vector<Component> components(const NoiseModel& m) {
  std::vector<Component> c;
  for (Term t : kAllTerms)
    if (m.isEnabled(t) && m.coefficient(t) > 0.0)
      c.push_back({std::string(termName(t)), [m, t](double tau) { return m.termAvar(t, tau); }});
  const auto gms = m.markovTerms();
  for (std::size_t k = 0; k < gms.size(); ++k)
    if (gms[k].sigma > 0.0)
      c.push_back({"GM" + std::to_string(k + 1),
                   [g = gms[k]](double tau) { return gaussMarkovAvar(g.sigma, g.correlation, tau); }});
  if (m.sinusoid && m.sinusoid->amplitude > 0.0)
    c.push_back({"SIN1", [s = *m.sinusoid](double tau) { return sinusoidAvar(s.amplitude, s.frequency, tau); }});
  return c;
}

// ---- the points of the fit -------------------------------------------------------------------

struct Points {
  std::vector<double> tau, y, edf, kappa;
  std::vector<std::size_t> index;  // into the input curve
  double kappa_mean = 1.0;
  double tau0 = 0.0, record = 0.0;
};

Points preparePoints(std::span<const DevPoint> curve, const TauRange& range) {
  Points p;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto& c = curve[i];
    if (std::isfinite(c.tau) && c.tau > 0.0 && std::isfinite(c.dev) && c.dev > 0.0 && range.contains(c.tau))
      order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return curve[a].tau < curve[b].tau; });
  for (std::size_t i : order) {
    const auto& c = curve[i];
    if (c.m > 0 && c.n > 0) {
      p.tau0 = p.tau0 > 0.0 ? std::min(p.tau0, c.tau / static_cast<double>(c.m)) : c.tau / static_cast<double>(c.m);
      p.record = std::max(p.record, static_cast<double>(c.n + 2 * c.m) * c.tau / static_cast<double>(c.m));
    }
  }
  for (std::size_t i : order) {
    const auto& c = curve[i];
    double edf = std::isfinite(c.edf) && c.edf > 0.0 ? c.edf : (c.n > 0 ? static_cast<double>(c.n) : 1.0);
    if (p.record > 0.0) edf = std::min(edf, 1.5 * p.record / c.tau + 2.0);  // as fitNoiseModel caps it
    p.tau.push_back(c.tau);
    p.y.push_back(c.dev * c.dev);
    p.edf.push_back(std::max(edf, 0.5));
    p.index.push_back(i);
  }
  if (p.tau0 <= 0.0 && !p.tau.empty()) p.tau0 = p.tau.front();
  if (p.record <= 0.0 && !p.tau.empty()) p.record = 4.0 * p.tau.back();
  // Points within a factor sqrt(2) either side: their estimates share most of the data.
  double ks = 0.0;
  for (double t : p.tau) {
    int c = 0;
    for (double u : p.tau)
      if (u >= t / std::numbers::sqrt2 && u < t * std::numbers::sqrt2) ++c;
    p.kappa.push_back(std::max(1, c));
    ks += std::max(1, c);
  }
  if (!p.tau.empty()) p.kappa_mean = ks / static_cast<double>(p.tau.size());
  return p;
}

double chi2Against(const Points& p, const std::function<double(double)>& model) {
  double c = 0.0;
  for (std::size_t i = 0; i < p.tau.size(); ++i) {
    const double m = std::max(model(p.tau[i]), 1e-3 * p.y[i]);
    const double r = (p.y[i] - m) / (m * std::sqrt(2.0 / p.edf[i]));
    c += std::min(r * r, 1e200);
  }
  return c;
}

CandidateScore score(const Points& p, const ModelTerms& t, double chi2, double adequacy_p) {
  CandidateScore s;
  s.terms = t;
  s.chi2 = chi2;
  const int n = static_cast<int>(p.tau.size());
  s.dof = n - t.parameters();
  const double k = std::max(1.0, p.kappa_mean);
  const double eff_dof = s.dof / k;
  if (eff_dof > 0.0 && std::isfinite(chi2)) {
    boost::math::chi_squared_distribution<double> d(eff_dof);
    s.p_value = boost::math::cdf(boost::math::complement(d, std::min(chi2 / k, 1e300)));
  }
  s.adequate = s.dof > 0 && s.p_value >= adequacy_p;
  s.criterion = chi2 / k + t.parameters() * std::log(std::max(2.0, n / k));
  return s;
}

// ---- the extended fit (GM and SIN terms) -------------------------------------------------------

// Non-negative least squares min |B x - b|, x >= 0 (Lawson & Hanson 1974, ch. 23).
Eigen::VectorXd nnls(const Eigen::MatrixXd& B, const Eigen::VectorXd& b) {
  const Eigen::Index p = B.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  std::vector<bool> passive(static_cast<std::size_t>(p), false);
  const Eigen::VectorXd btb = B.transpose() * b;
  const double tol = 1e-12 * std::max(1.0, btb.cwiseAbs().maxCoeff());
  for (int outer = 0; outer < 3 * p + 3; ++outer) {
    const Eigen::VectorXd w = B.transpose() * (b - B * x);
    Eigen::Index j = -1;
    double best = tol;
    for (Eigen::Index k = 0; k < p; ++k)
      if (!passive[static_cast<std::size_t>(k)] && w(k) > best) {
        best = w(k);
        j = k;
      }
    if (j < 0) break;
    passive[static_cast<std::size_t>(j)] = true;
    for (int inner = 0; inner < 3 * p + 3; ++inner) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index k = 0; k < p; ++k)
        if (passive[static_cast<std::size_t>(k)]) idx.push_back(k);
      Eigen::MatrixXd Bp(B.rows(), static_cast<Eigen::Index>(idx.size()));
      for (std::size_t a = 0; a < idx.size(); ++a) Bp.col(static_cast<Eigen::Index>(a)) = B.col(idx[a]);
      const Eigen::VectorXd zp = Bp.colPivHouseholderQr().solve(b);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(p);
      for (std::size_t a = 0; a < idx.size(); ++a) z(idx[a]) = zp(static_cast<Eigen::Index>(a));
      bool positive = z.allFinite();
      for (Eigen::Index k : idx) positive = positive && z(k) > 0.0;
      if (positive) {
        x = z;
        break;
      }
      double alpha = 1.0;
      for (Eigen::Index k : idx)
        if (!(z(k) > 0.0) && x(k) - z(k) > 0.0) alpha = std::min(alpha, x(k) / (x(k) - z(k)));
      if (!z.allFinite()) alpha = 0.0;
      x += alpha * (z.allFinite() ? Eigen::VectorXd(z - x) : Eigen::VectorXd::Zero(p));
      for (Eigen::Index k : idx)
        if (x(k) <= 1e-300) {
          x(k) = 0.0;
          passive[static_cast<std::size_t>(k)] = false;
        }
    }
  }
  return x;
}

// A set with its nonlinear parameters: correlation times (s) and the frequency (Hz).
struct Shape {
  ModelTerms terms;
  std::vector<double> times;
  double frequency = 0.0;
};

struct ExtFit {
  Shape shape;
  Eigen::VectorXd theta;  // squared coefficients, column order: power laws, GMs, SIN
  double chi2 = std::numeric_limits<double>::infinity();
};

double columnValue(const Shape& s, Eigen::Index col, double tau) {
  Eigen::Index c = col;
  for (Term t : kAllTerms) {
    if (!s.terms.power[static_cast<std::size_t>(termIndex(t))]) continue;
    if (c-- == 0) return termBasis(t, tau);
  }
  for (double T : s.times)
    if (c-- == 0) return gaussMarkovAvar(1.0, T, tau);
  return sinusoidAvar(1.0, s.frequency, tau);
}

Eigen::MatrixXd basis(const Points& p, const Shape& s) {
  const auto n = static_cast<Eigen::Index>(p.tau.size());
  const Eigen::Index k = s.terms.parameters() - static_cast<Eigen::Index>(s.times.size()) - (s.terms.sinusoid ? 1 : 0);
  Eigen::MatrixXd A(n, k);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < k; ++j) A(i, j) = columnValue(s, j, p.tau[static_cast<std::size_t>(i)]);
  return A;
}

Eigen::VectorXd weightsFor(const Points& p, const Eigen::VectorXd& m) {
  Eigen::VectorXd w(m.size());
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double mi = std::max(m(i), 1e-3 * p.y[static_cast<std::size_t>(i)]);
    w(i) = p.edf[static_cast<std::size_t>(i)] / (2.0 * mi * mi);
  }
  return w;
}

// Amplitudes for fixed shapes: reweighted NNLS, weights from the current model.
ExtFit fitAmplitudes(const Points& p, const Shape& s) {
  ExtFit f;
  f.shape = s;
  const Eigen::MatrixXd A = basis(p, s);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(p.y.data(), static_cast<Eigen::Index>(p.y.size()));
  Eigen::VectorXd scale(A.cols());
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    const double nrm = (A.col(j).array() / y.array()).matrix().norm();
    scale(j) = nrm > 0.0 && std::isfinite(nrm) ? 1.0 / nrm : 0.0;
  }
  Eigen::VectorXd m = y;
  f.theta = Eigen::VectorXd::Zero(A.cols());
  for (int it = 0; it < 6; ++it) {
    const Eigen::VectorXd sw = weightsFor(p, m).cwiseSqrt();
    const Eigen::MatrixXd B = sw.asDiagonal() * A * scale.asDiagonal();
    const Eigen::VectorXd x = nnls(B, sw.cwiseProduct(y));
    const Eigen::VectorXd next = scale.cwiseProduct(x);
    const double change = (next - f.theta).norm() / std::max(1e-300, next.norm());
    f.theta = next;
    m = A * f.theta;
    if (change < 1e-6) break;
  }
  const Eigen::VectorXd w = weightsFor(p, m);
  f.chi2 = (w.array() * (y - m).array().square()).sum();
  if (!std::isfinite(f.chi2)) f.chi2 = std::numeric_limits<double>::infinity();
  return f;
}

struct Bounds {
  double t_lo, t_hi, f_lo, f_hi;
};

// Golden-section search of one nonlinear parameter (log scale) within [lo, hi].
template <class F>
double goldenLog(F&& cost, double lo, double hi, int iterations) {
  double a = std::log(lo), b = std::log(hi);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = cost(std::exp(x1)), f2 = cost(std::exp(x2));
  for (int i = 0; i < iterations; ++i) {
    if (f1 < f2) {
      b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = cost(std::exp(x1));
    } else {
      a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = cost(std::exp(x2));
    }
  }
  return std::exp(f1 < f2 ? x1 : x2);
}

std::vector<double> logGrid(double lo, double hi, int count) {
  std::vector<double> g;
  for (int k = 0; k < count; ++k) g.push_back(lo * std::pow(hi / lo, (k + 0.5) / count));
  return g;
}

// Adds one GM (grid over T) or the sinusoid (grid over f) to `parent`, then refines every
// nonlinear parameter by golden section around its value.
ExtFit extend(const Points& p, const ExtFit& parent, bool add_sinusoid, const Bounds& bd) {
  Shape s = parent.shape;
  ExtFit best;
  if (add_sinusoid) {
    s.terms.sinusoid = true;
    for (double f : logGrid(bd.f_lo, bd.f_hi, 16)) {
      s.frequency = f;
      ExtFit c = fitAmplitudes(p, s);
      if (c.chi2 < best.chi2) best = c;
    }
  } else {
    s.terms.markov += 1;
    s.times.push_back(0.0);
    for (double T : logGrid(bd.t_lo, bd.t_hi, 16)) {
      s.times.back() = T;
      ExtFit c = fitAmplitudes(p, s);
      if (c.chi2 < best.chi2) best = c;
    }
  }
  if (!std::isfinite(best.chi2)) return best;
  const double step_t = std::pow(bd.t_hi / bd.t_lo, 1.0 / 16.0);
  const double step_f = std::pow(bd.f_hi / bd.f_lo, 1.0 / 16.0);
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (std::size_t k = 0; k < best.shape.times.size(); ++k) {
      Shape trial = best.shape;
      const double T0 = trial.times[k];
      auto cost = [&](double T) {
        trial.times[k] = T;
        return fitAmplitudes(p, trial).chi2;
      };
      const double T = goldenLog(cost, std::max(bd.t_lo, T0 / step_t), std::min(bd.t_hi, T0 * step_t), 10);
      trial.times[k] = T;
      ExtFit c = fitAmplitudes(p, trial);
      if (c.chi2 < best.chi2) best = c;
    }
    if (best.shape.terms.sinusoid) {
      Shape trial = best.shape;
      const double f0 = trial.frequency;
      auto cost = [&](double f) {
        trial.frequency = f;
        return fitAmplitudes(p, trial).chi2;
      };
      trial.frequency = goldenLog(cost, std::max(bd.f_lo, f0 / step_f), std::min(bd.f_hi, f0 * step_f), 10);
      ExtFit c = fitAmplitudes(p, trial);
      if (c.chi2 < best.chi2) best = c;
    }
  }
  return best;
}

// The set as fitted: terms whose amplitude came out 0 are dropped.
ExtFit pruned(const Points& p, const ExtFit& f) {
  Shape s = f.shape;
  bool dropped = false;
  Eigen::Index c = 0;
  std::array<bool, kNumTerms> power = s.terms.power;
  for (int t = 0; t < kNumTerms; ++t) {
    if (!s.terms.power[static_cast<std::size_t>(t)]) continue;
    if (!(f.theta(c) > 0.0)) {
      power[static_cast<std::size_t>(t)] = false;
      dropped = true;
    }
    ++c;
  }
  std::vector<double> times;
  for (double T : s.times) {
    if (f.theta(c) > 0.0) times.push_back(T);
    else dropped = true;
    ++c;
  }
  bool sin = s.terms.sinusoid;
  if (sin && !(f.theta(c) > 0.0)) {
    sin = false;
    dropped = true;
  }
  if (!dropped) return f;
  s.terms.power = power;
  s.terms.markov = static_cast<int>(times.size());
  s.times = times;
  s.terms.sinusoid = sin;
  if (s.terms.parameters() == 0) return f;
  return fitAmplitudes(p, s);
}

NoiseModel modelOf(const ExtFit& f) {
  NoiseModel m;
  m.enabled.fill(false);
  Eigen::Index c = 0;
  for (Term t : kAllTerms) {
    if (!f.shape.terms.power[static_cast<std::size_t>(termIndex(t))]) continue;
    if (f.theta(c) > 0.0) m.set(t, std::sqrt(f.theta(c)));
    ++c;
  }
  for (double T : f.shape.times) {
    const GaussMarkov g{std::sqrt(std::max(0.0, f.theta(c))), T};
    if (g.sigma > 0.0) {
      if (!m.gauss_markov) m.gauss_markov = g;
      else m.more_markov.push_back(g);
    }
    ++c;
  }
  if (f.shape.terms.sinusoid && f.theta(c) > 0.0) m.sinusoid = Sinusoid{std::sqrt(f.theta(c)), f.shape.frequency};
  return m;
}

// Sandwich covariance of (theta..., log T..., log f) under weights w with variances scaled by
// the points per octave (as fitNoiseModel's weighted fit); nullopt when singular.
std::optional<Eigen::MatrixXd> extCovariance(const Points& p, const ExtFit& f) {
  const Eigen::MatrixXd A = basis(p, f.shape);
  const Eigen::Index nl = static_cast<Eigen::Index>(f.shape.times.size()) + (f.shape.terms.sinusoid ? 1 : 0);
  const Eigen::Index k = A.cols();
  Eigen::MatrixXd J(A.rows(), k + nl);
  J.leftCols(k) = A;
  const double h = 1e-4;
  const Eigen::Index first_gm = k - nl;
  for (Eigen::Index j = 0; j < nl; ++j) {
    Shape up = f.shape, dn = f.shape;
    if (j < static_cast<Eigen::Index>(f.shape.times.size())) {
      up.times[static_cast<std::size_t>(j)] *= std::exp(h);
      dn.times[static_cast<std::size_t>(j)] *= std::exp(-h);
    } else {
      up.frequency *= std::exp(h);
      dn.frequency *= std::exp(-h);
    }
    const Eigen::Index col = first_gm + j;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      const double t = p.tau[static_cast<std::size_t>(i)];
      J(i, k + j) = f.theta(col) * (columnValue(up, col, t) - columnValue(dn, col, t)) / (2.0 * h);
    }
  }
  const Eigen::VectorXd m = A * f.theta;
  const Eigen::VectorXd w = weightsFor(p, m);
  Eigen::VectorXd wk(w.size());
  for (Eigen::Index i = 0; i < w.size(); ++i) wk(i) = w(i) * p.kappa[static_cast<std::size_t>(i)];
  Eigen::VectorXd sc(J.cols());
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    const double d = std::sqrt((w.array() * J.col(j).array().square()).sum());
    if (!(d > 0.0) || !std::isfinite(d)) return std::nullopt;
    sc(j) = 1.0 / d;
  }
  const Eigen::MatrixXd Js = J * sc.asDiagonal();
  const Eigen::MatrixXd F = Js.transpose() * w.asDiagonal() * Js;
  const Eigen::MatrixXd S = Js.transpose() * wk.asDiagonal() * Js;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(F);
  lu.setThreshold(1e-13);
  if (lu.rank() < F.rows()) return std::nullopt;
  const Eigen::MatrixXd Fi = lu.inverse();
  Eigen::MatrixXd cov = sc.asDiagonal() * (Fi * S * Fi) * sc.asDiagonal();
  if (!cov.allFinite()) return std::nullopt;
  return cov;
}

Coefficient coefficientOf(double value, double sd, double identify_sigmas) {
  Coefficient c;
  c.requested = true;
  c.value = value;
  c.sigma = sd;
  c.identified = value > 0.0 && (sd == 0.0 || value >= identify_sigmas * sd);
  c.upper_bound = value + 2.0 * sd;
  return c;
}

// A FitResult for an extended fit (power laws and GM1 in FitResult's own fields).
void fillExtended(const Points& p, const ExtFit& f, const SelectionOptions& o, std::size_t curve_size,
                  ModelSelection& out) {
  FitResult& r = out.fit;
  r = FitResult{};
  r.method = o.fit.method;
  r.model = modelOf(f);
  const auto cov = extCovariance(p, f);
  if (!cov) out.warnings.emplace_back("the covariance of " + f.shape.terms.name() + " is singular: sigma not available");
  auto sd = [&](Eigen::Index j) { return cov ? std::sqrt(std::max(0.0, (*cov)(j, j))) : 0.0; };
  const Eigen::Index k = f.theta.size();
  Eigen::Index c = 0;
  for (int t = 0; t < kNumTerms; ++t) {
    auto& co = r.coefficients[static_cast<std::size_t>(t)];
    if (!f.shape.terms.power[static_cast<std::size_t>(t)]) continue;
    const double v = std::sqrt(std::max(0.0, f.theta(c)));
    co = coefficientOf(v, v > 0.0 ? sd(c) / (2.0 * v) : 0.0, o.fit.identify_sigmas);
    if (!co.identified) {
      co.upper_bound = co.value + o.fit.bound_sigmas * co.sigma;
      co.value = co.sigma = 0.0;
      r.model.enabled[static_cast<std::size_t>(t)] = false;
      r.model.coef[static_cast<std::size_t>(t)] = 0.0;
    }
    ++c;
  }
  out.markov.clear();
  for (std::size_t g = 0; g < f.shape.times.size(); ++g, ++c) {
    const double v = std::sqrt(std::max(0.0, f.theta(c)));
    const double T = f.shape.times[g];
    MarkovFit mf;
    mf.sigma = coefficientOf(v, v > 0.0 ? sd(c) / (2.0 * v) : 0.0, o.fit.identify_sigmas);
    mf.correlation = coefficientOf(T, T * sd(k + static_cast<Eigen::Index>(g)), 0.0);
    out.markov.push_back(mf);
  }
  if (!out.markov.empty()) {
    r.markov_sigma = out.markov.front().sigma;
    r.markov_time = out.markov.front().correlation;
  }
  out.sinusoid.reset();
  if (f.shape.terms.sinusoid) {
    const double v = std::sqrt(std::max(0.0, f.theta(c)));
    SinusoidFit sf;
    sf.amplitude = coefficientOf(v, v > 0.0 ? sd(c) / (2.0 * v) : 0.0, o.fit.identify_sigmas);
    const Eigen::Index fj = k + static_cast<Eigen::Index>(f.shape.times.size());
    sf.frequency = coefficientOf(f.shape.frequency, f.shape.frequency * sd(fj), 0.0);
    out.sinusoid = sf;
  }
  r.residuals.assign(curve_size, 0.0);
  r.used.assign(curve_size, false);
  double chi2 = 0.0;
  for (std::size_t i = 0; i < p.tau.size(); ++i) {
    const double m = std::max(r.model.avar(p.tau[i]), 1e-3 * p.y[i]);
    const double res = std::clamp((p.y[i] - m) / (m * std::sqrt(2.0 / p.edf[i])), -1e100, 1e100);
    r.residuals[p.index[i]] = res;
    r.used[p.index[i]] = true;
    chi2 += res * res;
  }
  r.points_used = static_cast<int>(p.tau.size());
  r.chi2 = chi2;
  r.dof = r.points_used - f.shape.terms.parameters();
  r.reduced_chi2 = r.dof > 0 ? chi2 / r.dof : 0.0;
  r.converged = true;
}

// A fitNoiseModel result on the range's points, its residuals mapped back onto the curve.
Result<FitResult> fitPower(std::span<const DevPoint> curve, const Points& p, const std::array<bool, kNumTerms>& terms,
                           const FitOptions& base) {
  std::vector<DevPoint> pts;
  for (std::size_t i : p.index) pts.push_back(curve[i]);
  FitOptions fo = base;
  fo.terms = terms;
  fo.gauss_markov = false;
  auto r = fitNoiseModel(pts, fo);
  if (!r.ok()) return r;
  std::vector<double> res(curve.size(), 0.0);
  std::vector<bool> used(curve.size(), false);
  for (std::size_t k = 0; k < p.index.size() && k < r->residuals.size(); ++k) {
    res[p.index[k]] = r->residuals[k];
    used[p.index[k]] = r->used[k];
  }
  r->residuals = std::move(res);
  r->used = std::move(used);
  return r;
}

ModelTerms identifiedTerms(const FitResult& r) {
  ModelTerms t;
  for (int j = 0; j < kNumTerms; ++j) t.power[static_cast<std::size_t>(j)] = r.coefficients[static_cast<std::size_t>(j)].identified;
  return t;
}

}  // namespace

std::vector<TermBand> proposeRegions(const NoiseModel& model, std::span<const double> taus) {
  std::vector<double> t(taus.begin(), taus.end());
  t.erase(std::remove_if(t.begin(), t.end(), [](double x) { return !(std::isfinite(x) && x > 0.0); }), t.end());
  std::sort(t.begin(), t.end());
  const auto comps = components(model);
  std::vector<TermBand> bands;
  if (comps.empty()) return bands;
  for (double tau : t) {
    std::size_t best = 0;
    double best_v = -1.0;
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const double v = comps[c].avar(tau);
      if (v > best_v) {
        best_v = v;
        best = c;
      }
    }
    if (!bands.empty() && bands.back().term == comps[best].name) bands.back().tau_hi = tau;
    else bands.push_back({comps[best].name, tau, tau});
  }
  return bands;
}

std::vector<std::string> modelTermNames(const NoiseModel& model) {
  std::vector<std::string> names;
  for (const auto& c : components(model)) names.push_back(c.name);
  return names;
}

Result<ModelSelection> selectNoiseModel(std::span<const DevPoint> curve, const SelectionOptions& options,
                                        const ProgressFn& progress) {
  if (options.max_markov < 0 || options.max_markov > kMaxMarkov)
    return detail::modelError(ErrorCode::Usage, "max_markov must be in 0..3");
  if (options.forced && options.forced->parameters() == 0)
    return detail::modelError(ErrorCode::Usage, "no noise term to fit");
  if (!(options.markov_min_tau0 > 0.0) || !(options.markov_max_fraction > 0.0) || !(options.adequacy_p >= 0.0))
    return detail::modelError(ErrorCode::Usage, "the GM bounds must be > 0 and adequacy_p >= 0");
  ModelSelection out;
  out.range = options.detect_range || options.range.tau_min || options.range.tau_max
                  ? detectFitRange(curve, options.range)
                  : FitRange{0.0, std::numeric_limits<double>::infinity(), "every point is used", true, 0};
  Points p = preparePoints(curve, TauRange{out.range.tau_min, out.range.tau_max});
  if (p.tau.size() < 4 && out.range.automatic && out.range.tau_min > 0.0) {
    out.warnings.push_back("the detected fit range leaves too few points: every point is used");
    out.range = FitRange{0.0, std::numeric_limits<double>::infinity(), "every point is used (range too short)", true, 0};
    p = preparePoints(curve, TauRange{});
  }
  if (p.tau.size() < 2) return detail::modelError(ErrorCode::TooShort, "the curve has fewer than 2 usable points");
  // A GM whose correlation time lies below the fitted taus looks white there, one above them a random
  // walk: both bounds also keep T inside the curve.
  const double t_lo = std::max(options.markov_min_tau0 * p.tau0, 0.5 * p.tau.front());
  const double t_hi = std::min(options.markov_max_fraction * p.record, p.tau.back());
  const Bounds bd{t_lo, std::max(t_hi, 2.0 * t_lo),
                  // The sinusoid's peak (tau = 0.371/f) inside the curve, at least 10 tau0 from the
                  // start (the continuous-time formula needs f well below the sample rate).
                  0.371 / std::max(p.tau.back() / 4.0, 2.0 * p.tau.front()),
                  0.371 / std::max(p.tau.front(), 10.0 * p.tau0)};
  auto go = [&](double f) {
    return reportProgress(progress, f);
  };
  if (!go(0.0)) return detail::modelError(ErrorCode::Cancelled, "model selection cancelled");

  auto finishPower = [&](const FitResult& r, const ModelTerms& t) {
    out.fit = r;
    out.terms = t;
    out.markov.clear();
    out.sinusoid.reset();
  };
  auto finishExt = [&](const ExtFit& f) {
    fillExtended(p, f, options, curve.size(), out);
    out.terms = f.shape.terms;
  };
  auto extFrom = [&](const std::array<bool, kNumTerms>& power) {
    Shape s;
    s.terms.power = power;
    return fitAmplitudes(p, s);
  };

  if (options.forced) {
    const ModelTerms& t = *options.forced;
    out.selected = false;
    if (t.markov == 0 && !t.sinusoid) {
      auto r = fitPower(curve, p, t.power, options.fit);
      if (!r.ok()) return r.error();
      finishPower(*r, t);
      out.candidates.push_back(score(p, identifiedTerms(*r), chi2Against(p, [&](double x) { return r->model.avar(x); }),
                                     options.adequacy_p));
    } else {
      if (static_cast<int>(p.tau.size()) < t.parameters() + 1)
        return detail::modelError(ErrorCode::TooShort, "the curve has " + std::to_string(p.tau.size()) +
                                                           " usable point(s); the fit needs at least " +
                                                           std::to_string(t.parameters() + 1));
      ExtFit f = extFrom(t.power);
      for (int k = 0; k < t.markov; ++k) f = extend(p, f, false, bd);
      if (t.sinusoid) f = extend(p, f, true, bd);
      finishExt(f);
      out.candidates.push_back(score(p, t, f.chi2, options.adequacy_p));
    }
    out.adequate = out.candidates.back().adequate;
  } else {
    out.selected = true;
    // 1. Every power-law set with white noise.
    struct PowerCand {
      FitResult fit;
      CandidateScore s;
    };
    std::vector<PowerCand> power;
    for (unsigned mask = 0; mask < 16; ++mask) {
      std::array<bool, kNumTerms> terms{(mask & 1u) != 0, true, (mask & 2u) != 0, (mask & 4u) != 0, (mask & 8u) != 0};
      int need = 0;
      for (bool b : terms) need += b ? 1 : 0;
      if (static_cast<int>(p.tau.size()) < need + 1) continue;
      auto r = fitPower(curve, p, terms, options.fit);
      if (!r.ok()) {
        if (r.error().code == ErrorCode::Cancelled) return r.error();
        continue;
      }
      const ModelTerms t = identifiedTerms(*r);
      if (t.parameters() == 0) continue;
      bool seen = false;
      for (const auto& c : power) seen = seen || c.s.terms == t;
      if (seen) continue;
      power.push_back({*r, score(p, t, chi2Against(p, [&](double x) { return r->model.avar(x); }), options.adequacy_p)});
      out.candidates.push_back(power.back().s);
      if (!go(0.05 + 0.3 * mask / 16.0)) return detail::modelError(ErrorCode::Cancelled, "model selection cancelled");
    }
    if (power.empty()) return detail::modelError(ErrorCode::TooShort, "no term set could be fitted to this curve");
    // The smallest adequate set (lowest criterion among those of that size), else the lowest criterion.
    auto better = [](const CandidateScore& a, const CandidateScore& b) {
      if (a.adequate != b.adequate) return a.adequate;
      if (a.adequate && a.terms.parameters() != b.terms.parameters()) return a.terms.parameters() < b.terms.parameters();
      return a.criterion < b.criterion;
    };
    std::size_t best = 0;
    for (std::size_t i = 1; i < power.size(); ++i)
      if (better(power[i].s, power[best].s)) best = i;
    finishPower(power[best].fit, power[best].s.terms);
    out.adequate = power[best].s.adequate;
    // 2. No power-law set is adequate: add GM terms (physical correlation times) and a sinusoid
    //    to the two best power-law bases, each step warm-started from the previous one.
    if (!out.adequate && (options.max_markov > 0 || options.allow_sinusoid)) {
      std::vector<std::size_t> order(power.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return power[a].s.criterion < power[b].s.criterion; });
      CandidateScore best_s = power[best].s;
      std::optional<ExtFit> best_ext;
      const std::size_t bases = std::min<std::size_t>(2, order.size());
      for (std::size_t bi = 0; bi < bases; ++bi) {
        ExtFit chain = extFrom(power[order[bi]].s.terms.power);
        auto consider = [&](const ExtFit& f) {
          const ExtFit g = pruned(p, f);
          if (!std::isfinite(g.chi2) || static_cast<int>(p.tau.size()) <= g.shape.terms.parameters()) return;
          const CandidateScore s = score(p, g.shape.terms, g.chi2, options.adequacy_p);
          for (const auto& c : out.candidates)
            if (c.terms == s.terms && c.chi2 <= s.chi2) return;
          out.candidates.push_back(s);
          if (better(s, best_s)) {
            best_s = s;
            best_ext = g;
          }
        };
        for (int k = 0; k <= options.max_markov; ++k) {
          if (k > 0) {
            chain = extend(p, chain, false, bd);
            consider(chain);
          }
          if (options.allow_sinusoid) consider(extend(p, chain, true, bd));
          if (!go(0.4 + 0.6 * (bi * (options.max_markov + 1) + k + 1) / (bases * (options.max_markov + 1.0))))
            return detail::modelError(ErrorCode::Cancelled, "model selection cancelled");
        }
      }
      if (best_ext) {
        finishExt(*best_ext);
        out.adequate = best_s.adequate;
      }
    }
  }
  // Terms of options.fit.terms the chosen set leaves out get an upper bound (and `requested`), from
  // a fit of the chosen power laws plus that term, so that a report can say "< bound".
  if (out.selected) {
    for (int j = 0; j < kNumTerms; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      Coefficient& c = out.fit.coefficients[jj];
      if (!options.fit.terms[jj] || c.requested) continue;
      std::array<bool, kNumTerms> with = out.terms.power;
      with[jj] = true;
      auto r = fitPower(curve, p, with, options.fit);
      if (!r.ok()) continue;
      const Coefficient& k = r->coefficients[jj];
      c.requested = true;
      c.identified = false;
      c.value = c.sigma = 0.0;
      c.upper_bound = k.identified ? k.value + options.fit.bound_sigmas * k.sigma : k.upper_bound;
    }
  }
  // Quantisation: seed/check against the LSB when it is known.
  if (options.lsb && *options.lsb > 0.0) {
    out.quantisation = checkQuantisation(*options.lsb, p.tau0, curve, out.fit.model.coefficient(Term::N) *
                                                                           (out.fit.model.isEnabled(Term::N) ? 1.0 : 0.0),
                                         out.fit.model.isEnabled(Term::Q) ? out.fit.model.coefficient(Term::Q) : 0.0);
    if (!out.quantisation->note.empty()) out.warnings.push_back(out.quantisation->note);
  }
  out.regions = proposeRegions(out.fit.model, p.tau);
  out.fit.ieee952 = readOffSlopes(curve);
  if (!out.adequate)
    out.warnings.push_back("no candidate term set is adequate (best: " + out.terms.name() + ", chi2/dof " +
                           formatNumber(out.candidates.empty() ? 0.0 : out.fit.reduced_chi2, 3) +
                           "): the curve has structure the model does not describe");
  if (!go(1.0)) return detail::modelError(ErrorCode::Cancelled, "model selection cancelled");
  return out;
}

}  // namespace allanite
