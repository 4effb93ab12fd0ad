// .allanite project files: round trip, atomic save, missing/changed data, newer schema, corrupt JSON.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/resource.h>

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"
#include <csignal>
#include <cstring>

#include "project/project_file.hpp"
#include "record_fixture.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void writeFile(const QString& path, const QByteArray& bytes) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  QCOMPARE(f.write(bytes), bytes.size());
}

QByteArray readFile(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return f.readAll();
}

Project sampleProject(const QString& data_path) {
  Project p;
  p.name = QStringLiteral("Bench IMU");
  auto ref = makeDataRef(data_path);
  if (ref) p.data.push_back(*ref);
  p.import.rate_hz = 100.0;
  p.import.columns = {"ax", "ay", "az"};
  p.import.units = {"g"};
  p.import.scales = {1.0, 2.5e-4, 1.0};
  p.import.delimiter = ';';
  p.import.decimal_comma = true;
  p.import.time_column = "t";
  p.import.time_unit = TimeUnit::Milliseconds;
  p.import.gaps = GapPolicy::Split;
  p.import.kind = DataKind::Increment;
  p.analysis.curves.stat = Statistic::Mdev;
  p.analysis.curves.grid.kind = TauGridKind::Decade;
  p.analysis.curves.ci_level = 0.95;
  p.analysis.fit.terms = {true, true, false, true, true};
  p.analysis.fit.method = FitMethod::Weighted;
  p.analysis.fit.regions[termIndex(Term::N)] = TauRange{0.01, 1.0};
  p.analysis.fit.regions[termIndex(Term::K)] = TauRange{100.0, 3000.0};
  p.analysis.display_units["accel"] = "mg";
  p.analysis.display_units["gyro"] = "deg/h";
  p.results = test::makeRecordFixture();
  return p;
}

}  // namespace

class TestProject : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    data_ = dir_.filePath(QStringLiteral("log.csv"));
    writeFile(data_, QByteArrayLiteral("t;ax;ay;az\n0;1,0;2,0;3,0\n10;1,1;2,1;3,1\n"));
  }

  void roundTripGivesIdenticalProject() {
    const Project p = sampleProject(data_);
    QCOMPARE(p.data.size(), 1);
    const QString path = dir_.filePath(QStringLiteral("a.allanite"));
    auto saved = saveProject(p, path);
    QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().toString().c_str());
    auto loaded = loadProject(path);
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().toString().c_str());
    const Project& q = *loaded;
    QCOMPARE(q.name, p.name);
    QCOMPARE(q.data.size(), 1);
    QCOMPARE(q.data[0].relative_path, QStringLiteral("log.csv"));
    QCOMPARE(q.data[0].absolute_path, QFileInfo(data_).absoluteFilePath());
    QCOMPARE(q.data[0].sha256, p.data[0].sha256);
    QCOMPARE(q.data[0].bytes, QFileInfo(data_).size());
    QVERIFY(q.import.rate_hz && *q.import.rate_hz == 100.0);
    QVERIFY(q.import.columns == p.import.columns);
    QVERIFY(q.import.units == p.import.units);
    QVERIFY(q.import.scales == p.import.scales);
    QVERIFY(q.import.delimiter == p.import.delimiter);
    QVERIFY(q.import.decimal_comma);
    QVERIFY(q.import.time_column == p.import.time_column);
    QVERIFY(q.import.time_unit == p.import.time_unit);
    QVERIFY(q.import.gaps == GapPolicy::Split);
    QVERIFY(q.import.kind == DataKind::Increment);
    QVERIFY(q.analysis == p.analysis);
    QVERIFY(q.analysis.display_units == p.analysis.display_units);
    QVERIFY(q.results.has_value());

    // Results: every number identical (NaN stays NaN).
    const AnalysisRecord& a = *p.results;
    const AnalysisRecord& b = *q.results;
    QCOMPARE(b.axes.size(), a.axes.size());
    for (std::size_t i = 0; i < a.axes.size(); ++i) {
      const auto& x = a.axes[i];
      const auto& y = b.axes[i];
      QCOMPARE(y.axis, x.axis);
      QCOMPARE(y.curve.size(), x.curve.size());
      for (std::size_t k = 0; k < x.curve.size(); ++k) {
        const auto& u = x.curve[k];
        const auto& v = y.curve[k];
        QVERIFY(same(u.tau, v.tau) && u.m == v.m && u.n == v.n && same(u.dev, v.dev) && same(u.dev_lo, v.dev_lo) &&
                same(u.dev_hi, v.dev_hi) && same(u.alpha, v.alpha) && same(u.edf, v.edf));
      }
      QCOMPARE(y.terms.size(), x.terms.size());
      for (std::size_t k = 0; k < x.terms.size(); ++k) {
        QVERIFY(y.terms[k].term == x.terms[k].term);
        QVERIFY(same(y.terms[k].coefficient.value, x.terms[k].coefficient.value));
        QVERIFY(same(y.terms[k].coefficient.hi, x.terms[k].coefficient.hi));
        QCOMPARE(y.terms[k].determined, x.terms[k].determined);
        QVERIFY(y.terms[k].region == x.terms[k].region);
      }
      QVERIFY(same(y.bias.tau_opt.value, x.bias.tau_opt.value) && same(y.bias.sigma_min.lo, x.bias.sigma_min.lo));
      QVERIFY(same(y.fit_chi2, x.fit_chi2));
    }
    QCOMPARE(b.tables.size(), 1u);
    QVERIFY(std::isnan(b.tables[0].rows[0].cells[2].lo));
    QCOMPARE(b.tables[0].rows[1].cells[2].value, 4e-5);
    QCOMPARE(b.sources[0].warnings.size(), 2u);
    // Saving the loaded project again gives the same document (apart from the save time).
    QJsonObject j1 = QJsonDocument::fromJson(projectToJson(p, path)).object();
    QJsonObject j2 = QJsonDocument::fromJson(projectToJson(q, path)).object();
    j1.remove(QStringLiteral("saved_utc"));
    j2.remove(QStringLiteral("saved_utc"));
    QCOMPARE(j1, j2);
  }

  void failedSaveKeepsTheOldFile() {
    const QString path = dir_.filePath(QStringLiteral("keep.allanite"));
    QVERIFY(saveProject(sampleProject(data_), path).ok());
    const QByteArray before = readFile(path);
    QVERIFY(before.size() > 1000);

    // Root ignores permissions, so make the write itself fail: a file-size limit turns writes
    // past 512 bytes into EFBIG (SIGXFSZ ignored), exactly like a full disk.
    Project changed = sampleProject(data_);
    changed.name = QStringLiteral("changed");
    struct rlimit old_limit {};
    QCOMPARE(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = old_limit;
    small.rlim_cur = 512;
    QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
    auto failed = saveProject(changed, path);
    setrlimit(RLIMIT_FSIZE, &old_limit);
    std::signal(SIGXFSZ, old_handler);
    QVERIFY(!failed.ok());
    QCOMPARE(failed.error().code, ErrorCode::Io);
    QCOMPARE(readFile(path), before);
    // No temporary left behind next to it.
    const QStringList left = QDir(dir_.path()).entryList(QStringList{QStringLiteral("keep.allanite*")}, QDir::Files | QDir::Hidden);
    QCOMPARE(left, QStringList{QStringLiteral("keep.allanite")});

    // A parent that is a regular file: fails cleanly.
    auto bad = saveProject(changed, data_ + QStringLiteral("/x.allanite"));
    QVERIFY(!bad.ok());
    QCOMPARE(bad.error().code, ErrorCode::Io);
    QVERIFY(QString::fromStdString(bad.error().message).contains(QStringLiteral("cannot save")));
    QCOMPARE(readFile(data_).left(4), QByteArrayLiteral("t;ax"));
  }

  void movedDataIsFoundByRelativePathAndChangedDataIsRefused() {
    QTemporaryDir other;
    QVERIFY(other.isValid());
    const QString data = other.filePath(QStringLiteral("run.csv"));
    writeFile(data, QByteArrayLiteral("ax\n1\n2\n3\n"));
    const QString proj = other.filePath(QStringLiteral("p.allanite"));
    QVERIFY(saveProject(sampleProject(data), proj).ok());
    QVERIFY(verifyProjectData(*loadProject(proj), proj).ok());

    // Move project and data together: the relative path still resolves.
    QTemporaryDir moved;
    const QString data2 = moved.filePath(QStringLiteral("run.csv"));
    const QString proj2 = moved.filePath(QStringLiteral("p.allanite"));
    QVERIFY(QFile::rename(data, data2));
    QVERIFY(QFile::copy(proj, proj2));
    auto p2 = loadProject(proj2);
    QVERIFY(p2.ok());
    auto checks = checkProjectData(*p2, proj2);
    QCOMPARE(checks.size(), 1);
    QVERIFY(checks[0].state == DataCheck::State::Ok);
    QCOMPARE(checks[0].resolved_path, QDir::cleanPath(data2));

    // The original location has no data any more: missing, with both paths in the message.
    auto p1 = loadProject(proj);
    auto missing = verifyProjectData(*p1, proj);
    QVERIFY(!missing.ok());
    QCOMPARE(missing.error().code, ErrorCode::Io);
    QVERIFY(QString::fromStdString(missing.error().message).contains(QStringLiteral("missing")));
    QVERIFY(QString::fromStdString(missing.error().message).contains(data));
    QVERIFY(checkProjectData(*p1, proj)[0].state == DataCheck::State::Missing);
    // Stored results are still there to show.
    QVERIFY(p1->results.has_value());

    // Change one byte: hash mismatch.
    writeFile(data2, QByteArrayLiteral("ax\n1\n2\n4\n"));
    auto changed = verifyProjectData(*p2, proj2);
    QVERIFY(!changed.ok());
    QCOMPARE(changed.error().code, ErrorCode::Format);
    QVERIFY(QString::fromStdString(changed.error().message).contains(QStringLiteral("changed")));

    // Relink to the changed file: accepted, digest updated.
    Project relinked = *p2;
    QVERIFY(relinkProjectData(relinked, 0, data2).ok());
    QVERIFY(verifyProjectData(relinked, proj2).ok());
    QVERIFY(!relinkProjectData(relinked, 3, data2).ok());
    QVERIFY(!relinkProjectData(relinked, 0, moved.filePath(QStringLiteral("nope.csv"))).ok());
  }

  void newerSchemaIsAClearError() {
    QJsonObject root = QJsonDocument::fromJson(projectToJson(sampleProject(data_), dir_.filePath("n.allanite"))).object();
    root[QStringLiteral("schema_version")] = kProjectSchemaVersion + 1;
    root[QStringLiteral("software")] = QStringLiteral("Allanite 9.0");
    auto r = projectFromJson(QJsonDocument(root).toJson(), QStringLiteral("n.allanite"));
    QVERIFY(!r.ok());
    QCOMPARE(r.error().code, ErrorCode::Format);
    const QString msg = QString::fromStdString(r.error().message);
    QVERIFY2(msg.contains(QStringLiteral("newer")) && msg.contains(QStringLiteral("Allanite 9.0")), qPrintable(msg));
    root.remove(QStringLiteral("schema_version"));
    QVERIFY(!projectFromJson(QJsonDocument(root).toJson(), QStringLiteral("n.allanite")).ok());
    root[QStringLiteral("schema_version")] = QStringLiteral("1");
    QVERIFY(!projectFromJson(QJsonDocument(root).toJson(), QStringLiteral("n.allanite")).ok());
  }

  void corruptOrTruncatedFilesNeverCrash() {
    const QByteArray good = projectToJson(sampleProject(data_), dir_.filePath(QStringLiteral("c.allanite")));
    QVERIFY(projectFromJson(good, QStringLiteral("c.allanite")).ok());
    // Every truncation is an error (never a crash, never a half project).
    int checked = 0;
    for (qsizetype cut = 0; cut < good.size() - 2; cut += 37) {
      auto r = projectFromJson(good.left(cut), QStringLiteral("c.allanite"));
      QVERIFY2(!r.ok(), qPrintable(QString::number(cut)));
      QCOMPARE(r.error().code, ErrorCode::Format);
      ++checked;
    }
    QVERIFY(checked > 50);
    auto trunc = projectFromJson(good.left(good.size() / 2), QStringLiteral("c.allanite"));
    QVERIFY(QString::fromStdString(trunc.error().message).contains(QStringLiteral("truncated")));
    QVERIFY(trunc.error().line > 1);
    QCOMPARE(trunc.error().path, std::string("c.allanite"));

    QVERIFY(!projectFromJson(QByteArrayLiteral("[1,2]"), QStringLiteral("x")).ok());
    QVERIFY(!projectFromJson(QByteArrayLiteral("{\"format\":\"something-else\",\"schema_version\":1}"), QStringLiteral("x")).ok());
    QVERIFY(!projectFromJson(QByteArray("\x00\x01\x02", 3), QStringLiteral("x")).ok());

    // Ill-typed fields name their JSON path.
    QJsonObject root = QJsonDocument::fromJson(good).object();
    QJsonObject results = root[QStringLiteral("results")].toObject();
    QJsonArray runs = results[QStringLiteral("runs")].toArray();
    QJsonObject run0 = runs[0].toObject();
    QJsonArray axes = run0[QStringLiteral("axes")].toArray();
    QJsonObject ax1 = axes[1].toObject();
    QJsonArray curve = ax1[QStringLiteral("curve")].toArray();
    curve[3] = QStringLiteral("oops");
    ax1[QStringLiteral("curve")] = curve;
    axes[1] = ax1;
    run0[QStringLiteral("axes")] = axes;
    runs[0] = run0;
    results[QStringLiteral("runs")] = runs;
    root[QStringLiteral("results")] = results;
    auto typed = projectFromJson(QJsonDocument(root).toJson(), QStringLiteral("x"));
    QVERIFY(!typed.ok());
    QVERIFY2(QString::fromStdString(typed.error().message).contains(QStringLiteral("project.results.runs[0].axes[1].curve[3]")),
             typed.error().message.c_str());

    QJsonObject bad_region = QJsonDocument::fromJson(good).object();
    QJsonObject analysis = bad_region[QStringLiteral("analysis")].toObject();
    analysis[QStringLiteral("regions")] = QJsonObject{{QStringLiteral("N"), QJsonArray{5.0, 1.0}}};
    bad_region[QStringLiteral("analysis")] = analysis;
    QVERIFY(!projectFromJson(QJsonDocument(bad_region).toJson(), QStringLiteral("x")).ok());

    // Files: missing, a directory.
    QCOMPARE(loadProject(dir_.filePath(QStringLiteral("none.allanite"))).error().code, ErrorCode::Io);
    QCOMPARE(loadProject(dir_.path()).error().code, ErrorCode::Io);
  }

 private:
  QTemporaryDir dir_;
  QString data_;
};

ALLANITE_UI_TEST_GUILESS_MAIN(TestProject)
#include "test_project.moc"
