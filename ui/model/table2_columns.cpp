// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/table2_columns.hpp"

#include <QCoreApplication>
#include <algorithm>
#include <array>
#include <cctype>
#include <tuple>


namespace allanite::ui {
namespace {

struct Suffix {
  std::string_view name;
  const char* symbol;  // UTF-8
  ParamUnit unit;
};
// The parameter kinds core writes (record_builder.cpp: "<TERM>_<kind>"), size before time scale.
constexpr std::array<Suffix, 4> kSuffixes{{{"sigma", "σ", ParamUnit::Rate},
                                           {"T", "T", ParamUnit::Seconds},
                                           {"amplitude", "A", ParamUnit::Rate},
                                           {"frequency", "f", ParamUnit::Hertz}}};

}  // namespace

ParamInfo describeParam(std::string_view name) {
  ParamInfo info;
  const std::size_t cut = name.find('_');
  const std::string_view term = name.substr(0, cut);
  const std::string_view suffix = cut == std::string_view::npos ? std::string_view{} : name.substr(cut + 1);
  info.term = QString::fromUtf8(term.data(), static_cast<qsizetype>(term.size()));
  info.symbol = QString::fromUtf8(suffix.data(), static_cast<qsizetype>(suffix.size()));
  // "GM", "GM2", "SIN1": the family from the letters, the number from the digits after them.
  std::size_t letters = 0;
  while (letters < term.size() && std::isalpha(static_cast<unsigned char>(term[letters]))) ++letters;
  const std::string_view family = term.substr(0, letters);
  const std::string_view digits = term.substr(letters);
  info.family = family == "GM" ? 0 : family == "SIN" ? 1 : 2;
  if (!digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    info.number = std::stoi(std::string(digits));
  else if (!digits.empty())
    info.family = 2;
  for (std::size_t k = 0; k < kSuffixes.size(); ++k)
    if (kSuffixes[k].name == suffix) {
      info.symbol = QString::fromUtf8(kSuffixes[k].symbol);
      info.unit = kSuffixes[k].unit;
      info.kind = static_cast<int>(k);
    }
  if (info.unit == ParamUnit::Unknown) info.family = 2;
  return info;
}

bool isExtraParam(std::string_view quantity) {
  if (quantity == "tau_opt" || quantity == "bias_var_min" || quantity == "bias_sigma_min") return false;
  return !parseTerm(quantity).has_value() && !quantity.empty();
}

QString paramHeader(const ParamInfo& p, const QString& rate_unit) {
  switch (p.unit) {
    case ParamUnit::Rate: return QStringLiteral("%1 %2 (%3)").arg(p.term, p.symbol, rate_unit);
    case ParamUnit::Seconds: return QCoreApplication::translate("Table2Columns", "%1 %2 (s)").arg(p.term, p.symbol);
    case ParamUnit::Hertz: return QCoreApplication::translate("Table2Columns", "%1 %2 (Hz)").arg(p.term, p.symbol);
    case ParamUnit::Unknown: break;
  }
  return p.symbol.isEmpty() ? p.term : QStringLiteral("%1 %2").arg(p.term, p.symbol);
}

QString paramTooltip(const ParamInfo& p) {
  const bool size = p.unit == ParamUnit::Rate;
  switch (p.family) {
    case 0:
      return QCoreApplication::translate("Table2Columns", "%1 %2 — Gauss–Markov (correlated) noise: %3")
          .arg(p.term, p.symbol,
               size ? QCoreApplication::translate("Table2Columns", "its standard deviation")
                    : QCoreApplication::translate("Table2Columns", "its correlation time"));
    case 1:
      return QCoreApplication::translate("Table2Columns", "%1 %2 — sinusoidal disturbance (an oscillation): %3")
          .arg(p.term, p.symbol,
               size ? QCoreApplication::translate("Table2Columns", "its amplitude")
                    : QCoreApplication::translate("Table2Columns", "its frequency"));
    default: return QCoreApplication::translate("Table2Columns", "%1 %2: a fitted parameter").arg(p.term, p.symbol);
  }
}

std::vector<Table2Column> table2Columns(const std::vector<const AxisRecord*>& runs, const AxisSummary* summary,
                                        const FitOptions& requested) {
  std::array<bool, kNumTerms> used{};
  std::vector<std::string> params;
  const auto addParam = [&](const std::string& name) {
    if (std::find(params.begin(), params.end(), name) == params.end()) params.push_back(name);
  };
  bool fitted = false;
  for (const AxisRecord* f : runs) {
    if (!f || !f->has_fit) continue;
    fitted = true;
    for (const TermRecord& t : f->terms) used[static_cast<std::size_t>(termIndex(t.term))] = true;
    for (const ParamRecord& p : f->params) addParam(p.name);
  }
  if (summary)
    for (const RunToRunStat& st : summary->stats)
      if (isExtraParam(st.quantity)) addParam(st.quantity);
  if (!fitted) {
    // Nothing fitted yet: what is asked for (fitParamName's names of the extra terms).
    used = requested.terms;
    for (int id = kNumTerms; id < kNumFitParams; ++id)
      if (requestsParameter(requested, id)) addParam(std::string(fitParamName(id)));
  }
  std::stable_sort(params.begin(), params.end(), [](const std::string& a, const std::string& b) {
    const ParamInfo x = describeParam(a), y = describeParam(b);
    return std::tie(x.family, x.number, x.kind) < std::tie(y.family, y.number, y.kind);
  });
  std::vector<Table2Column> out;
  for (int t = 0; t < kNumTerms; ++t)
    if (used[static_cast<std::size_t>(t)]) out.push_back({t, {}});
  for (const std::string& p : params) out.push_back({-1, p});
  return out;
}

}  // namespace allanite::ui
