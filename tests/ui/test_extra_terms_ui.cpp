// The workbench's handling of the model's extra terms (issue 10): Table 2's columns come from the
// parameter names the records and the run-to-run summary carry (GM_sigma, GM2_T, SIN_frequency, and
// names core adds later), and the plot draws one component per Gauss–Markov term and the sinusoid.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QSet>
#include <QtTest>
#include <cmath>

#include "allanite/model_select.hpp"
#include "model/analysis_settings.hpp"
#include "model/table2_columns.hpp"
#include "plot/allan_plot.hpp"
#include "record_fixture.hpp"
#include "ui_test_main.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

ParamRecord param(const std::string& name, double value) {
  ParamRecord p;
  p.name = name;
  p.value = {value, value * 0.9, value * 1.1};
  p.sigma = value * 0.05;
  p.determined = true;
  return p;
}

QStringList names(const std::vector<Table2Column>& columns) {
  QStringList out;
  for (const Table2Column& c : columns)
    out << (c.term >= 0 ? termText(static_cast<Term>(c.term)) : QString::fromStdString(c.param));
  return out;
}

}  // namespace

class TestExtraTermsUi : public QObject {
  Q_OBJECT

 private slots:
  void paramNamesGiveSymbolAndUnit() {
    const ParamInfo gm = describeParam("GM_sigma");
    QCOMPARE(gm.term, QStringLiteral("GM"));
    QCOMPARE(gm.symbol, QStringLiteral("σ"));
    QCOMPARE(gm.unit, ParamUnit::Rate);
    const ParamInfo t3 = describeParam("GM3_T");
    QCOMPARE(t3.term, QStringLiteral("GM3"));
    QCOMPARE(t3.number, 3);
    QCOMPARE(t3.unit, ParamUnit::Seconds);
    QCOMPARE(describeParam("SIN_amplitude").unit, ParamUnit::Rate);
    QCOMPARE(describeParam("SIN_amplitude").symbol, QStringLiteral("A"));
    QCOMPARE(describeParam("SIN_frequency").unit, ParamUnit::Hertz);
    QCOMPARE(describeParam("SIN_frequency").symbol, QStringLiteral("f"));
    // A kind this code does not know keeps its name, in SI, without a unit in the header.
    const ParamInfo odd = describeParam("XY_phase");
    QCOMPARE(odd.unit, ParamUnit::Unknown);
    QCOMPARE(paramHeader(odd, QStringLiteral("°/s")), QStringLiteral("XY phase"));
    // Headers: the size in the axis's rate unit, the time in s, the frequency in Hz.
    QCOMPARE(paramHeader(describeParam("GM2_sigma"), QStringLiteral("°/s")), QStringLiteral("GM2 σ (°/s)"));
    QCOMPARE(paramHeader(describeParam("GM2_T"), QStringLiteral("°/s")), QStringLiteral("GM2 T (s)"));
    QCOMPARE(paramHeader(describeParam("SIN_amplitude"), QStringLiteral("g")), QStringLiteral("SIN A (g)"));
    QCOMPARE(paramHeader(describeParam("SIN_frequency"), QStringLiteral("g")), QStringLiteral("SIN f (Hz)"));
    QVERIFY(paramTooltip(describeParam("GM3_T")).contains(QStringLiteral("correlation time")));
    QVERIFY(paramTooltip(describeParam("SIN_frequency")).contains(QStringLiteral("frequency")));
    QVERIFY(isExtraParam("GM2_sigma"));
    QVERIFY(!isExtraParam("N"));
    QVERIFY(!isExtraParam("tau_opt"));
    QVERIFY(!isExtraParam("bias_sigma_min"));
  }

  void table2HasAColumnForEveryParameterOfTheRecords() {
    // Three runs with different models: GM1 + GM2 on the first, GM1..GM3 on the second, the
    // sinusoid on the third; the summary has a parameter none of the runs' records carries.
    AnalysisRecord rec = test::makeRecordFixture();
    rec.axes[0].params = {param("GM2_T", 30.0), param("GM_sigma", 1e-4), param("GM_T", 2.0), param("GM2_sigma", 5e-5)};
    rec.axes[1].params = {param("GM_sigma", 1e-4), param("GM_T", 2.0), param("GM3_sigma", 2e-5), param("GM3_T", 300.0),
                          param("GM2_sigma", 5e-5), param("GM2_T", 30.0)};
    rec.axes[2].params = {param("SIN_frequency", 1.2), param("SIN_amplitude", 3e-3)};
    rec.axes[2].terms.push_back(TermRecord{});
    rec.axes[2].terms.back().term = Term::Q;
    AxisSummary summary;
    RunToRunStat later;
    later.quantity = "GM4_sigma";
    RunToRunStat tau;
    tau.quantity = "tau_opt";
    summary.stats = {later, tau};
    const std::vector<const AxisRecord*> runs{&rec.axes[0], &rec.axes[1], &rec.axes[2], nullptr};
    const QStringList got = names(table2Columns(runs, &summary, FitOptions{}));
    const QStringList want{QStringLiteral("Q"),         QStringLiteral("N"),        QStringLiteral("B"),
                           QStringLiteral("K"),         QStringLiteral("GM_sigma"), QStringLiteral("GM_T"),
                           QStringLiteral("GM2_sigma"), QStringLiteral("GM2_T"),    QStringLiteral("GM3_sigma"),
                           QStringLiteral("GM3_T"),     QStringLiteral("GM4_sigma"), QStringLiteral("SIN_amplitude"),
                           QStringLiteral("SIN_frequency")};
    QCOMPARE(got, want);
    // A run that is not fitted adds nothing.
    rec.axes[2].has_fit = false;
    QVERIFY(!names(table2Columns(runs, nullptr, FitOptions{})).contains(QStringLiteral("SIN_amplitude")));
    // Nothing fitted: the requested terms and the requested extra term's parameters.
    for (AxisRecord& a : rec.axes) a.has_fit = false;
    FitOptions asked;
    asked.sinusoid = true;
    QCOMPARE(names(table2Columns(runs, nullptr, asked)),
             (QStringList{QStringLiteral("N"), QStringLiteral("B"), QStringLiteral("K"), QStringLiteral("SIN_amplitude"),
                          QStringLiteral("SIN_frequency")}));
  }

  void componentsDrawEveryMarkovTermAndTheSinusoid() {
    NoiseModel m = makeNoiseModel(0.0, 1e-3, 0.0, 0.0, 0.0);
    m.gauss_markov = GaussMarkov{2e-4, 1.0};
    m.more_markov = {GaussMarkov{1e-4, 30.0}, GaussMarkov{5e-5, 600.0}};
    m.sinusoid = Sinusoid{3e-4, 1.5};
    const PlotFit f = fitFromModel(m, 0.01, 1e4, QStringLiteral("fit"), 0, 0);
    QStringList terms;
    for (const PlotComponent& c : f.components) terms << c.term;
    // Named as the model's terms (model_terms, modelTermNames), one line each.
    QStringList expected;
    for (const std::string& n : modelTermNames(m)) expected << QString::fromStdString(n);
    QCOMPARE(terms, expected);
    QCOMPARE(terms, (QStringList{QStringLiteral("N"), QStringLiteral("GM1"), QStringLiteral("GM2"), QStringLiteral("GM3"),
                                 QStringLiteral("SIN1")}));
    // Each line is its own term's deviation, and the components add up to the model.
    const auto& markov = m.markovTerms();
    for (int k = 0; k < 3; ++k) {
      const PlotComponent& c = f.components[1 + k];
      for (int i = 0; i < c.tau.size(); i += 23)
        QVERIFY(std::abs(c.dev[i] - std::sqrt(gaussMarkovAvar(markov[k].sigma, markov[k].correlation, c.tau[i]))) <=
                1e-12 * c.dev[i]);
    }
    const PlotComponent& sin = f.components.back();
    for (int i = 0; i < sin.tau.size(); i += 17)
      QCOMPARE(sin.dev[i], std::sqrt(sinusoidAvar(3e-4, 1.5, sin.tau[i])));
    for (int i = 0; i < f.tau.size(); i += 19) {
      double sum = 0.0;
      for (const PlotComponent& c : f.components) sum += c.dev[i] * c.dev[i];
      QVERIFY(std::abs(std::sqrt(sum) / f.dev[i] - 1.0) < 1e-9);
    }
    // Each extra term in a colour of its own, none the grey of an unknown term.
    QSet<QRgb> colours;
    for (const QString& t : terms) colours.insert(termColor(t).rgb());
    QCOMPARE(colours.size(), terms.size());
    QVERIFY(!colours.contains(QColor(127, 127, 127).rgb()));
  }
};

ALLANITE_UI_TEST_GUILESS_MAIN(TestExtraTermsUi)
#include "test_extra_terms_ui.moc"
