// The import dialog as a user drives it (never exec'd: the test sets its widgets and reads the
// options): an empty unit keeps the values as they are, units are guessed from the column names and
// remembered per header, a unit the importer does not know keeps OK disabled with the reason, the
// time column can be picked, and a nominal rate never turns the time column into an axis.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"
#include <cmath>

#include "allanite/import.hpp"
#include "dialogs/import_dialog.hpp"
#include "model/settings_keys.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

// A 6-axis static log: gyro in deg/s, accelerometer in g (|a| = 1), as a real IMU writes it.
QString writeLog(const QTemporaryDir& dir, const QString& header, const QString& name = QStringLiteral("imu.csv")) {
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write %s", qPrintable(path));
  QByteArray text = header.toUtf8() + '\n';
  for (int i = 0; i < 400; ++i) {
    const double t = 0.01 * i;
    const double wobble = 0.001 * ((i * 37) % 11 - 5);
    text += QByteArray::number(t, 'f', 2) + ',' + QByteArray::number(0.25 + wobble, 'f', 4) + ',' +
            QByteArray::number(-0.55 - wobble, 'f', 4) + ',' + QByteArray::number(0.1 + wobble, 'f', 4) + ',' +
            QByteArray::number(0.01 + wobble, 'f', 5) + ',' + QByteArray::number(-0.02 - wobble, 'f', 5) + ',' +
            QByteArray::number(-0.9997 + wobble, 'f', 5) + '\n';
  }
  f.write(text);
  return path;
}

const QString kPlainHeader = QStringLiteral("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z");

}  // namespace

class TestImportDialog : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();
  }
  void init() { QSettings().clear(); }

  void emptyUnitMeansAsIs() {
    // Typing g for the accelerometers and leaving the gyro rows empty must not make the gyro m/s².
    QTemporaryDir dir;
    const QString path = writeLog(dir, QStringLiteral("time,wx,wy,wz,fx,fy,fz"));  // names that suggest nothing
    ImportDialog dialog({path});
    QVERIFY2(dialog.previewOk(), qPrintable(dialog.detectionText()));
    QCOMPARE(dialog.mappingTable()->rowCount(), 6);
    for (int r = 0; r < 3; ++r) dialog.unitBox(r)->setEditText(QString());
    for (int r = 3; r < 6; ++r) dialog.unitBox(r)->setEditText(QStringLiteral("g"));
    QVERIFY(dialog.okButton()->isEnabled());
    const ImportOptions o = dialog.options();
    QCOMPARE(o.units.size(), std::size_t{6});
    for (int r = 0; r < 3; ++r) QCOMPARE(QString::fromStdString(o.units[static_cast<std::size_t>(r)]), QString());
    auto imported = importFile(path.toStdString(), o);
    QVERIFY2(imported.ok(), imported ? "" : imported.error().message.c_str());
    const Run& run = imported->runs.front();
    QCOMPARE(QString::fromStdString(run.axes[0].unit), QString());  // as is: no SI unit claimed
    QCOMPARE(run.axes[0].data[0], 0.25 + 0.001 * ((0 * 37) % 11 - 5));  // not converted
    QCOMPARE(QString::fromStdString(run.axes[3].unit), QStringLiteral("m/s^2"));
    QVERIFY(std::abs(run.axes[5].data[0] - (-0.9997 - 0.005) * 9.80665) < 1e-9);
  }

  void unitsAreGuessedFromNamesAndShownAsGuesses() {
    QTemporaryDir dir;
    const QString path = writeLog(dir, QStringLiteral("time,gyro_x [deg/s],gyro_y [deg/s],gyro_z [deg/s],acc_x [g],acc_y [g],acc_z [g]"));
    ImportDialog dialog({path});
    QVERIFY2(dialog.previewOk(), qPrintable(dialog.detectionText()));
    QCOMPARE(dialog.mappingTable()->rowCount(), 6);
    for (int r = 0; r < 3; ++r) {
      QCOMPARE(dialog.unitBox(r)->currentText(), QStringLiteral("deg/s"));
      QCOMPARE(dialog.unitSource(r), ImportDialog::UnitSource::Guessed);
      QVERIFY(!dialog.mappingTable()->item(r, 3)->text().isEmpty());  // the guess is said
    }
    for (int r = 3; r < 6; ++r) QCOMPARE(dialog.unitBox(r)->currentText(), QStringLiteral("g"));
    QVERIFY(dialog.okButton()->isEnabled());
    QVERIFY2(dialog.problemText().isEmpty(), qPrintable(dialog.problemText()));  // |a| = 1 g: plausible
    // ALLANITE_SCREENSHOT_DIR (the closing notes): the dialog with its guesses.
    if (const QString shots = qEnvironmentVariable("ALLANITE_SCREENSHOT_DIR"); !shots.isEmpty()) {
      dialog.resize(900, 860);
      dialog.show();
      QVERIFY(QTest::qWaitForWindowExposed(&dialog));
      QVERIFY(dialog.grab().save(QDir(shots).filePath(QStringLiteral("import-dialog-guessed-units.png"))));
    }
    // Changing one makes it the user's.
    dialog.unitBox(0)->setEditText(QStringLiteral("rad/s"));
    QCOMPARE(dialog.unitSource(0), ImportDialog::UnitSource::User);
  }

  void quantityOnlyNamesGetTheSiUnitAndAPlausibilityHint() {
    QTemporaryDir dir;
    const QString path = writeLog(dir, kPlainHeader);
    ImportDialog dialog({path});
    QCOMPARE(dialog.unitBox(0)->currentText(), QStringLiteral("rad/s"));
    QCOMPARE(dialog.unitBox(3)->currentText(), QStringLiteral("m/s^2"));
    QCOMPARE(dialog.unitSource(3), ImportDialog::UnitSource::Guessed);
    // The file is in g: read as m/s² the accelerometers show 0.1 g at rest, which the dialog says.
    QVERIFY(dialog.okButton()->isEnabled());
    QVERIFY2(dialog.problemText().contains(QStringLiteral("1 g")), qPrintable(dialog.problemText()));
    for (int r = 3; r < 6; ++r) dialog.unitBox(r)->setEditText(QStringLiteral("g"));
    QVERIFY2(dialog.problemText().isEmpty(), qPrintable(dialog.problemText()));
  }

  void unknownUnitKeepsOkDisabledWithTheReason() {
    QTemporaryDir dir;
    const QString path = writeLog(dir, kPlainHeader);
    ImportDialog dialog({path});
    QVERIFY(dialog.okButton()->isEnabled());
    dialog.unitBox(2)->setEditText(QStringLiteral("furlong/fortnight"));
    QVERIFY(!dialog.okButton()->isEnabled());
    QVERIFY(dialog.problemText().contains(QStringLiteral("furlong/fortnight")));
    QVERIFY(dialog.problemText().contains(QStringLiteral("gyro_z")));
    // An integrated unit is refused for rate data, accepted for phase data.
    dialog.unitBox(2)->setEditText(QStringLiteral("deg"));
    QVERIFY(!dialog.okButton()->isEnabled());
    dialog.kindBox()->setCurrentIndex(dialog.kindBox()->findData(static_cast<int>(DataKind::Phase)));
    for (int r = 0; r < 6; ++r)
      if (r != 2) dialog.unitBox(r)->setEditText(QString());
    QVERIFY2(dialog.okButton()->isEnabled(), qPrintable(dialog.problemText()));
    dialog.unitBox(2)->setEditText(QStringLiteral("deg/s"));
    QVERIFY(dialog.okButton()->isEnabled() == false);
  }

  void mappingIsRememberedPerHeader() {
    QTemporaryDir dir;
    const QString first = writeLog(dir, kPlainHeader, QStringLiteral("a.csv"));
    {
      ImportDialog dialog({first});
      for (int r = 0; r < 3; ++r) dialog.unitBox(r)->setEditText(QStringLiteral("deg/s"));
      for (int r = 3; r < 6; ++r) dialog.unitBox(r)->setEditText(QStringLiteral("g"));
      dialog.accept();
    }
    const QString second = writeLog(dir, kPlainHeader, QStringLiteral("b.csv"));
    ImportDialog again({second});
    for (int r = 0; r < 3; ++r) {
      QCOMPARE(again.unitBox(r)->currentText(), QStringLiteral("deg/s"));
      QCOMPARE(again.unitSource(r), ImportDialog::UnitSource::Remembered);
    }
    QCOMPARE(again.unitBox(4)->currentText(), QStringLiteral("g"));
    // Another header gets guesses, not this mapping.
    const QString other = writeLog(dir, QStringLiteral("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_q"), QStringLiteral("c.csv"));
    ImportDialog fresh({other});
    QCOMPARE(fresh.unitBox(0)->currentText(), QStringLiteral("rad/s"));
    QCOMPARE(fresh.unitSource(0), ImportDialog::UnitSource::Guessed);
  }

  void timeColumnCanBePicked() {
    // "clock" is not recognised as time: the preview fails and says so in the dialog's own words.
    QTemporaryDir dir;
    const QString path = writeLog(dir, QStringLiteral("clock,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z"));
    ImportDialog dialog({path});
    QVERIFY(!dialog.previewOk());
    QVERIFY(!dialog.okButton()->isEnabled());
    QVERIFY2(!dialog.detectionText().contains(QStringLiteral("--")), qPrintable(dialog.detectionText()));
    QVERIFY(dialog.detectionText().contains(QStringLiteral("time column")));
    const int clock = dialog.timeColumnBox()->findData(QStringLiteral("clock"));
    QVERIFY(clock >= 0);
    dialog.timeColumnBox()->setCurrentIndex(clock);
    QVERIFY2(dialog.previewOk(), qPrintable(dialog.detectionText()));
    QVERIFY(dialog.okButton()->isEnabled());
    QCOMPARE(dialog.mappingTable()->rowCount(), 6);  // clock is the time, not an axis
    QVERIFY(std::abs(dialog.previewSummary().rate_hz - 100.0) < 1e-6);
    const ImportOptions o = dialog.options();
    QCOMPARE(QString::fromStdString(o.time_column.value_or("")), QStringLiteral("clock"));
    auto imported = importFile(path.toStdString(), o);
    QVERIFY2(imported.ok(), imported ? "" : imported.error().message.c_str());
    QCOMPARE(imported->runs.front().axes.size(), std::size_t{6});
  }

  void nominalRateNeverMakesTheTimeColumnAnAxis() {
    QTemporaryDir dir;
    const QString path = writeLog(dir, kPlainHeader);
    ImportDialog dialog({path});
    dialog.nominalRateBox()->setChecked(true);
    QVERIFY2(dialog.previewOk(), qPrintable(dialog.detectionText()));
    QCOMPARE(dialog.mappingTable()->rowCount(), 6);
    const ImportOptions o = dialog.options();
    QVERIFY(o.rate_hz.has_value());
    auto imported = importFile(path.toStdString(), o);
    QVERIFY2(imported.ok(), imported ? "" : imported.error().message.c_str());
    QCOMPARE(imported->runs.front().axes.size(), std::size_t{6});
    QCOMPARE(QString::fromStdString(imported->runs.front().axes.front().name), QStringLiteral("gyro_x"));
    // "None" makes it explicit: the time column is then an axis, because the user said so.
    dialog.timeColumnBox()->setCurrentIndex(dialog.timeColumnBox()->findData(QStringLiteral("\x01none")));
    QVERIFY(dialog.nominalRateBox()->isChecked());
    QCOMPARE(dialog.mappingTable()->rowCount(), 7);
  }

  void staticOnlyReachesTheOptions() {
    QTemporaryDir dir;
    ImportDialog dialog({writeLog(dir, kPlainHeader)});
    QVERIFY(!dialog.options().static_only);
    dialog.staticOnlyBox()->setChecked(true);
    QVERIFY(dialog.options().static_only);
  }

  void spikePolicyReachesTheOptions() {
    // One spike in an otherwise quiet gyro: keep by default with k = 8, remove replaces it (listed).
    QTemporaryDir dir;
    const QString path = writeLog(dir, kPlainHeader);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QList<QByteArray> lines = f.readAll().split('\n');
    f.close();
    lines[201] = "2.00,25.0" + lines[201].mid(lines[201].indexOf(',', 5));  // data line 201 = file line 202
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(lines.join('\n'));
    f.close();
    ImportDialog dialog({path});
    QVERIFY2(dialog.previewOk(), qPrintable(dialog.detectionText()));
    QCOMPARE(dialog.options().spikes.policy, SpikePolicy::Keep);
    QCOMPARE(dialog.options().spikes.k, 8.0);
    dialog.spikeKBox()->setValue(1.0);
    QCOMPARE(dialog.spikeKBox()->value(), 3.0);  // never below 3
    dialog.unitBox(0)->setEditText(QString());  // as is: the spike keeps its written value
    dialog.spikeKBox()->setValue(6.0);
    dialog.spikePolicyBox()->setCurrentIndex(dialog.spikePolicyBox()->findData(static_cast<int>(SpikePolicy::Remove)));
    QVERIFY(dialog.okButton()->isEnabled());
    const ImportOptions o = dialog.options();
    QCOMPARE(o.spikes.policy, SpikePolicy::Remove);
    QCOMPARE(o.spikes.k, 6.0);
    auto imported = importFile(path.toStdString(), o);
    QVERIFY2(imported.ok(), imported ? "" : imported.error().message.c_str());
    QCOMPARE(imported->summary.spike_changes.size(), std::size_t{1});
    QCOMPARE(imported->summary.spike_changes.front().line, std::int64_t{202});
    QCOMPARE(imported->summary.spike_changes.front().old_value, 25.0);
    dialog.spikePolicyBox()->setCurrentIndex(dialog.spikePolicyBox()->findData(static_cast<int>(SpikePolicy::Split)));
    QCOMPARE(dialog.options().spikes.policy, SpikePolicy::Split);
  }

  void spikeChoiceIsRememberedNextTime() {
    // Today each dialog starts at "keep", k = 8 again, whatever was chosen last time.
    QTemporaryDir dir;
    const QString path = writeLog(dir, kPlainHeader);
    {
      ImportDialog first({path});
      first.spikePolicyBox()->setCurrentIndex(first.spikePolicyBox()->findData(static_cast<int>(SpikePolicy::Remove)));
      first.spikeKBox()->setValue(6.5);
      first.accept();
    }
    {
      ImportDialog cancelled({path});  // a cancelled dialog stores nothing
      cancelled.spikePolicyBox()->setCurrentIndex(cancelled.spikePolicyBox()->findData(static_cast<int>(SpikePolicy::Split)));
      cancelled.reject();
    }
    ImportDialog next({path});
    QCOMPARE(next.options().spikes.policy, SpikePolicy::Remove);
    QCOMPARE(next.options().spikes.k, 6.5);
    QSettings().remove(settings_key::kSpikePolicy);
    QSettings().remove(settings_key::kSpikeK);
    ImportDialog fresh({path});
    QCOMPARE(fresh.options().spikes.policy, SpikePolicy::Keep);
    QCOMPARE(fresh.options().spikes.k, 8.0);
  }
};

ALLANITE_UI_TEST_MAIN(TestImportDialog)
#include "test_import_dialog.moc"
