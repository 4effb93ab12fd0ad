// Table 2's coefficient columns: the five terms and every extra fitted parameter the records and the
// run-to-run summary carry (ParamRecord / RunToRunStat names "GM_sigma", "GM2_T", "SIN_amplitude",
// ...), each with its header symbol and the quantity its unit follows, read from the name itself
// so that a parameter core adds later gets its column without code here.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/analysis_record.hpp"

namespace allanite::ui {

// What unit an extra parameter is shown in.
enum class ParamUnit {
  Rate,       // the axis's rate unit (a Gauss–Markov σ, a sinusoid's amplitude)
  Seconds,    // a correlation time
  Hertz,      // a frequency
  Unknown,    // a name this code does not know: shown in SI, without a unit in its header
};

// An extra parameter's name split for display: "GM2_T" -> {"GM2", "T", Seconds}.
struct ParamInfo {
  QString term;       // "GM", "GM2", "SIN"; the whole name when it has no '_'
  QString symbol;     // "σ", "T", "A", "f"; the raw suffix when unknown
  ParamUnit unit = ParamUnit::Unknown;
  int family = 2;     // 0 Gauss–Markov, 1 sinusoid, 2 other (column order)
  int number = 1;     // GM2 -> 2 (column order)
  int kind = 9;       // order within a term: size before time scale
};
ParamInfo describeParam(std::string_view name);
// The header of its column: "GM2 σ (°/s)", "GM T (s)", "SIN f (Hz)"; an unknown kind without unit.
QString paramHeader(const ParamInfo& p, const QString& rate_unit);
// What its column holds (the header's tooltip), translated.
QString paramTooltip(const ParamInfo& p);
// Whether a run-to-run quantity is an extra parameter (not a term, not τ_opt or the bias figures).
bool isExtraParam(std::string_view quantity);

// One coefficient column: a term (0..4, Q..R), or an extra parameter (term < 0).
struct Table2Column {
  int term = -1;
  std::string param;
};

// The columns of an axis: every term a fitted run of this axis has (its model's terms and the
// requested ones it could not determine), in Q..R order, then every extra parameter of a fitted
// run's params or of the axis's run-to-run summary, Gauss–Markov terms first (GM, GM2, GM3: σ then
// T), then the sinusoid (A then f), then unknown names; the requested terms (and GM / SIN
// parameters) when no run is fitted. `runs`: the axis's record in each run (nullptr: none).
std::vector<Table2Column> table2Columns(const std::vector<const AxisRecord*>& runs, const AxisSummary* summary,
                                        const FitOptions& requested);

}  // namespace allanite::ui
