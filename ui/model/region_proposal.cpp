// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/region_proposal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "allanite/model_select.hpp"
#include "model/analysis_settings.hpp"

namespace allanite::ui {

QVector<ProposedBand> proposedBands(const AxisRecord& record) {
  QVector<ProposedBand> out;
  if (!record.has_fit) return out;
  std::vector<double> taus;
  for (const DevPoint& p : record.curve)
    if (std::isfinite(p.tau) && p.tau > 0.0 && p.tau >= record.fit_range.tau_min && p.tau <= record.fit_range.tau_max) taus.push_back(p.tau);
  const std::vector<TermBand> bands = proposeRegions(record.model(), taus);
  for (std::size_t k = 0; k < bands.size(); ++k) {
    // Between two bands the edge is the geometric midpoint of their neighbouring points: every
    // point stays in its own band (a region holds the points inside it).
    double lo = bands[k].tau_lo, hi = bands[k].tau_hi;
    if (k > 0) lo = std::sqrt(bands[k - 1].tau_hi * bands[k].tau_lo);
    if (k + 1 < bands.size()) hi = std::sqrt(bands[k].tau_hi * bands[k + 1].tau_lo);
    if (!(hi > lo * 1.0001)) {  // a lone point at an end of the range
      lo = k > 0 ? lo : lo / 1.06;
      hi = k + 1 < bands.size() ? hi : hi * 1.06;
    }
    out.push_back({QString::fromStdString(bands[k].term), lo, hi});
  }
  return out;
}

AnalysisSettings adoptProposal(AnalysisSettings s, const QString& scope, const AxisRecord& record) {
  const QVector<ProposedBand> bands = proposedBands(record);
  if (bands.isEmpty()) return s;
  std::array<std::optional<TauRange>, kNumTerms> chosen{};
  for (const ProposedBand& b : bands) {
    const auto term = parseTerm(b.term.toStdString());
    if (!term) continue;  // GM1, SIN1: fitted where no region is (their own bands)
    auto& r = chosen[static_cast<std::size_t>(termIndex(*term))];
    if (!r || std::log(b.tau_max / b.tau_min) > std::log(r->tau_max / r->tau_min)) r = TauRange{b.tau_min, b.tau_max};
  }
  // The model's terms, whether they dominate somewhere or not: the fit starts from the chosen set.
  const NoiseModel model = record.model();
  for (Term t : kAllTerms) {
    const std::size_t i = static_cast<std::size_t>(termIndex(t));
    if (model.isEnabled(t) && model.coefficient(t) > 0.0) s.fit.terms[i] = true;
    if (chosen[i]) setBand(s, scope, t, *chosen[i]);
    else removeBand(s, scope, t);
  }
  const int gm = static_cast<int>(model.markovTerms().size());
  const bool sin = model.sinusoid.has_value();
  if (gm > 0 || sin) {  // the chosen extra terms: every Gauss-Markov term and the sinusoid
    s.fit.gauss_markov = std::min(gm, kMaxMarkov);
    s.fit.sinusoid = sin;
  }
  return s;
}

}  // namespace allanite::ui
