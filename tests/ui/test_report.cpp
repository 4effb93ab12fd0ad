// PDF and HTML reports: rendered headless and checked with poppler (pdfinfo, pdffonts, pdftotext):
// page count and size, embedded fonts, the expected text; HTML with inline SVG plots.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QApplication>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"

#include <qcustomplot.h>

#include "export/record_plot.hpp"
#include "export/report_writer.hpp"
#include "record_fixture.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

// Runs a poppler tool; a missing tool is a failure, not a skip (poppler-utils is a dependency).
QString runTool(const QString& tool, const QStringList& args) {
  const QString exe = QStandardPaths::findExecutable(tool);
  if (exe.isEmpty()) {
    QTest::qFail(qPrintable(tool + QStringLiteral(" not found: install poppler-utils")), __FILE__, __LINE__);
    return {};
  }
  QProcess p;
  p.start(exe, args);
  if (!p.waitForFinished(60000) || p.exitCode() != 0) {
    QTest::qFail(qPrintable(tool + QStringLiteral(" failed: ") + QString::fromUtf8(p.readAllStandardError())), __FILE__, __LINE__);
    return {};
  }
  return QString::fromUtf8(p.readAllStandardOutput());
}

QString infoField(const QString& info, const QString& key) {
  const QRegularExpression re(QStringLiteral("^%1:\\s*(.*)$").arg(key), QRegularExpression::MultilineOption);
  return re.match(info).captured(1).trimmed();
}

// What a prepared report holds and which doors ReportWriter has (checked where a test can fail).
template <class T>
concept HoldsTheRecord = requires(T p) { p.record; };
template <class W>
concept HasPdfDoor = requires { &W::writePdf; };
template <class W>
concept HasHtmlDoor = requires { &W::writeHtml; };
template <class W>
concept HasHtmlString = requires { &W::html; };

}  // namespace

class TestReport : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    // ALLANITE_KEEP_TEST_OUTPUT=1 keeps the rendered reports for a look.
    if (!qEnvironmentVariableIsEmpty("ALLANITE_KEEP_TEST_OUTPUT")) {
      dir_.setAutoRemove(false);
      qInfo("reports kept in %s", qPrintable(dir_.path()));
    }
  }

  void blocksCoverTheIssueContents() {
    const auto rec = test::makeRecordFixture();
    const auto blocks = ReportWriter::blocks(rec, {});
    int plots = 0, residuals = 0, tables = 0;
    QStringList headings;
    for (const auto& b : blocks) {
      if (b.kind == ReportBlock::Kind::Plot) ++plots;
      if (b.kind == ReportBlock::Kind::ResidualPlot) ++residuals;
      if (b.kind == ReportBlock::Kind::Table) ++tables;
      if (b.kind == ReportBlock::Kind::Heading) headings << b.text;
    }
    QCOMPARE(plots, 3);
    QCOMPARE(residuals, 3);
    QVERIFY(tables >= 5);
    for (const char* h : {"Data provenance", "Settings", "Noise coefficients (Table 2)", "Bias-estimation accuracy",
                          "Run-to-run statistics (3 runs)", "Notes"})
      QVERIFY2(headings.contains(QLatin1String(h)), h);
  }

  void theReportSaysHowTheTermsWereChosen() {
    // Before: "Fitted terms" named the requested terms as if they were the model, and neither the
    // setting nor each axis's selection reached the report.
    AnalysisRecord rec = test::makeRecordFixture();
    rec.settings.select_terms = true;
    rec.axes[0].model_terms = "N,B,K,R";
    rec.axes[0].model_selection = "model N,B,K,R (χ²/dof 1.02, BIC 31.5, adequate) chosen by stepwise selection";
    const auto blocks = ReportWriter::blocks(rec, {});
    QString requested, selection, paragraph;
    for (const auto& b : blocks) {
      if (b.kind == ReportBlock::Kind::Table)
        for (const auto& row : b.rows) {
          if (row.value(0) == QLatin1String("Requested terms")) requested = row.value(1);
          if (row.value(0) == QLatin1String("Model selection")) selection = row.value(1);
        }
      if (b.kind == ReportBlock::Kind::Paragraph && b.text.startsWith(QLatin1String("Model N,B,K,R"))) paragraph = b.text;
    }
    QCOMPARE(requested, QStringLiteral("N, B, K"));
    QVERIFY2(selection.startsWith(QLatin1String("on: ")), qPrintable(selection));
    QVERIFY2(paragraph.contains(QString::fromStdString(rec.axes[0].model_selection)), qPrintable(paragraph));
    rec.settings.select_terms = false;
    for (const auto& b : ReportWriter::blocks(rec, {}))
      if (b.kind == ReportBlock::Kind::Table)
        for (const auto& row : b.rows)
          if (row.value(0) == QLatin1String("Model selection")) QVERIFY2(row.value(1).startsWith(QLatin1String("off")), qPrintable(row.value(1)));
  }

  void theReportPlotDrawsTheGaussMarkovTermLikeTheWorkbench() {
    // Before: the report's fit curve was its own copy of the sampling, without the Gauss-Markov
    // component, and its legend said "ax model" where the workbench names the chosen terms.
    AnalysisRecord rec = test::makeRecordFixture();
    rec.axes[0].gauss_markov = GaussMarkov{5e-5, 20.0};
    rec.axes[0].model_terms = "N,B,K,GM1";
    const AllanPlotContent c = plotContentForAxis(rec, 0);
    QCOMPARE(c.fits.size(), 1);
    const PlotFit& f = c.fits.front();
    QCOMPARE(f.label, QStringLiteral("ax fit (N,B,K,GM1)"));
    bool gm = false;
    for (const PlotComponent& comp : f.components) gm = gm || comp.term == QLatin1String("GM1");
    QVERIFY(gm);
    // The same curve as the workbench's sampling of the model.
    const PlotFit w = fitFromModel(rec.axes[0].model(), rec.axes[0].curve.front().tau, rec.axes[0].curve.back().tau,
                                   f.label, f.axis_index, f.run_index);
    QCOMPARE(f.dev, w.dev);
  }

  void theReportPlotShadesMisfitsLikeTheWorkbench() {
    // Before: the report's plot builder had no misfit bands (the workbench shades them on the
    // focus curve): one builder, appendRecordFit, for both.
    AnalysisRecord rec = test::makeRecordFixture();
    rec.axes[0].fit_quality.adequate = false;
    rec.axes[0].fit_quality.misfit_bands = {TauRange{2.0, 20.0}};
    const AllanPlotContent c = plotContentForAxis(rec, 0);
    QCOMPARE(c.misfits.size(), 1);
    QCOMPARE(c.misfits.front().tau_min, 2.0);
    QCOMPARE(c.misfits.front().tau_max, 20.0);
    AllanPlotContent same;
    const auto& curve = rec.axes[0].curve;
    QVERIFY(appendRecordFit(same, rec.axes[0], curve.front().tau, curve.back().tau, c.curves.front().label,
                            c.curves.front().axis_index, c.curves.front().run_index, true));
    QCOMPARE(same.misfits.size(), 1);
    QCOMPARE(same.fits.front().dev, c.fits.front().dev);
    QCOMPARE(same.fits.front().label, c.fits.front().label);
    QCustomPlot plot;
    plot.resize(640, 400);
    QCOMPARE(fillAllanPlot(&plot, c, {}).misfit_rects.size(), 1);
    // An adequate fit shades nothing.
    rec.axes[0].fit_quality.adequate = true;
    QVERIFY(plotContentForAxis(rec, 0).misfits.isEmpty());
  }

  void oneDoorAndAPreparedReportWithoutTheRecord() {
    // Before: writePdf, writeHtml and html() were doors beside write() that no caller used, and a
    // PreparedReport carried a copy of the whole record (every curve) into the writing job.
    QVERIFY(!HoldsTheRecord<PreparedReport>);
    QVERIFY(!HasPdfDoor<ReportWriter>);
    QVERIFY(!HasHtmlDoor<ReportWriter>);
    QVERIFY(!HasHtmlString<ReportWriter>);
    AnalysisRecord rec = test::makeRecordFixture();
    rec.title = "Gyro bench 7";
    auto p = ReportWriter::prepare(rec, dir_.filePath(QStringLiteral("prepared.html")), {});
    QVERIFY(p.ok());
    QCOMPARE(p->title, rec.title);
    QCOMPARE(p->software, rec.software);
    QCOMPARE(p->created_utc, rec.created_utc);
    QVERIFY(ReportWriter::writePrepared(*p).ok());
    QFile f(p->path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(QString::fromUtf8(f.readAll()).contains(QStringLiteral("<title>Gyro bench 7</title>")));
  }

  void pdfA4HasPagesTextAndEmbeddedFonts() {
    const QString path = dir_.filePath(QStringLiteral("report-a4.pdf"));
    auto st = ReportWriter::write(test::makeRecordFixture(), path, {});
    QVERIFY2(st.ok(), st.ok() ? "" : st.error().toString().c_str());
    const QString info = runTool(QStringLiteral("pdfinfo"), {path});
    const int pages = infoField(info, QStringLiteral("Pages")).toInt();
    QVERIFY2(pages >= 3 && pages <= 8, qPrintable(info));
    // A4 is 595.28 x 841.89 pt.
    QVERIFY2(infoField(info, QStringLiteral("Page size")).startsWith(QLatin1String("595")), qPrintable(info));
    QVERIFY(infoField(info, QStringLiteral("Page size")).contains(QLatin1String("(A4)")));
    QCOMPARE(infoField(info, QStringLiteral("Title")), QStringLiteral("Allan-variance analysis"));

    const QString fonts = runTool(QStringLiteral("pdffonts"), {path});
    const QStringList lines = fonts.split(QLatin1Char('\n'), Qt::SkipEmptyParts).mid(2);
    QVERIFY2(!lines.isEmpty(), qPrintable(fonts));
    for (const QString& l : lines) {
      // columns: name type encoding emb sub uni object ID; "emb" must be yes for every font.
      const QStringList f = l.split(QRegularExpression(QStringLiteral("\\s+")), Qt::SkipEmptyParts);
      QVERIFY2(f.size() >= 7 && f[f.size() - 5] == QLatin1String("yes"), qPrintable(l));
    }
    QVERIFY(fonts.contains(QLatin1String("DejaVuSans")));

    // Fold the ligature glyphs pdftotext reports (ﬁ, ﬃ, ...) back into letters.
    QString text = runTool(QStringLiteral("pdftotext"), {QStringLiteral("-layout"), path, QStringLiteral("-")});
    for (const auto& [lig, plain] : {std::pair{u"\uFB00", "ff"}, {u"\uFB01", "fi"}, {u"\uFB02", "fl"}, {u"\uFB03", "ffi"}, {u"\uFB04", "ffl"}})
      text.replace(QString::fromUtf16(lig), QLatin1String(plain));
    for (const char* s : {"Allan-variance analysis", "Allanite " ALLANITE_VERSION, "Data provenance",
                          "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad", "1080000", "(m/s²)²", "Settings", "overlapping Allan deviation", "68.3 %",
                          "Noise coefficients (Table 2)", "N (white noise)", "Bias-estimation accuracy", "τ_opt",
                          "not resolved", "Run-to-run statistics",
                          // N = 1e-4 m/s/√s of axis ax is 1e-4 * 1e6 / 9.80665 = 10.20 µg/√Hz.
                          "10.2 ± 0.2 µg/√Hz", "Datasheet units", "Fit residuals", "gap of 0.03 s", "page 2"})
      QVERIFY2(text.contains(QString::fromUtf8(s)), s);
    // The plot's tick labels are real text (vector output), e.g. the τ axis title.
    QVERIFY(text.contains(QStringLiteral("Averaging time")));
    // Fonts are readable: body text is 9 pt. pdftotext -bbox gives word boxes in pt.
    const QString bbox = runTool(QStringLiteral("pdftotext"), {QStringLiteral("-bbox"), QStringLiteral("-f"), QStringLiteral("1"),
                                                               QStringLiteral("-l"), QStringLiteral("1"), path, QStringLiteral("-")});
    const QRegularExpression word(QStringLiteral("yMin=\"([0-9.]+)\" xMax=\"[0-9.]+\" yMax=\"([0-9.]+)\">determined<"));
    const auto m = word.match(bbox);
    QVERIFY2(m.hasMatch(), "body word not found in the bbox output");
    // DejaVu Sans: ascent + descent = 1.164 em, so a 9 pt line box is 10.5 pt high.
    const double h = m.captured(2).toDouble() - m.captured(1).toDouble();
    QVERIFY2(h > 9.8 && h < 11.2, qPrintable(QStringLiteral("9 pt body text has a %1 pt box").arg(h)));
  }

  void pdfLetter() {
    const QString path = dir_.filePath(QStringLiteral("report-letter.pdf"));
    ReportOptions o;
    o.page = ReportPageSize::Letter;
    QVERIFY(ReportWriter::write(test::makeRecordFixture(), path, o).ok());
    const QString info = runTool(QStringLiteral("pdfinfo"), {path});
    QVERIFY2(infoField(info, QStringLiteral("Page size")).startsWith(QLatin1String("612 x 792")), qPrintable(info));
  }

  void htmlHasInlineSvgPlotsAndTables() {
    const QString path = dir_.filePath(QStringLiteral("report.html"));
    QVERIFY(ReportWriter::write(test::makeRecordFixture(), path, {}).ok());
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString html = QString::fromUtf8(f.readAll());
    QVERIFY(html.startsWith(QLatin1String("<!DOCTYPE html>")));
    QCOMPARE(html.count(QLatin1String("<svg")), 6);  // 3 Allan plots + 3 residual plots
    QVERIFY(!html.contains(QLatin1String("<?xml")));
    QVERIFY(html.contains(QLatin1String("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad")));
    QVERIFY(html.contains(QLatin1String("Noise coefficients (Table 2)")));
    QVERIFY(html.contains(QLatin1String("<path")));  // vector curves
    QVERIFY(html.contains(QLatin1String("</html>")));
  }

  void unwritablePathsFailCleanly() {
    auto st = ReportWriter::write(test::makeRecordFixture(), QStringLiteral("/proc/allanite/report.pdf"), {});
    QVERIFY(!st.ok());
    QCOMPARE(st.error().code, ErrorCode::Io);
    auto html = ReportWriter::write(test::makeRecordFixture(), QStringLiteral("/proc/allanite/report.html"), {});
    QVERIFY(!html.ok());
    auto bad = ReportWriter::write(test::makeRecordFixture(), dir_.filePath(QStringLiteral("r.docx")), {});
    QVERIFY(!bad.ok());
    QCOMPARE(bad.error().code, ErrorCode::Usage);
  }

  void longTablesBreakAcrossPagesWithTheirHeader() {
    AnalysisRecord r = test::makeRecordFixture();
    const auto base = r.axes;
    for (int k = 0; k < 20; ++k)
      for (auto a : base) {
        a.run = "run " + std::to_string(k + 2);
        r.axes.push_back(a);
      }
    r.sources.front().path = std::string(300, 'x') + ".csv";  // long paths wrap instead of overflowing
    const QString path = dir_.filePath(QStringLiteral("long.pdf"));
    QVERIFY(ReportWriter::write(r, path, {}).ok());
    const int pages = infoField(runTool(QStringLiteral("pdfinfo"), {path}), QStringLiteral("Pages")).toInt();
    QVERIFY2(pages >= 63, qPrintable(QString::number(pages)));  // 63 axis sections of about a page each
    const QString text = runTool(QStringLiteral("pdftotext"), {QStringLiteral("-f"), QStringLiteral("1"), QStringLiteral("-l"),
                                                               QStringLiteral("4"), path, QStringLiteral("-")});
    // Table 2 has 63 rows: it continues on the next page under a repeated header.
    QVERIFY2(text.count(QStringLiteral("χ²/dof")) >= 2, qPrintable(text.left(2000)));
    QVERIFY(text.contains(QStringLiteral("run 21 · az")));
  }

  void emptyRecordStillRenders() {
    AnalysisRecord r;
    const QString path = dir_.filePath(QStringLiteral("empty.pdf"));
    QVERIFY(ReportWriter::write(r, path, {}).ok());
    QCOMPARE(infoField(runTool(QStringLiteral("pdfinfo"), {path}), QStringLiteral("Pages")).toInt(), 1);
  }

 private:
  QTemporaryDir dir_;
};

ALLANITE_UI_TEST_MAIN(TestReport)
#include "test_report.moc"
